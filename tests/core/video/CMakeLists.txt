# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_videowriter SOURCES tst_videowriter.cpp
    LIBS hp_core_video opencv_videoio opencv_imgproc)
hp_add_qtest(tst_videoreader SOURCES tst_videoreader.cpp videofixtures.h
    LIBS hp_core_video opencv_imgcodecs)
hp_add_qtest(tst_framecache SOURCES tst_framecache.cpp LIBS hp_core_video)
hp_add_qtest(tst_frameprefetcher SOURCES tst_frameprefetcher.cpp videofixtures.h
    LIBS hp_core_video opencv_imgcodecs)
hp_add_qtest(tst_scrubproxy SOURCES tst_scrubproxy.cpp videofixtures.h
    LIBS hp_core_video opencv_imgcodecs opencv_imgproc)
