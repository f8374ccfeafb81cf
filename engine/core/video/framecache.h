// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/video/lrucache.h"

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <cstdint>
#include <mutex>

namespace hp::core {

/// Thread-safe LRU cache of decoded BGR frames by frame index, bounded in bytes (the
/// prefetcher's store, usable on its own). Frames are shared, not copied: put() keeps the
/// caller's buffer and get() returns a header onto the cached pixels, so treat both as
/// read-only (clone() before drawing into one).
class FrameCache {
public:
    explicit FrameCache(std::size_t capacityBytes = std::size_t(256) << 20);

    /// Frame `index` into `out` (shared pixels) and marks it most recently used; false when
    /// absent.
    bool get(std::int64_t index, cv::Mat& out);
    bool contains(std::int64_t index) const;
    /// Stores `frame` (costing its pixel bytes) under `index`, evicting the least recently
    /// used frames to stay within capacity; a frame larger than the capacity is not kept.
    void put(std::int64_t index, const cv::Mat& frame);
    void clear();

    std::size_t size() const;
    std::size_t bytes() const;
    std::size_t capacity() const noexcept { return m_capacity; }

private:
    const std::size_t m_capacity;
    mutable std::mutex m_mutex;
    LruCache<cv::Mat> m_frames;
};

} // namespace hp::core
