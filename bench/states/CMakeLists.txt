# SPDX-License-Identifier: GPL-3.0-or-later
# State features: training throughput (vs the pure step and PyTorch) and nearest neighbours.
add_executable(bench_states_train bench_states_train.cpp)
target_link_libraries(bench_states_train PRIVATE hp_ml_states nlohmann_json::nlohmann_json
                                                 opencv_imgproc)
target_compile_definitions(bench_states_train PRIVATE HP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(HP_TCMALLOC_LIBRARY AND NOT HP_SANITIZE)
    target_link_options(bench_states_train PRIVATE "LINKER:--no-as-needed")
    target_link_libraries(bench_states_train PRIVATE ${HP_TCMALLOC_LIBRARY})
endif()
if(benchmark_FOUND)
    add_executable(bench_neighbours bench_neighbours.cpp)
    target_link_libraries(bench_neighbours PRIVATE hp_core_neighbours benchmark::benchmark)
endif()
