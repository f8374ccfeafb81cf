// SPDX-License-Identifier: GPL-3.0-or-later
// What `handprobe infer roi|grasp|affordance --project` runs and writes, shared with
// `handprobe merge-shards --kind infer`, which checks a sharded run for completeness.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hp::db {
class Project;
}

namespace hp::app {

/// The record of an `infer --project` run in its output folder, handprobe-infer.json (or
/// handprobe-infer.shardKofN.json for a part): the map settings, the frame selection, the
/// shard and its frame names.
inline const std::filesystem::path kInferManifest = "handprobe-infer.json";

/// One frame of a project that `infer --project` runs.
struct ProjectInferFrame {
    std::string name;            ///< EPIC-ROI name `<VID>_frame_<1-based, 10 digits>`
    std::string video;           ///< video code
    std::int64_t index = 0;      ///< 0-based frame index
    std::filesystem::path media; ///< the video file
};

/// The frames of the whole job (before any --shard) for `video` (empty: every video of the
/// project, the list applied up to each one's length) and `frames` ("12,40-60,100-200:10").
/// Throws UsageError for a malformed list, core::InvalidArgument for an unknown video or,
/// with `video`, a frame beyond its length.
std::vector<ProjectInferFrame> projectInferFrames(db::Project& project, const std::string& video,
                                                  const std::string& frames);

/// The files an infer run with manifest `settings` ("kind", "npy") writes for frame `name`
/// into `out`: final_<name>.png (+ .npy with npy) for roi, final_<name>.npy otherwise. A
/// frame is complete when all of them exist (each is written atomically).
std::vector<std::filesystem::path> inferOutputs(const nlohmann::json& settings,
                                                const std::filesystem::path& out,
                                                const std::string& name);

} // namespace hp::app
