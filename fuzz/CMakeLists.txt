# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer harnesses for the readers of untrusted files (configured only with clang and
# -DHP_BUILD_FUZZ=ON; fuzz/run.sh builds and runs them). The io module and what it links are
# instrumented for coverage, and everything runs under AddressSanitizer and UBSan.
set(hp_fuzz_instrument -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
set(hp_fuzz_link -fsanitize=fuzzer,address,undefined)
foreach(lib hp_core_base hp_core_geom hp_core_io)
    target_compile_options(${lib} PRIVATE ${hp_fuzz_instrument})
endforeach()
foreach(name pickle hoa npy)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE hp_core_io)
    target_compile_options(fuzz_${name} PRIVATE ${hp_fuzz_instrument})
    target_link_options(fuzz_${name} PRIVATE ${hp_fuzz_link})
endforeach()
