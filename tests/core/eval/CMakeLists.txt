# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_averageprecision SOURCES tst_averageprecision.cpp LIBS hp_core_eval)
hp_add_qtest(tst_roibenchmark SOURCES tst_roibenchmark.cpp
    LIBS hp_core_eval opencv_imgcodecs opencv_imgproc)
hp_add_qtest(tst_gaobenchmark SOURCES tst_gaobenchmark.cpp LIBS hp_core_eval hp_core_io)
hp_add_qtest(tst_statesbenchmark SOURCES tst_statesbenchmark.cpp LIBS hp_core_eval)
# Runs the built executable (like tests/app).
hp_add_qtest(tst_evalcli SOURCES tst_evalcli.cpp
    LIBS handprobe::db opencv_imgcodecs Qt6::Gui)
add_dependencies(tst_evalcli handprobe)
