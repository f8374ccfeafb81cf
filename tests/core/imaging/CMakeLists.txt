# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_pillowimaging SOURCES tst_pillowimaging.cpp
    LIBS hp_core_imaging opencv_imgcodecs opencv_imgproc)
