# SPDX-License-Identifier: GPL-3.0-or-later
# ACP benchmarks, run by hand (never in ctest):
#   bench_acp_inference: patches/s of the full 12,000-patch ROI protocol on a 1920x1080 frame
#     against the bare trunk+decoder rate, seconds per frame, coarse-preview latency;
#     bench_acp_inference_glibc is the same without tcmalloc, to check the allocator set-up.
#   bench_acp_synth: a short ACP training run on a synthetic world, EPIC-ROI-style AP on
#     held-out synthetic frames against uniform and centre-bias heatmaps.
# Both variants link the one compiled object (the source costs ~30 s to compile).
add_library(bench_acp_inference_objects OBJECT bench_acp_inference.cpp)
target_link_libraries(bench_acp_inference_objects PUBLIC hp_ml_acp hp_ml_base torch)
target_precompile_headers(bench_acp_inference_objects REUSE_FROM hp_ml_models)
foreach(variant IN ITEMS bench_acp_inference bench_acp_inference_glibc)
    add_executable(${variant})
    target_link_libraries(${variant} PRIVATE bench_acp_inference_objects)
endforeach()
if(HP_TCMALLOC_LIBRARY AND NOT HP_SANITIZE)
    target_link_options(bench_acp_inference PRIVATE "LINKER:--no-as-needed")
    target_link_libraries(bench_acp_inference PRIVATE ${HP_TCMALLOC_LIBRARY})
endif()

add_executable(bench_acp_synth bench_acp_synth.cpp)
target_link_libraries(bench_acp_synth PRIVATE hp_ml_acp hp_core_synth hp_core_io hp_core_imaging
                                              nlohmann_json::nlohmann_json)
if(HP_TCMALLOC_LIBRARY AND NOT HP_SANITIZE)
    target_link_options(bench_acp_synth PRIVATE "LINKER:--no-as-needed")
    target_link_libraries(bench_acp_synth PRIVATE ${HP_TCMALLOC_LIBRARY})
endif()
