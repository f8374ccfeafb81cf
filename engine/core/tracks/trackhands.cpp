// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/trackhands.h"

#include "core/base/error.h"
#include "core/tracks/association.h"

#include <algorithm>
#include <array>
#include <limits>

namespace hp::core {

namespace {

/// associateTrackHands with `matchesOf(frameIndex)` giving the matches of a frame with hands.
template <class MatchesOf>
std::vector<int> associate(const ObjectTrack& track, std::span<const FrameDetections> frames,
                           const TrackHandOptions& options, MatchesOf matchesOf)
{
    std::vector<int> picked(track.entries.size(), -1);
    std::array<int, 2> sideCount{0, 0};
    for (std::size_t e = 0; e < track.entries.size(); ++e) {
        const TrackEntry& entry = track.entries[e];
        const FrameDetections& frame = frames[std::size_t(entry.frame)];
        if (frame.hands.empty())
            continue;
        const std::span<const int> matches = matchesOf(std::size_t(entry.frame));

        std::array<float, 2> sideMax{-std::numeric_limits<float>::infinity(),
                                     -std::numeric_limits<float>::infinity()};
        for (const HandDetection& hand : frame.hands) {
            float& best = sideMax[hand.side == HandSide::Left ? 0 : 1];
            best = std::max(best, hand.score);
        }
        std::array<int, 2> kept{-1, -1};
        for (std::size_t h = 0; h < frame.hands.size(); ++h) {
            const HandDetection& hand = frame.hands[h];
            const int s = hand.side == HandSide::Left ? 0 : 1;
            if (matches[h] == entry.object && kept[s] < 0 && hand.score >= sideMax[s])
                kept[s] = int(h);
        }

        if (kept[0] >= 0 && kept[1] >= 0) {
            ++sideCount[0];
            ++sideCount[1];
            const HandSide best = sideCount[0] > sideCount[1] ? HandSide::Left : HandSide::Right;
            if (options.quirks.frameHandIndexing)
                picked[e] = frame.hands[0].side == best ? 0 : 1;
            else
                picked[e] = kept[best == HandSide::Left ? 0 : 1];
        } else if (kept[0] >= 0 || kept[1] >= 0) {
            const int s = kept[0] >= 0 ? 0 : 1;
            ++sideCount[s];
            picked[e] = kept[s];
        }
    }
    return picked;
}

} // namespace

std::vector<int> associateTrackHands(const ObjectTrack& track,
                                     std::span<const FrameDetections> frames,
                                     const TrackHandOptions& options)
{
    std::vector<int> matches;
    return associate(track, frames, options, [&](std::size_t f) {
        matchHandsToObjects(frames[f], options.objectThreshold, options.handThreshold, 1.0, 1.0,
                            matches);
        return std::span<const int>(matches);
    });
}

std::vector<int> associateTrackHands(const ObjectTrack& track,
                                     std::span<const FrameDetections> frames,
                                     const VideoHandMatches& matches,
                                     const TrackHandOptions& options)
{
    if (matches.objectThreshold() != options.objectThreshold ||
        matches.handThreshold() != options.handThreshold)
        throw InvalidArgument("hand matches", "were computed with other thresholds");
    return associate(track, frames, options, [&](std::size_t f) { return matches.of(f); });
}

} // namespace hp::core
