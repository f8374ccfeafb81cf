# SPDX-License-Identifier: GPL-3.0-or-later
# Track mining tests. Tests that compare with scipy/torch run /usr/bin/python3 and skip when
# it (or the module) is missing; detectionsynth.h is shared with bench/tracks.
foreach(name assignmentsolver handmotion handtracks medianfilter objecttracker
             pythonreference sampling sanitize trackhands)
    hp_add_qtest(tst_${name} SOURCES tst_${name}.cpp
        LIBS hp_core_tracks nlohmann_json::nlohmann_json)
    target_include_directories(tst_${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench/tracks)
endforeach()
