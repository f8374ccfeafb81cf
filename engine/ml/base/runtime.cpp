// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/base/runtime.h"

#include "core/base/text.h"

#include <torch/torch.h>

#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <link.h>
#include <mutex>
#include <thread>

namespace hp::ml {
namespace {

std::string loadedLibrary(std::string_view needle)
{
    struct Search {
        std::string_view needle;
        std::string found;
    } search{needle, {}};
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            auto* s = static_cast<Search*>(data);
            const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
            if (name.find(s->needle) != std::string_view::npos) {
                s->found = std::string(name);
                return 1;
            }
            return 0;
        },
        &search);
    return search.found;
}

int threadsFromEnvironment()
{
    if (const char* env = std::getenv("HP_THREADS")) {
        const int n = std::atoi(env);
        if (n > 0)
            return n;
    }
    return 0;
}

} // namespace

void configureRuntime(int threads)
{
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    if (threads <= 0)
        threads = threadsFromEnvironment();
    if (threads <= 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    if (torch::get_num_threads() != threads)
        torch::set_num_threads(threads);
}

RuntimeInfo runtimeInfo()
{
    RuntimeInfo info;
    info.torchVersion = TORCH_VERSION;
    info.threads = torch::get_num_threads();
    info.interopThreads = torch::get_num_interop_threads();
    const std::string blas = loadedLibrary("libblas");
    std::error_code ec;
    info.blasLibrary =
        blas.empty() ? std::string("(none)") : std::filesystem::canonical(blas, ec).string();
    if (ec)
        info.blasLibrary = blas;
    info.blasIsReference = info.blasLibrary.find("/blas/") != std::string::npos;
    info.allocator = loadedLibrary("tcmalloc").empty() ? "glibc" : "tcmalloc";
    info.cudaAvailable = torch::cuda::is_available();
    info.cudaDevices = info.cudaAvailable ? int(torch::cuda::device_count()) : 0;
    return info;
}

std::string describeRuntime(const RuntimeInfo& info)
{
    std::string blas = "reference BLAS";
    if (info.blasLibrary.find("openblas") != std::string::npos)
        blas = info.blasLibrary.find("pthread") != std::string::npos ? "OpenBLAS (pthread)"
                                                                     : "OpenBLAS";
    else if (!info.blasIsReference)
        blas = info.blasLibrary;
    return core::str("torch ", info.torchVersion, ", ", info.threads, " threads, ", blas, ", ",
                     info.allocator, ", ",
                     info.cudaAvailable ? core::str(info.cudaDevices, " CUDA device(s)")
                                        : std::string("CPU only"));
}

std::string runtimeWarnings(const RuntimeInfo& info)
{
    std::string out;
    if (info.blasIsReference)
        out += "the reference BLAS is in use (about 40x slower); install libopenblas0-pthread\n";
    if (info.allocator != "tcmalloc")
        out += "glibc malloc is in use; tcmalloc (libtcmalloc-minimal4) is about 2x faster for "
               "large batches\n";
    return out;
}

} // namespace hp::ml
