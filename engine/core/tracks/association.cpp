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

/// The matcher into `matches` (one slot per hand of `frame`, each -1 on entry).
void matchInto(const FrameDetections& frame, double objectThreshold, double handThreshold,
               double scaleX, double scaleY, int* matches) noexcept
{
    for (std::size_t h = 0; h < frame.hands.size(); ++h) {
        const HandDetection& hand = frame.hands[h];
        if (double(hand.score) <= handThreshold)
            continue;
        const Vec2 c = scaledCenter(hand.box, scaleX, scaleY);
        const double px = c.x + hand.objectOffset.x * scaleX;
        const double py = c.y + hand.objectOffset.y * scaleY;
        // Selects, not branches: which object is nearest is unpredictable.
        double best = std::numeric_limits<double>::infinity();
        int match = -1;
        for (std::size_t o = 0; o < frame.objects.size(); ++o) {
            const ObjectDetection& object = frame.objects[o];
            const Vec2 oc = scaledCenter(object.box, scaleX, scaleY);
            const double d = (oc.x - px) * (oc.x - px) + (oc.y - py) * (oc.y - py);
            // Strict: the first nearest candidate wins a tie (argmin).
            const bool nearer = (double(object.score) >= objectThreshold) & (d < best);
            best = nearer ? d : best;
            match = nearer ? int(o) : match;
        }
        matches[h] = match;
    }
}

} // namespace

void matchHandsToObjects(const FrameDetections& frame, double objectThreshold, double handThreshold,
                         double scaleX, double scaleY, std::vector<int>& matches)
{
    matches.assign(frame.hands.size(), -1);
    matchInto(frame, objectThreshold, handThreshold, scaleX, scaleY, matches.data());
}

std::vector<int> matchHandsToObjects(const FrameDetections& frame, double objectThreshold,
                                     double handThreshold, double scaleX, double scaleY)
{
    std::vector<int> matches;
    matchHandsToObjects(frame, objectThreshold, handThreshold, scaleX, scaleY, matches);
    return matches;
}

VideoHandMatches::VideoHandMatches(std::span<const FrameDetections> frames, double objectThreshold,
                                   double handThreshold)
    : m_objectThreshold(objectThreshold)
    , m_handThreshold(handThreshold)
{
    m_begin.resize(frames.size() + 1);
    m_begin[0] = 0;
    for (std::size_t f = 0; f < frames.size(); ++f)
        m_begin[f + 1] = m_begin[f] + frames[f].hands.size();
    m_matches.assign(m_begin.back(), -1);
    for (std::size_t f = 0; f < frames.size(); ++f)
        matchInto(frames[f], objectThreshold, handThreshold, 1.0, 1.0,
                  m_matches.data() + m_begin[f]);
}

} // namespace hp::core
