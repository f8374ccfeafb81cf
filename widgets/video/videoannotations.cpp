// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/videoannotations.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <limits>

namespace hp::ui {

void VideoDetections::resize(std::int64_t frameCount)
{
    while (this->frameCount() < frameCount) {
        m_handBegin.push_back(m_handBegin.back());
        m_objectBegin.push_back(m_objectBegin.back());
    }
}

void VideoDetections::add(std::int64_t frameIndex, const core::FrameDetections& frame)
{
    if (frameIndex < frameCount())
        throw core::InvalidArgument(
            "detection frame", core::str(frameIndex, " is not after frame ", frameCount() - 1));
    constexpr auto kMax = std::numeric_limits<std::uint32_t>::max();
    if (m_hands.size() + frame.hands.size() >= kMax ||
        m_objects.size() + frame.objects.size() >= kMax)
        throw core::InvalidArgument("detections", "more than 4 billion boxes in one video");
    resize(frameIndex);
    for (const core::HandDetection& h : frame.hands)
        m_hands.push_back({float(h.box.left), float(h.box.top), float(h.box.right),
                           float(h.box.bottom), h.score, float(h.objectOffset.x),
                           float(h.objectOffset.y), h.state, h.side});
    for (const core::ObjectDetection& o : frame.objects)
        m_objects.push_back({float(o.box.left), float(o.box.top), float(o.box.right),
                             float(o.box.bottom), o.score});
    m_handBegin.push_back(std::uint32_t(m_hands.size()));
    m_objectBegin.push_back(std::uint32_t(m_objects.size()));
}

std::span<const VideoDetections::Hand>
VideoDetections::hands(std::int64_t frameIndex) const noexcept
{
    if (frameIndex < 0 || frameIndex >= frameCount())
        return {};
    const auto i = std::size_t(frameIndex);
    return std::span(m_hands).subspan(m_handBegin[i], m_handBegin[i + 1] - m_handBegin[i]);
}

std::span<const VideoDetections::Object>
VideoDetections::objects(std::int64_t frameIndex) const noexcept
{
    if (frameIndex < 0 || frameIndex >= frameCount())
        return {};
    const auto i = std::size_t(frameIndex);
    return std::span(m_objects).subspan(m_objectBegin[i], m_objectBegin[i + 1] - m_objectBegin[i]);
}

core::FrameDetections VideoDetections::frame(std::int64_t frameIndex) const
{
    core::FrameDetections out;
    out.frameNumber = std::int32_t(frameIndex + 1);
    for (const Hand& h : hands(frameIndex))
        out.hands.push_back(
            {{h.left, h.top, h.right, h.bottom}, h.score, h.state, {h.offsetX, h.offsetY}, h.side});
    for (const Object& o : objects(frameIndex))
        out.objects.push_back({{o.left, o.top, o.right, o.bottom}, o.score});
    return out;
}

void VideoAnnotations::finish()
{
    std::stable_sort(tracks.begin(), tracks.end(), [](const TrackSpan& a, const TrackSpan& b) {
        return a.startFrame != b.startFrame ? a.startFrame < b.startFrame
                                            : a.trackIndex < b.trackIndex;
    });
    std::stable_sort(
        narrations.begin(), narrations.end(),
        [](const NarrationSpan& a, const NarrationSpan& b) { return a.startFrame < b.startFrame; });
    std::stable_sort(marks.begin(), marks.end(),
                     [](const FrameMark& a, const FrameMark& b) { return a.frame < b.frame; });
    m_links.clear();
    for (std::size_t row = 0; row < tracks.size(); ++row)
        for (const core::TrackEntry& e : tracks[row].entries)
            m_links.push_back({e.frame, e.object, int(row)});
    std::sort(m_links.begin(), m_links.end(), [](const Link& a, const Link& b) {
        return a.frame != b.frame ? a.frame < b.frame : a.object < b.object;
    });
}

int VideoAnnotations::trackOfObject(int frame, int objectIndex) const noexcept
{
    const auto it =
        std::lower_bound(m_links.begin(), m_links.end(), Link{frame, objectIndex, 0},
                         [](const Link& a, const Link& b) {
                             return a.frame != b.frame ? a.frame < b.frame : a.object < b.object;
                         });
    return it != m_links.end() && it->frame == frame && it->object == objectIndex ? it->row : -1;
}

int VideoAnnotations::rowOfTrackId(std::int64_t trackId) const noexcept
{
    for (std::size_t row = 0; row < tracks.size(); ++row)
        if (tracks[row].trackId == trackId)
            return int(row);
    return -1;
}

int VideoAnnotations::rowOfTrackIndex(int trackIndex) const noexcept
{
    for (std::size_t row = 0; row < tracks.size(); ++row)
        if (tracks[row].trackIndex == trackIndex)
            return int(row);
    return -1;
}

} // namespace hp::ui
