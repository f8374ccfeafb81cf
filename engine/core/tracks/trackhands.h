// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/association.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/quirks.h"

#include <span>
#include <vector>

namespace hp::core {

/// Thresholds of the per-entry hand association (reference §2.1, `get_hand_object_interactions
/// (0.1, 0.1)` in normalised coordinates).
struct TrackHandOptions {
    double objectThreshold = 0.1; ///< candidate objects: score >= this
    double handThreshold = 0.1;   ///< hands with score <= this are skipped
    Quirks quirks;                ///< frameHandIndexing applies here
};

/// The hand of each entry of `track` (reference §2.1 "Hand association"): the index into
/// `frames[entry.frame].hands`, or -1 when no hand touches the entry's object.
///
/// Per entry (frame f, object o): match hands to objects (matchHandsToObjects) and keep the
/// hands mapped to o. Per side, a kept hand must have a score >= the highest score of all hands
/// of that side in the frame (matched or not); at most one per side (the first). With one hand
/// left it is the hand and its side counter grows. With a left and a right hand both counters
/// grow, `best = LEFT if count[LEFT] > count[RIGHT] else RIGHT`, and
/// - Quirks::frameHandIndexing (the reference): the pick is `hands[0]` of the frame if its
///   side is `best`, else `hands[1]`, whichever hands those are;
/// - fixed: the kept hand of side `best`.
/// `frames` is the whole video (entry frames index it). Pure; thread-safe.
std::vector<int> associateTrackHands(const ObjectTrack& track,
                                     std::span<const FrameDetections> frames,
                                     const TrackHandOptions& options = {});

/// The same with the video's hand matches computed beforehand (`matches` of `frames`, with the
/// thresholds of `options`; InvalidArgument otherwise), for the many tracks of one video.
std::vector<int> associateTrackHands(const ObjectTrack& track,
                                     std::span<const FrameDetections> frames,
                                     const VideoHandMatches& matches,
                                     const TrackHandOptions& options = {});

} // namespace hp::core
