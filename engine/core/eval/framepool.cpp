// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eval/framepool.h"

#include "core/base/error.h"
#include "core/base/feedback.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace hp::core {

int workerCount(int requested, std::size_t items) noexcept
{
    int n = requested > 0 ? requested : std::clamp(int(std::thread::hardware_concurrency()), 1, 8);
    return int(std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(n), items)));
}

void forEachItem(std::size_t count, int threads, Feedback& feedback, std::string_view unit,
                 const std::function<void(std::size_t index, int worker)>& work)
{
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::condition_variable wake;
    std::exception_ptr failure;
    std::size_t failedIndex = std::numeric_limits<std::size_t>::max();

    auto run = [&](int worker) {
        while (!stop.load(std::memory_order_relaxed)) {
            const std::size_t i = next.fetch_add(1);
            if (i >= count)
                break;
            try {
                work(i, worker);
            } catch (...) {
                const std::lock_guard lock(mutex);
                if (i < failedIndex) {
                    failedIndex = i;
                    failure = std::current_exception();
                }
                stop = true;
            }
            done.fetch_add(1);
            wake.notify_one();
        }
        wake.notify_one();
    };

    const int workers = workerCount(threads, count);
    std::vector<std::thread> pool;
    pool.reserve(std::size_t(workers));
    for (int w = 0; w < workers; ++w)
        pool.emplace_back(run, w);
    bool canceled = false;
    {
        std::unique_lock lock(mutex);
        while (done.load() < count && !stop.load()) {
            wake.wait_for(lock, std::chrono::milliseconds(100));
            lock.unlock();
            feedback.setProgress(double(done.load()), double(count), unit);
            if (feedback.isCanceled()) {
                canceled = true;
                stop = true;
            }
            lock.lock();
        }
    }
    for (std::thread& t : pool)
        t.join();
    if (failure)
        std::rethrow_exception(failure);
    if (canceled)
        throw CanceledError();
    feedback.setProgress(double(count), double(count), unit);
}

} // namespace hp::core
