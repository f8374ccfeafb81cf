// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace hp::ml::detail {

/// Builds items 0..count-1 with `make(i)` on one background thread, at most `depth` ahead of
/// the consumer, so preparing the next batch overlaps the network's work on this one. next()
/// returns them in order (nullopt after the last) and rethrows the first exception `make`
/// threw. Destruction stops and joins the thread. next() is for one consumer thread.
template <typename T>
class Prefetcher {
public:
    Prefetcher(std::int64_t count, int depth, std::function<T(std::int64_t)> make)
        : m_count(count)
        , m_depth(depth < 1 ? 1 : depth)
        , m_make(std::move(make))
        , m_thread([this] { run(); })
    {
    }
    Prefetcher(const Prefetcher&) = delete;
    Prefetcher& operator=(const Prefetcher&) = delete;
    ~Prefetcher()
    {
        {
            std::lock_guard lock(m_mutex);
            m_stop = true;
        }
        m_changed.notify_all();
        m_thread.join();
    }

    std::optional<T> next()
    {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [&] { return !m_ready.empty() || m_error || m_built == m_count; });
        if (!m_ready.empty()) {
            T item = std::move(m_ready.front());
            m_ready.pop_front();
            lock.unlock();
            m_changed.notify_all();
            return item;
        }
        if (m_error)
            std::rethrow_exception(m_error);
        return std::nullopt;
    }

private:
    void run()
    {
        for (std::int64_t i = 0; i < m_count; ++i) {
            {
                std::unique_lock lock(m_mutex);
                m_changed.wait(lock, [&] { return m_stop || int(m_ready.size()) < m_depth; });
                if (m_stop)
                    return;
            }
            try {
                T item = m_make(i);
                std::lock_guard lock(m_mutex);
                m_ready.push_back(std::move(item));
                ++m_built;
            } catch (...) {
                std::lock_guard lock(m_mutex);
                m_error = std::current_exception();
                m_built = m_count;
                m_changed.notify_all();
                return;
            }
            m_changed.notify_all();
        }
    }

    const std::int64_t m_count;
    const int m_depth;
    std::function<T(std::int64_t)> m_make;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<T> m_ready;
    std::int64_t m_built = 0;
    std::exception_ptr m_error;
    bool m_stop = false;
    std::thread m_thread;
};

} // namespace hp::ml::detail
