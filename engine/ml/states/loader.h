// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/states/dataset.h"

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace hp::ml {

/// Builds the batches of one epoch on worker threads, ahead of the training step, in a
/// bounded queue (at most `queueDepth` batches built and not yet taken). Sample i of the epoch
/// draws from SampleRng(seed, epoch, i), so the batches are the same for any number of
/// workers. The last batch may be partial (drop_last=False). Workers run at a lower scheduling
/// priority than the training threads, so they fill idle cycles rather than preempting it.
///
/// next() is called from one thread; destruction stops and joins the workers.
class BatchLoader {
public:
    BatchLoader(const StatesDataset& dataset, std::vector<std::int64_t> order, int batchSize,
                std::int64_t maxBatches, std::uint64_t seed, int epoch, int workers,
                int queueDepth);
    BatchLoader(const BatchLoader&) = delete;
    BatchLoader& operator=(const BatchLoader&) = delete;
    ~BatchLoader();

    std::int64_t batchCount() const noexcept { return m_batches; }
    /// The next batch, or nullptr after the last. Rethrows the first exception a worker hit
    /// (an unreadable strip, as core::FileError).
    std::unique_ptr<Batch> next();
    /// Hands a batch from next() back once nothing reads it any more (after the step): a
    /// later batch of the same size is built into its buffers, so steady-state loading
    /// neither allocates nor page-faults a fresh batch (~25 MB at batch 64, 128 px, 2 views).
    /// Optional; thread-safe with the workers.
    void recycle(std::unique_ptr<Batch> batch);

private:
    void work();

    const StatesDataset& m_dataset;
    std::vector<std::int64_t> m_order;
    int m_batchSize;
    std::int64_t m_batches;
    std::uint64_t m_seed;
    int m_epoch;
    int m_queueDepth;

    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::int64_t m_nextToBuild = 0;
    std::int64_t m_nextToTake = 0;
    std::map<std::int64_t, std::unique_ptr<Batch>> m_ready;
    std::vector<std::unique_ptr<Batch>> m_free; ///< recycled, at most m_queueDepth + workers
    std::exception_ptr m_error;
    bool m_stop = false;
    std::vector<std::thread> m_threads;
};

} // namespace hp::ml
