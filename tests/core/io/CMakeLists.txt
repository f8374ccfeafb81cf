# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_pickle SOURCES tst_pickle.cpp LIBS hp_core_io)
hp_add_qtest(tst_hoa SOURCES tst_hoa.cpp LIBS hp_core_io)
hp_add_qtest(tst_npy SOURCES tst_npy.cpp LIBS hp_core_io)
hp_add_qtest(tst_gao SOURCES tst_gao.cpp LIBS hp_core_io opencv_imgcodecs)
hp_add_qtest(tst_csv SOURCES tst_csv.cpp LIBS hp_core_io)
# tst_importcommands.cpp (the `handprobe import` commands end to end) is registered once it
# has run against a full build of handprobe; see the io report.
