# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer harnesses for the readers of untrusted files (configured only with clang and
# -DHP_BUILD_FUZZ=ON; fuzz/run.sh builds and runs them). The modules they read through, and
# what those link, are instrumented for coverage, and everything runs under AddressSanitizer
# and UBSan.
set(hp_fuzz_instrument -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
set(hp_fuzz_link -fsanitize=fuzzer,address,undefined)
foreach(lib hp_core_base hp_core_geom hp_core_io hp_core_imaging hp_core_roi)
    target_compile_options(${lib} PRIVATE ${hp_fuzz_instrument})
endforeach()
# name -> the module holding its reader
set(hp_fuzz_targets pickle:hp_core_io hoa:hp_core_io npy:hp_core_io xz:hp_core_io csv:hp_core_io
                    png:hp_core_imaging coco:hp_core_roi)
foreach(target_spec IN LISTS hp_fuzz_targets)
    string(REPLACE ":" ";" target_spec ${target_spec})
    list(GET target_spec 0 name)
    list(GET target_spec 1 lib)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    target_compile_options(fuzz_${name} PRIVATE ${hp_fuzz_instrument})
    target_link_options(fuzz_${name} PRIVATE ${hp_fuzz_link})
endforeach()
