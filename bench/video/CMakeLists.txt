# SPDX-License-Identifier: GPL-3.0-or-later
# bench_video: sequential decode fps and random-seek latency of VideoReader against OpenCV's
# VideoCapture on generated videos, with frame identity checks. Run by hand, never in ctest.
add_executable(bench_video bench_video.cpp)
target_link_libraries(bench_video PRIVATE hp_core_video opencv_videoio opencv_core)
