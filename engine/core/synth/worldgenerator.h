// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/synth/synthconfig.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hp::core {

class Feedback;

/// What one generated video holds (counts over all its frames).
struct SynthVideoSummary {
    std::string videoId;
    std::string participantId;
    int frames = 0;
    std::int64_t handDetections = 0;   ///< hand boxes in the HOA pickle
    std::int64_t objectDetections = 0; ///< object boxes in the HOA pickle
    std::int64_t framesWithDetections = 0;
    std::int64_t trueHandBoxes = 0;   ///< hand-frames with the hand at least partly in view
    std::int64_t trueObjectBoxes = 0; ///< object-frames with the object at least partly in view
    int objects = 0;
    int episodes = 0;
    int trueObjectTracks = 0;
    int trueHandTracks = 0;
    int roiFrames = 0;
    int roiMasks = 0; ///< per-frame plus per-object masks
    int stateLabels = 0;
    std::string video; ///< paths relative to the output folder
    std::string detections;
    std::string groundTruth;
};

/// The result of generateWorld: per-video summaries in id order, and the manifest.json text.
struct SynthSummary {
    SynthConfig config;
    std::vector<SynthVideoSummary> videos;
    std::string manifest;

    std::int64_t frames() const noexcept;
    std::int64_t trueObjectTracks() const noexcept;
};

/// Generates the synthetic world of `config` into `outDir`:
///   videos/<PID>/<VID>.mp4            H.264 at the configured size and exact frame rate
///   hand-objects/<PID>/<VID>.pkl      HOA detections in the released pickle format
///   EPIC_100_video_info.csv           video_id, duration, fps, resolution
///   ground_truth/<VID>.json           true boxes, states, tracks, episodes, ROI frames
///   ground_truth/roi/<VID>_frame_<number>[_o<id>].png   ROI masks (0/255, hands 128)
///   ground_truth/states.csv           EPIC-STATES-style labels of true object boxes
///   manifest.json                     counts (written last: a folder without it is incomplete)
/// `outDir` must be empty, missing, or hold an earlier synth world (which is replaced).
/// Same config (seed included) gives byte-identical detections, ground truth and masks, and
/// videos of identical frames. Videos are generated on up to two threads; progress is
/// reported in frames from the calling thread, which also polls cancellation.
/// Throws InvalidArgument for a bad config, FileError for output problems, CanceledError.
SynthSummary generateWorld(const SynthConfig& config, const std::filesystem::path& outDir,
                           Feedback& feedback);

} // namespace hp::core
