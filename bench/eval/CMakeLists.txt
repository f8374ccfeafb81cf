# SPDX-License-Identifier: GPL-3.0-or-later
# bench_eval_roi: `handprobe eval roi` against roi_reference.py (Python + Pillow + NumPy) on the
# same files. Run by hand, never in ctest.
add_executable(bench_eval_roi bench_eval_roi.cpp)
target_link_libraries(bench_eval_roi PRIVATE hp_core_eval opencv_imgcodecs opencv_imgproc)
target_compile_definitions(bench_eval_roi PRIVATE
    HP_ROI_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/roi_reference.py")

# bench_imaging: Google Benchmark of PNG decoding, Pillow resize and blur (when available).
if(benchmark_FOUND)
    add_executable(bench_imaging bench_imaging.cpp)
    target_link_libraries(bench_imaging PRIVATE hp_core_imaging benchmark::benchmark
                                                opencv_imgcodecs opencv_imgproc)
endif()
