// SPDX-License-Identifier: GPL-3.0-or-later
// Small builders for hand-written detection sequences.
#pragma once

#include "core/geom/detections.h"

#include <vector>

namespace hp::test {

inline core::ObjectDetection object(double l, double t, double r, double b, float score = 0.9f)
{
    return {{l, t, r, b}, score};
}

inline core::HandDetection hand(core::HandSide side, core::Box box, float score,
                                core::Vec2 offset = {},
                                core::HandState state = core::HandState::PortableObject)
{
    core::HandDetection h;
    h.side = side;
    h.box = box;
    h.score = score;
    h.objectOffset = offset;
    h.state = state;
    return h;
}

inline core::FrameDetections frame(std::vector<core::ObjectDetection> objects,
                                   std::vector<core::HandDetection> hands = {})
{
    core::FrameDetections f;
    f.objects = std::move(objects);
    f.hands = std::move(hands);
    return f;
}

/// `count` frames holding `objects` each.
inline std::vector<core::FrameDetections> repeat(int count,
                                                 std::vector<core::ObjectDetection> objects)
{
    return std::vector<core::FrameDetections>(std::size_t(count), frame(std::move(objects)));
}

inline void append(std::vector<core::FrameDetections>& to,
                   const std::vector<core::FrameDetections>& more)
{
    to.insert(to.end(), more.begin(), more.end());
}

} // namespace hp::test
