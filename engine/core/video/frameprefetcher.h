// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/video/framecache.h"
#include "core/video/videoreader.h"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace hp::core {

struct PrefetchOptions {
    /// Frames decoded past the last requested one while the thread is otherwise idle.
    int framesAhead = 30;
    /// Budget of the BGR frame cache shared by requests and read-ahead.
    std::size_t cacheBytes = std::size_t(256) << 20;
};

/// A decode thread for playback and scrubbing (the GUI's video view): request() a frame, the
/// thread decodes it (or finds it cached) and hands it to the frame callback, then keeps
/// decoding the next `framesAhead` frames into the cache, so sequential playback is served
/// from memory. When requests arrive faster than frames decode, only the latest is decoded:
/// older pending requests are dropped.
///
/// Owns its VideoReader and uses it only on its own thread. request(), tryGet(), waitFor()
/// and info() may be called from any thread. The callbacks run on the decode thread: keep
/// them short (post the frame to the GUI thread), and never destroy the prefetcher from one.
/// The destructor stops the thread after the frame being decoded.
class FramePrefetcher {
public:
    /// `frame` is read-only and shares the cache's pixels (see FrameCache).
    using FrameCallback = std::function<void(std::int64_t index, const cv::Mat& frame)>;
    /// `message` is the one-line error (FileError text naming the file and frame).
    using ErrorCallback = std::function<void(std::int64_t index, const std::string& message)>;

    /// Starts the thread. Throws InvalidArgument for a null reader or bad options.
    explicit FramePrefetcher(std::unique_ptr<VideoReader> reader,
                             const PrefetchOptions& options = {}, FrameCallback onFrame = {},
                             ErrorCallback onError = {});
    FramePrefetcher(const FramePrefetcher&) = delete;
    FramePrefetcher& operator=(const FramePrefetcher&) = delete;
    ~FramePrefetcher();

    const VideoInfo& info() const noexcept { return m_info; }

    /// Asks for frame `index`, replacing any request not yet started. Never blocks on
    /// decoding. Throws InvalidArgument outside [0, frameCount).
    void request(std::int64_t index);
    /// Frame `index` when it is already cached (shared, read-only); false otherwise.
    bool tryGet(std::int64_t index, cv::Mat& out);
    /// Requests frame `index` and waits up to `timeout` for it; true with the frame in `out`
    /// (shared, read-only), false on timeout (or when a later request replaced it).
    /// Rethrows the reader's error (FileError) when that frame failed to decode.
    bool waitFor(std::int64_t index, cv::Mat& out, std::chrono::milliseconds timeout);

private:
    void run();
    /// Decodes or finds `index`, stores it and reports it; returns false when it failed.
    bool deliver(std::int64_t index);
    /// Wakes waitFor() callers after the cache or the error changed.
    void notifyWaiters();

    std::unique_ptr<VideoReader> m_reader;
    const VideoInfo m_info;
    const PrefetchOptions m_options;
    FrameCallback m_onFrame;
    ErrorCallback m_onError;
    FrameCache m_cache;

    std::mutex m_mutex;
    std::condition_variable m_wake;  ///< the thread: a request or stop
    std::condition_variable m_ready; ///< waiters: a frame or an error arrived
    bool m_stop = false;
    bool m_pending = false;
    std::int64_t m_requested = 0;
    std::int64_t m_aheadNext = 0;
    std::int64_t m_aheadEnd = 0;
    std::int64_t m_lastIndex = -1; ///< the last delivered frame, kept even if evicted
    cv::Mat m_lastFrame;
    std::int64_t m_errorIndex = -1;
    std::exception_ptr m_error;
    std::thread m_thread;
};

} // namespace hp::core
