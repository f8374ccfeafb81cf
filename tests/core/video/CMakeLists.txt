# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_videowriter SOURCES tst_videowriter.cpp
    LIBS hp_core_video opencv_videoio opencv_imgproc)
