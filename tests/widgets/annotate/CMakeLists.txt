# SPDX-License-Identifier: GPL-3.0-or-later
# EPIC-STATES labelling and EPIC-ROI drawing (widgets/states, widgets/roi, widgets/commands,
# the states and roi views) and the headless annotation commands.
foreach(test_name tst_statesview tst_roiview)
    hp_add_qtest(${test_name} SOURCES ${test_name}.cpp LIBS handprobe::widgets opencv_imgproc LABELS gui)
endforeach()
# Runs the built executable (annotate-script, merge, export, import).
hp_add_qtest(tst_annotatecli SOURCES tst_annotatecli.cpp
             LIBS handprobe::db hp_core_io hp_core_imaging nlohmann_json::nlohmann_json)
add_dependencies(tst_annotatecli handprobe)
