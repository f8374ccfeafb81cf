// SPDX-License-Identifier: GPL-3.0-or-later
// Splits a loop over rows into contiguous chunks on a few threads (PCA blocks, t-SNE points).
#pragma once

#include <cstdint>
#include <functional>

namespace hp::core::detail {

/// Threads to use for `requested` (0: the hardware's), at least 1.
int embeddingThreads(int requested) noexcept;

/// Calls `work(begin, end)` for contiguous chunks covering [0, n), on up to `threads` threads
/// (never more than n / minChunk), and returns when all are done. The chunk boundaries depend
/// only on n, threads and minChunk. Exceptions from `work` are rethrown on the calling thread
/// (the first one; the other chunks still finish).
void parallelFor(std::int64_t n, int threads, std::int64_t minChunk,
                 const std::function<void(std::int64_t, std::int64_t)>& work);

} // namespace hp::core::detail
