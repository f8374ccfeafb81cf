# SPDX-License-Identifier: GPL-3.0-or-later
# Track mining tests. Tests that compare with scipy/torch/Pillow run /usr/bin/python3 and skip
# when it (or the module) is missing; detectionsynth.h is shared with bench/tracks.
foreach(name assignmentsolver handmotion handtracks medianfilter objecttracker
             pythonreference sampling sanitize trackcodec trackhands trackstrips videominer)
    hp_add_qtest(tst_${name} SOURCES tst_${name}.cpp
        LIBS hp_core_tracks nlohmann_json::nlohmann_json opencv_imgcodecs)
    target_include_directories(tst_${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench/tracks)
endforeach()

# The `mine` and `export tracks` commands, run as the built executable.
hp_add_qtest(tst_minecommand SOURCES tst_minecommand.cpp
    LIBS handprobe::db hp_core_tracks hp_core_io nlohmann_json::nlohmann_json opencv_imgcodecs)
target_include_directories(tst_minecommand PRIVATE ${PROJECT_SOURCE_DIR}/bench/tracks)
add_dependencies(tst_minecommand handprobe)

# Track-to-truth matching, with a small world from the synth engine.
hp_add_qtest(tst_truthmatch SOURCES tst_truthmatch.cpp LIBS hp_core_tracks hp_core_synth hp_core_io)
