# SPDX-License-Identifier: GPL-3.0-or-later
# Exact cosine nearest neighbours (reference §8), torch-free.
hp_add_core_module(neighbours
    SOURCES cosineindex.cpp dotkernel.cpp
    PUBLIC_LIBS hp_core_base
    PRIVATE_LIBS Eigen3::Eigen Threads::Threads)
# The AVX2 kernel is only called after a run-time CPU check.
set_source_files_properties(dotkernel.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
