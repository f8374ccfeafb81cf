# SPDX-License-Identifier: GPL-3.0-or-later
# Exact cosine nearest neighbours (reference §8), torch-free; FAISS search when found.
if(HP_FAISS_FOUND)
    set(hp_faiss_source faissindex.cpp)
    set(hp_faiss_library hp_faiss)
else()
    set(hp_faiss_source nofaiss.cpp)
    set(hp_faiss_library)
endif()
hp_add_core_module(neighbours
    SOURCES cosineindex.cpp dotkernel.cpp ${hp_faiss_source}
    PUBLIC_LIBS hp_core_base
    PRIVATE_LIBS Eigen3::Eigen Threads::Threads ${hp_faiss_library})
# The AVX2 kernel is only called after a run-time CPU check.
set_source_files_properties(dotkernel.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
