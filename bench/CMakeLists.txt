# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks (never part of ctest): one folder per hot path, each with its own CMakeLists.
find_package(benchmark QUIET)
file(GLOB hp_bench_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_bench_lists)
    get_filename_component(bench_dir ${list_file} DIRECTORY)
    add_subdirectory(${bench_dir})
endforeach()
