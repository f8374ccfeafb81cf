// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/sanitize.h"

#include <algorithm>
#include <cmath>

namespace hp::core {
namespace {

bool finiteBox(const Box& b) noexcept
{
    return std::isfinite(b.left) && std::isfinite(b.top) && std::isfinite(b.right) &&
           std::isfinite(b.bottom);
}

/// Clips `box` to [0,1] (counting it) or returns false when it must be rejected.
bool cleanBox(Box& box, DetectionCleanup& cleanup) noexcept
{
    if (!finiteBox(box) || box.left > box.right || box.top > box.bottom)
        return false;
    const Box clipped = box.clamped(0.0, 1.0);
    if (!(clipped == box)) {
        box = clipped;
        ++cleanup.clipped;
    }
    return true;
}

} // namespace

DetectionCleanup sanitizeDetections(std::span<FrameDetections> frames) noexcept
{
    DetectionCleanup cleanup;
    for (FrameDetections& frame : frames) {
        for (ObjectDetection& object : frame.objects) {
            if (object.score == kRejectedScore)
                continue; // already neutralised
            if (std::isnan(object.score) || !cleanBox(object.box, cleanup)) {
                object = ObjectDetection{Box{}, kRejectedScore};
                ++cleanup.rejected;
            }
        }
        for (HandDetection& hand : frame.hands) {
            if (hand.score == kRejectedScore)
                continue;
            const bool finiteOffset =
                std::isfinite(hand.objectOffset.x) && std::isfinite(hand.objectOffset.y);
            if (std::isnan(hand.score) || !finiteOffset || !cleanBox(hand.box, cleanup)) {
                hand.box = Box{};
                hand.score = kRejectedScore;
                hand.objectOffset = {};
                ++cleanup.rejected;
                continue;
            }
            const Vec2 o{std::clamp(hand.objectOffset.x, -1.0, 1.0),
                         std::clamp(hand.objectOffset.y, -1.0, 1.0)};
            if (o.x != hand.objectOffset.x || o.y != hand.objectOffset.y) {
                hand.objectOffset = o;
                ++cleanup.clipped;
            }
        }
    }
    return cleanup;
}

} // namespace hp::core
