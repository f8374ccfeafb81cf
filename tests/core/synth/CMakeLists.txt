# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_synthscene SOURCES tst_synthscene.cpp
    LIBS hp_core_synth hp_core_tracks opencv_imgproc)
hp_add_qtest(tst_synthworld SOURCES tst_synthworld.cpp
    LIBS hp_core_synth hp_core_io hp_core_video opencv_imgcodecs opencv_imgproc
         nlohmann_json::nlohmann_json)
hp_add_qtest(tst_synthcli SOURCES tst_synthcli.cpp LIBS hp_core_io hp_core_video)
add_dependencies(tst_synthcli handprobe)
