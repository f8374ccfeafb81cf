// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/frameprefetcher.h"

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/base/text.h"

#include <algorithm>

namespace hp::core {
namespace {

const VideoInfo& checkedInfo(const std::unique_ptr<VideoReader>& reader)
{
    if (!reader)
        throw InvalidArgument("prefetcher reader", "is null");
    return reader->info();
}

} // namespace

FramePrefetcher::FramePrefetcher(std::unique_ptr<VideoReader> reader,
                                 const PrefetchOptions& options, FrameCallback onFrame,
                                 ErrorCallback onError)
    : m_reader(std::move(reader))
    , m_info(checkedInfo(m_reader))
    , m_options(options)
    , m_onFrame(std::move(onFrame))
    , m_onError(std::move(onError))
    , m_cache(options.cacheBytes)
{
    if (options.framesAhead < 0)
        throw InvalidArgument("frames ahead", str(options.framesAhead, " must not be negative"));
    m_thread = std::thread([this] { run(); });
}

FramePrefetcher::~FramePrefetcher()
{
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_wake.notify_all();
    m_ready.notify_all();
    m_thread.join();
}

void FramePrefetcher::request(std::int64_t index)
{
    if (index < 0 || index >= m_info.frameCount)
        throw InvalidArgument("frame index", str(index, " is outside 0..", m_info.frameCount - 1,
                                                 " of ", m_reader->path().string()));
    {
        std::lock_guard lock(m_mutex);
        m_requested = index;
        m_pending = true;
    }
    m_wake.notify_one();
}

bool FramePrefetcher::tryGet(std::int64_t index, cv::Mat& out)
{
    return m_cache.get(index, out);
}

bool FramePrefetcher::waitFor(std::int64_t index, cv::Mat& out, std::chrono::milliseconds timeout)
{
    request(index);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(m_mutex);
    for (;;) {
        if (m_lastIndex == index) {
            out = m_lastFrame;
            return true;
        }
        if (m_cache.get(index, out))
            return true;
        if (m_errorIndex == index && m_error)
            std::rethrow_exception(m_error);
        if (m_stop || m_ready.wait_until(lock, deadline) == std::cv_status::timeout)
            return m_cache.get(index, out);
    }
}

void FramePrefetcher::run()
{
    std::unique_lock lock(m_mutex);
    while (!m_stop) {
        if (m_pending) {
            const std::int64_t target = m_requested;
            m_pending = false;
            lock.unlock();
            const bool ok = deliver(target);
            lock.lock();
            // Read ahead from the newest delivered frame, unless a newer request is waiting.
            m_aheadNext = target + 1;
            m_aheadEnd =
                ok ? std::min(target + 1 + m_options.framesAhead, m_info.frameCount) : m_aheadNext;
            continue;
        }
        if (m_aheadNext < m_aheadEnd) {
            const std::int64_t next = m_aheadNext++;
            lock.unlock();
            bool failed = false;
            if (!m_cache.contains(next)) {
                try {
                    // Sequential reading: no second (decoded) copy of frames this cache holds.
                    cv::Mat frame;
                    m_reader->seek(next);
                    m_reader->readNext(frame);
                    m_cache.put(next, frame);
                } catch (const Error& e) {
                    // Not requested, so nobody to tell; a request for it reports the error.
                    logMessage(LogLevel::Debug, "video", e.what());
                    failed = true;
                }
            }
            notifyWaiters();
            lock.lock();
            if (failed)
                m_aheadEnd = m_aheadNext;
            continue;
        }
        m_wake.wait(lock);
    }
}

bool FramePrefetcher::deliver(std::int64_t index)
{
    cv::Mat frame;
    if (!m_cache.get(index, frame)) {
        try {
            frame = m_reader->frame(index);
        } catch (const Error& e) {
            // The callback runs before waiters see the error, so both hear of it in order.
            if (m_onError)
                m_onError(index, e.what());
            {
                std::lock_guard lock(m_mutex);
                m_errorIndex = index;
                m_error = std::current_exception();
            }
            m_ready.notify_all();
            return false;
        }
        m_cache.put(index, frame);
    }
    {
        std::lock_guard lock(m_mutex);
        m_lastIndex = index;
        m_lastFrame = frame;
        if (m_errorIndex == index)
            m_error = nullptr;
    }
    m_ready.notify_all();
    if (m_onFrame)
        m_onFrame(index, frame);
    return true;
}

void FramePrefetcher::notifyWaiters()
{
    // Taking the lock orders this after a waiter's check, so the wake-up cannot be lost.
    {
        std::lock_guard lock(m_mutex);
    }
    m_ready.notify_all();
}

} // namespace hp::core
