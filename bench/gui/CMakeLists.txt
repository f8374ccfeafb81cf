# SPDX-License-Identifier: GPL-3.0-or-later
# bench_gui: scrubbing and playback latency of the video browser, event-loop stalls, and
# opening a 100-video / 50k-track project. Run by hand, never in ctest.
add_executable(bench_gui bench_gui.cpp)
set_target_properties(bench_gui PROPERTIES AUTOMOC ON)
target_link_libraries(bench_gui PRIVATE handprobe::widgets handprobe::db handprobe::core
    opencv_imgproc Qt6::Widgets)
