# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_pickle SOURCES tst_pickle.cpp LIBS hp_core_io SANITIZE)
hp_add_qtest(tst_hoa SOURCES tst_hoa.cpp LIBS hp_core_io SANITIZE)
hp_add_qtest(tst_npy SOURCES tst_npy.cpp LIBS hp_core_io SANITIZE)
hp_add_qtest(tst_gao SOURCES tst_gao.cpp LIBS hp_core_io opencv_imgcodecs SANITIZE)
hp_add_qtest(tst_csv SOURCES tst_csv.cpp LIBS hp_core_io SANITIZE)
# The `handprobe import` commands end to end, through the built executable.
hp_add_qtest(tst_importcommands SOURCES tst_importcommands.cpp
             LIBS hp_core_io handprobe::db opencv_imgcodecs)
add_dependencies(tst_importcommands handprobe)
