// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/association.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/quirks.h"
#include "core/tracks/sampling.h"

#include <optional>
#include <span>
#include <vector>

namespace hp::core {

/// One sampled entry of an object track: what the reference's `track_detections` row holds
/// for it, plus the smoothed crop boxes.
struct ObjectTrackSample {
    int entry = 0;                     ///< position in ObjectTrack::entries
    int frame = 0;                     ///< 0-based HOA index
    int objectIndex = 0;               ///< position in the frame's objects
    ObjectDetection object;            ///< raw, not smoothed
    Box objectCrop;                    ///< smoothed, dilated square (normalised)
    int handIndex = -1;                ///< position in the frame's hands, -1 when none
    std::optional<HandDetection> hand; ///< raw associated hand
    std::optional<Box> handCrop;       ///< smoothed, dilated square (normalised)

    friend bool operator==(const ObjectTrackSample&, const ObjectTrackSample&) = default;
};

/// A raw object track with everything derived from it (reference §2.1 "From tracks to
/// crops"): per-sample boxes and hands, and the segments its strips are cut into.
struct MinedObjectTrack {
    ObjectTrack track;
    int sampleRate = 6;
    std::vector<ObjectTrackSample> samples;
    std::vector<SampleRange> segments; ///< over `samples`; a dropped tail is not covered
    double meanScore = 0;              ///< mean raw object score over every entry
    /// Positions k of `samples` with a hand (the reference's `hand_valid_indices`).
    std::vector<int> handSamples() const;
};

/// Derives the samples and segments of `track`:
/// 1. object boxes of every entry smoothed with smoothAndDilate;
/// 2. hands of every entry with associateTrackHands; the boxes of the entries that have one
///    smoothed as one compacted sequence with smoothAndDilate;
/// 3. entries sampled every `sampleRate` (objectSampleRate(fps));
/// 4. samples split with splitSegments.
/// `frames` is the whole (sanitised) video; `handMatches`, when given, its VideoHandMatches
/// with TrackHandOptions' thresholds (computed once for all tracks of the video; the result is
/// the same). Pure; thread-safe.
MinedObjectTrack mineObjectTrack(ObjectTrack track, std::span<const FrameDetections> frames,
                                 int sampleRate, const Quirks& quirks,
                                 const VideoHandMatches* handMatches = nullptr);

} // namespace hp::core
