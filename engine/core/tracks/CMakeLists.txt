# SPDX-License-Identifier: GPL-3.0-or-later
# Track mining (reference §1a, §2.1-§2.4): hand-object association, Hungarian linking,
# object and hand tracks, ACP frames, hand motion; strips rendered in one decode pass per video.
hp_add_core_module(tracks
    SOURCES acpframes.cpp assignmentsolver.cpp association.cpp boxsmoothing.cpp
            handmotion.cpp handtracks.cpp medianfilter.cpp minedtrack.cpp objecttracker.cpp
            sampling.cpp sanitize.cpp sparseassignment.cpp trackcodec.cpp trackhands.cpp
            trackstrips.cpp truthmatch.cpp videominer.cpp
    PUBLIC_LIBS hp_core_video hp_core_geom hp_core_base opencv_core
    PRIVATE_LIBS hp_core_imaging opencv_imgcodecs nlohmann_json::nlohmann_json)
