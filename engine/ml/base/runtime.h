// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

namespace hp::ml {

/// What the process' LibTorch runs on, for `handprobe --version`, logs and job records.
struct RuntimeInfo {
    std::string torchVersion;
    int threads = 0;              ///< intra-op threads LibTorch uses now
    int interopThreads = 0;       ///< inter-op threads
    std::string blasLibrary;      ///< resolved path of the BLAS shared object in the process
    bool blasIsReference = false; ///< the slow reference BLAS (4.6 vs 179 GFLOP/s measured here)
    std::string allocator;        ///< "tcmalloc" when it is linked or preloaded, else "glibc"
    bool cudaAvailable = false;
    int cudaDevices = 0;
};

/// Configures LibTorch once at start-up. Debian's build defaults to one thread; we use
/// `threads` (0 = the number of cores, or $HP_THREADS when set). Thread-safe, idempotent.
void configureRuntime(int threads = 0);

RuntimeInfo runtimeInfo();

/// One line for logs: "torch 1.13.1, 2 threads, OpenBLAS (pthread), tcmalloc, CPU only".
std::string describeRuntime(const RuntimeInfo& info);

/// Warnings about a slow set-up (reference BLAS, glibc malloc), empty when all is well.
std::string runtimeWarnings(const RuntimeInfo& info);

} // namespace hp::ml
