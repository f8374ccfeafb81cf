// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/framecache.h"

namespace hp::core {

FrameCache::FrameCache(std::size_t capacityBytes)
    : m_capacity(capacityBytes)
    , m_frames(capacityBytes)
{
}

bool FrameCache::get(std::int64_t index, cv::Mat& out)
{
    std::lock_guard lock(m_mutex);
    const cv::Mat* frame = m_frames.find(index);
    if (!frame)
        return false;
    out = *frame;
    return true;
}

bool FrameCache::contains(std::int64_t index) const
{
    std::lock_guard lock(m_mutex);
    return m_frames.contains(index);
}

void FrameCache::put(std::int64_t index, const cv::Mat& frame)
{
    const std::size_t bytes = frame.total() * frame.elemSize();
    std::lock_guard lock(m_mutex);
    m_frames.insert(index, frame, bytes);
}

void FrameCache::clear()
{
    std::lock_guard lock(m_mutex);
    m_frames.clear();
}

std::size_t FrameCache::size() const
{
    std::lock_guard lock(m_mutex);
    return m_frames.size();
}

std::size_t FrameCache::bytes() const
{
    std::lock_guard lock(m_mutex);
    return m_frames.bytes();
}

} // namespace hp::core
