// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/association.h"

#include <limits>

namespace hp::core {

namespace {

/// Box centre after scaling, computed as the reference does (`scale` then `center`).
Vec2 scaledCenter(const Box& b, double sx, double sy) noexcept
{
    return {(b.left * sx + b.right * sx) / 2, (b.top * sy + b.bottom * sy) / 2};
}

} // namespace

void matchHandsToObjects(const FrameDetections& frame, double objectThreshold, double handThreshold,
                         double scaleX, double scaleY, std::vector<int>& matches)
{
    matches.assign(frame.hands.size(), -1);
    for (std::size_t h = 0; h < frame.hands.size(); ++h) {
        const HandDetection& hand = frame.hands[h];
        if (double(hand.score) <= handThreshold)
            continue;
        const Vec2 c = scaledCenter(hand.box, scaleX, scaleY);
        const double px = c.x + hand.objectOffset.x * scaleX;
        const double py = c.y + hand.objectOffset.y * scaleY;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t o = 0; o < frame.objects.size(); ++o) {
            const ObjectDetection& object = frame.objects[o];
            if (!(double(object.score) >= objectThreshold))
                continue;
            const Vec2 oc = scaledCenter(object.box, scaleX, scaleY);
            const double d = (oc.x - px) * (oc.x - px) + (oc.y - py) * (oc.y - py);
            if (d < best) { // strict: the first nearest candidate wins a tie (argmin)
                best = d;
                matches[h] = int(o);
            }
        }
    }
}

std::vector<int> matchHandsToObjects(const FrameDetections& frame, double objectThreshold,
                                     double handThreshold, double scaleX, double scaleY)
{
    std::vector<int> matches;
    matchHandsToObjects(frame, objectThreshold, handThreshold, scaleX, scaleY, matches);
    return matches;
}

} // namespace hp::core
