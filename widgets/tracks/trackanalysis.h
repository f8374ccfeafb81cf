// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/tracks/minedtrack.h"
#include "core/tracks/quirks.h"

#include <vector>

namespace hp::ui {

class VideoDetections;
struct TrackSpan;

/// One object track worked through the engine's own mining steps (reference §2.1) on the
/// video's detections, for the inspector's plots and filmstrip labels: per entry the raw box
/// and the smoothed, dilated square; per sample the object, the associated hand and crops.
struct TrackAnalysis {
    std::vector<int> entryFrames;         ///< 0-based frame of each entry
    std::vector<core::Box> objectBoxes;   ///< raw object box of each entry (normalised)
    std::vector<core::Box> objectSquares; ///< smoothAndDilate of objectBoxes
    /// samples[k].frame is the video frame (0-based), as stored by `handprobe mine`.
    core::MinedObjectTrack mined;
};

/// Runs core::mineObjectTrack on `track` (entries must index existing detections of
/// `detections`; entries that do not are skipped) with the sample rate of `fps`
/// (core::objectSampleRate) and `quirks`. Pure; thread-safe.
TrackAnalysis analyseTrack(const TrackSpan& track, const VideoDetections& detections, double fps,
                           const core::Quirks& quirks = {});

} // namespace hp::ui
