// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/loader.h"

#include "core/base/threadpriority.h"
#include "ml/states/samplerng.h"

#include <algorithm>

namespace hp::ml {

BatchLoader::BatchLoader(const StatesDataset& dataset, std::vector<std::int64_t> order,
                         int batchSize, std::int64_t maxBatches, std::uint64_t seed, int epoch,
                         int workers, int queueDepth)
    : m_dataset(dataset)
    , m_order(std::move(order))
    , m_batchSize(std::max(1, batchSize))
    , m_seed(seed)
    , m_epoch(epoch)
    , m_queueDepth(std::max(1, queueDepth))
{
    const std::int64_t all = (std::int64_t(m_order.size()) + m_batchSize - 1) / m_batchSize;
    m_batches = maxBatches > 0 ? std::min(all, maxBatches) : all;
    for (int i = 0; i < std::max(1, workers); ++i)
        m_threads.emplace_back([this] { work(); });
}

BatchLoader::~BatchLoader()
{
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_changed.notify_all();
    for (auto& t : m_threads)
        t.join();
}

void BatchLoader::work()
{
    core::setThreadNice(5); // this thread only: the step keeps the cores
    for (;;) {
        std::int64_t index;
        {
            std::unique_lock lock(m_mutex);
            m_changed.wait(lock, [&] {
                return m_stop || m_error || m_nextToBuild >= m_batches ||
                       m_nextToBuild < m_nextToTake + m_queueDepth;
            });
            if (m_stop || m_error || m_nextToBuild >= m_batches)
                return;
            index = m_nextToBuild++;
        }
        try {
            const std::int64_t first = index * m_batchSize;
            const int items =
                int(std::min<std::int64_t>(m_batchSize, std::int64_t(m_order.size()) - first));
            std::unique_ptr<Batch> batch;
            {
                std::lock_guard lock(m_mutex);
                if (!m_free.empty() && m_free.back()->items == items) {
                    batch = std::move(m_free.back()); // build() overwrites every value
                    m_free.pop_back();
                }
            }
            if (!batch)
                batch = std::make_unique<Batch>(batchLayout(m_dataset.method()), items,
                                                m_dataset.imageSize());
            for (int slot = 0; slot < items; ++slot) {
                SampleRng rng(m_seed, std::uint64_t(m_epoch), std::uint64_t(first + slot));
                m_dataset.build(m_order[std::size_t(first + slot)], rng, *batch, slot);
                if (slot % 16 == 0) {
                    std::lock_guard lock(m_mutex);
                    if (m_stop)
                        return;
                }
            }
            std::lock_guard lock(m_mutex);
            m_ready.emplace(index, std::move(batch));
        } catch (...) {
            std::lock_guard lock(m_mutex);
            if (!m_error)
                m_error = std::current_exception();
        }
        m_changed.notify_all();
    }
}

void BatchLoader::recycle(std::unique_ptr<Batch> batch)
{
    std::lock_guard lock(m_mutex);
    if (batch && m_free.size() < m_threads.size() + std::size_t(m_queueDepth))
        m_free.push_back(std::move(batch));
}

std::unique_ptr<Batch> BatchLoader::next()
{
    std::unique_lock lock(m_mutex);
    if (m_nextToTake >= m_batches)
        return nullptr;
    m_changed.wait(lock, [&] { return m_error || m_ready.count(m_nextToTake) > 0; });
    if (m_error)
        std::rethrow_exception(m_error);
    auto it = m_ready.find(m_nextToTake);
    std::unique_ptr<Batch> batch = std::move(it->second);
    m_ready.erase(it);
    ++m_nextToTake;
    lock.unlock();
    m_changed.notify_all();
    return batch;
}

} // namespace hp::ml
