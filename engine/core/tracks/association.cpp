// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/association.h"

#include <limits>

namespace hp::core {

std::vector<int> matchHandsToObjects(const FrameDetections& frame, double objectThreshold,
                                     double handThreshold, double scaleX, double scaleY)
{
    std::vector<int> matches(frame.hands.size(), -1);
    for (std::size_t h = 0; h < frame.hands.size(); ++h) {
        const HandDetection& hand = frame.hands[h];
        if (double(hand.score) <= handThreshold)
            continue;
        // Scale first, then take centres, as the reference does (`scale` then `center`).
        const Vec2 c = hand.box.scaled(scaleX, scaleY).center();
        const double px = c.x + hand.objectOffset.x * scaleX;
        const double py = c.y + hand.objectOffset.y * scaleY;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t o = 0; o < frame.objects.size(); ++o) {
            const ObjectDetection& object = frame.objects[o];
            if (!(double(object.score) >= objectThreshold))
                continue;
            const Vec2 oc = object.box.scaled(scaleX, scaleY).center();
            const double d = (oc.x - px) * (oc.x - px) + (oc.y - py) * (oc.y - py);
            if (d < best) { // strict: the first nearest candidate wins a tie (argmin)
                best = d;
                matches[h] = int(o);
            }
        }
    }
    return matches;
}

} // namespace hp::core
