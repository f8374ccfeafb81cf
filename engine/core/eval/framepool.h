// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

namespace hp::core {

class Feedback;

/// How many worker threads a benchmark uses for `requested` (0: the CPU count, at most 8) and
/// `items` pieces of work.
int workerCount(int requested, std::size_t items) noexcept;

/// Runs `work(index, worker)` for every index in [0, count) on workerCount(threads, count)
/// threads (worker in [0, workerCount)), so callers can keep one accumulator per worker. The
/// calling thread reports progress (`unit`, e.g. "frames") and polls cancellation; workers stop
/// taking new items after a cancel or an error. Rethrows the failure of the lowest failing
/// index (CanceledError after a cancel). `work` must be thread-safe across workers.
void forEachItem(std::size_t count, int threads, Feedback& feedback, std::string_view unit,
                 const std::function<void(std::size_t index, int worker)>& work);

} // namespace hp::core
