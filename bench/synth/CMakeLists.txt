# SPDX-License-Identifier: GPL-3.0-or-later
# bench_synth: per-stage cost of the synthetic world (scene evaluation, rendering, detection
# simulation, ROI masks, H.264 encoding) and the wall/CPU time of a whole generateWorld run.
# Run by hand, never in ctest.
add_executable(bench_synth bench_synth.cpp)
target_link_libraries(bench_synth PRIVATE hp_core_synth hp_core_video opencv_core)
