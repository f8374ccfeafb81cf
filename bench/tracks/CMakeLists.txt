# SPDX-License-Identifier: GPL-3.0-or-later
# bench_tracks: object-track mining frames/s against reference_tracks.py (Python + SciPy) on
# the same synthetic detections. Run by hand, never in ctest.
add_executable(bench_tracks bench_tracks.cpp)
target_link_libraries(bench_tracks PRIVATE hp_core_tracks hp_core_io)
target_compile_definitions(bench_tracks PRIVATE
    HP_REFERENCE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/reference_tracks.py")
