# SPDX-License-Identifier: GPL-3.0-or-later
# ACP benchmarks, run by hand (never in ctest):
#   bench_acp_inference: patches/s of the full 12,000-patch ROI protocol on a 1920x1080 frame
#     against the bare trunk+decoder rate, seconds per frame, coarse-preview latency;
#     bench_acp_inference_glibc is the same without tcmalloc, to check the allocator set-up.
#   bench_acp_synth: a short ACP training run on a synthetic world, EPIC-ROI-style AP on
#     held-out synthetic frames against uniform and centre-bias heatmaps.
foreach(variant IN ITEMS bench_acp_inference bench_acp_inference_glibc)
    add_executable(${variant} bench_acp_inference.cpp)
    target_link_libraries(${variant} PRIVATE hp_ml_acp hp_ml_base torch)
    target_precompile_headers(${variant} REUSE_FROM hp_ml_models)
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
