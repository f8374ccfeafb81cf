# SPDX-License-Identifier: GPL-3.0-or-later
# Video in and out: frame-exact FFmpeg reader with a keyframe index, EPIC frame folders,
# frame caches and a prefetch thread, an H.264 writer and all-intra scrub proxies. FFmpeg stays
# private.
hp_add_core_module(video
    SOURCES
        framecache.cpp
        frameprefetcher.cpp
        scrubproxy.cpp
        testpattern.cpp
        videoreader.cpp
        videowriter.cpp
        detail/ffmpeg.cpp
        detail/filereader.cpp
        detail/folderreader.cpp
        detail/packetindex.cpp
    PUBLIC_LIBS hp_core_base opencv_core
    PRIVATE_LIBS PkgConfig::FFMPEG opencv_imgproc opencv_imgcodecs)
