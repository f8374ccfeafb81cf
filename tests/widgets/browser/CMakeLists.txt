# SPDX-License-Identifier: GPL-3.0-or-later
# The video browser and the track inspector (widgets/video, timeline, tracks, views).
foreach(test_name tst_videoplayer tst_overlay tst_timeline tst_trackinspector tst_browserviews)
    hp_add_qtest(${test_name} SOURCES ${test_name}.cpp browserfixtures.h
                 LIBS handprobe::widgets Qt6::Concurrent opencv_imgproc LABELS gui)
endforeach()
# The screenshot rows run the built executable.
add_dependencies(tst_browserviews handprobe)
