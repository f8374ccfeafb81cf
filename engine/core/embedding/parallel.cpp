// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/embedding/parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace hp::core::detail {

int embeddingThreads(int requested) noexcept
{
    if (requested > 0)
        return requested;
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

void parallelFor(std::int64_t n, int threads, std::int64_t minChunk,
                 const std::function<void(std::int64_t, std::int64_t)>& work)
{
    if (n <= 0)
        return;
    const std::int64_t parts =
        std::clamp<std::int64_t>(n / std::max<std::int64_t>(1, minChunk), 1, std::max(1, threads));
    if (parts == 1)
        return work(0, n);
    const std::int64_t chunk = (n + parts - 1) / parts;
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(parts));
    std::vector<std::thread> pool;
    auto run = [&](std::int64_t p) {
        try {
            work(p * chunk, std::min(n, (p + 1) * chunk));
        } catch (...) {
            errors[std::size_t(p)] = std::current_exception();
        }
    };
    for (std::int64_t p = 1; p < parts; ++p)
        pool.emplace_back(run, p);
    run(0);
    for (auto& t : pool)
        t.join();
    for (auto& e : errors)
        if (e)
            std::rethrow_exception(e);
}

} // namespace hp::core::detail
