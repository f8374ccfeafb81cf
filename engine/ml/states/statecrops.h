// SPDX-License-Identifier: GPL-3.0-or-later
// EPIC-STATES-style crops (reference.md §4.1) from video frames and labelled boxes: what a
// user with EPIC frames and epic-states.json does, and what the demo and benchmarks do with
// the synthetic world's ground_truth/states.csv.
#pragma once

#include "core/geom/box.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

/// One labelled object box on a video frame.
struct StateBoxLabel {
    std::string video;       ///< "P01_01"
    std::string participant; ///< "P01"
    std::int64_t frame = 0;  ///< 0-based frame index in the video
    std::string object;      ///< EPIC-STATES category ("drawer", ...)
    std::string states;      ///< comma-separated state names
    core::Box box;           ///< normalised ltrb
};

/// Reads the synthetic world's ground_truth/states.csv (video_id, participant_id, frame,
/// object, state, left, top, right, bottom; other columns ignored). Throws core::FileError
/// "path:line: reason".
std::vector<StateBoxLabel> readSynthStateLabels(const std::filesystem::path& csv);

/// The EPIC-STATES split of a participant (§4.1: train P01 P03 P06 P08 P13 P17 P21 P25 P26
/// P29, validation P04 P05 P07 P14 P22 P23 P27, test the rest of P02..P31); "" for others.
std::string_view epicStatesSplit(std::string_view participant) noexcept;

struct StateCropsSummary {
    std::int64_t crops = 0;
    std::int64_t train = 0, validation = 0, test = 0, unassigned = 0;
};

/// Writes one `size` x `size` JPEG per label into `cropDir` (the EPIC-STATES crop box of
/// core::epicStatesCropBox resized with Pillow's Lanczos filter, as extract_epicstates_json.py
/// does; clipped boxes are stretched)
/// and `labelsCsv` in the epic-states-annotations.csv format (`,object,state,file,split,pid`;
/// split from epicStatesSplit, labels of other participants skipped). `videoPath(video)`
/// gives the video file or frame folder of a video id. Frames are read in order per video.
/// Polls `feedback` per crop. Throws core::FileError.
StateCropsSummary
writeStateCrops(const std::vector<StateBoxLabel>& labels,
                const std::function<std::filesystem::path(const std::string&)>& videoPath,
                const std::filesystem::path& cropDir, const std::filesystem::path& labelsCsv,
                int size, core::Feedback& feedback);

} // namespace hp::ml
