# SPDX-License-Identifier: GPL-3.0-or-later
# bench_io: HOA pickle read + protobuf decode (frames/s), HOA encode, .npy write/read (GB/s).
# Google Benchmark; run by hand, never in ctest.
if(benchmark_FOUND)
    add_executable(bench_io bench_io.cpp)
    target_link_libraries(bench_io PRIVATE hp_core_io benchmark::benchmark)
endif()
