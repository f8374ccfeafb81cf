// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

class Feedback;

/// Grasps of the GAO taxonomy (reference.md §5.6): 1-based ids 1..33.
inline constexpr int kGaoGraspCount = 33;
/// Evaluation size, W x H (the aspect is not kept), from the reference's configs/defaults.yaml.
inline constexpr int kGaoEvalWidth = 256;
inline constexpr int kGaoEvalHeight = 128;

/// "Large Diameter" for 1, ... "Inferior Pincer" for 33; empty for ids outside 1..33.
std::string_view gaoGraspName(int grasp) noexcept;

/// What one GAO evaluation reads (reference.md §7).
struct GaoOptions {
    std::filesystem::path dataset;     ///< annotated_frames.json and <split>/<stem>_proc.xz
    std::filesystem::path predictions; ///< final_<stem>.npy, float32 H x W x 33; unused for chance
    std::string split = "test";        ///< "val" or "test"
    bool chance = false;               ///< the random baseline: AP = the positive rate
    int threads = 0;                   ///< frames in parallel; 0: the CPU count, at most 4
};

struct GaoGraspAp {
    int grasp = 0;              ///< 1-based id
    std::int64_t positives = 0; ///< evaluated objects affording it
    double ap = 0;              ///< sklearn average_precision_score (or the chance AP)
    double chance = 0;          ///< positives / objects
};

struct GaoReport {
    std::string split;
    bool chance = false;
    std::int64_t frames = 0;
    std::int64_t objects = 0;       ///< evaluated objects (rows of the AP computation)
    std::vector<GaoGraspAp> grasps; ///< grasps with at least one positive, by id
    double mAP = 0;                 ///< mean AP over `grasps`
};

/// GAO mAP exactly as the reference's evaluate.py (§7.2): each evaluated object's ord_mask is
/// resized to 256x128 by Pillow NEAREST; the prediction (H x W x 33, any H x W) by torch
/// nearest (no half pixel); each value becomes round(255·p, 1 decimal) in float32 as NumPy
/// rounds; an object's score for grasp c is the mean over its mask pixels (== 255) in double
/// (the reference's float32 mean differs in the 7th digit, which can only matter for exact
/// ties); labels are the multi-hot of ord_tax; AP_c is sklearn's step AP pooled over the
/// split's objects; grasps without positives are excluded; mAP is the mean of the rest.
/// With `chance`, AP_c is the positive rate and no prediction is read.
///
/// Reads the original benchmark form through io's loadGaoFrame (LZMA + safe unpickler).
/// Throws FileError naming the file for missing frames or predictions (all missing
/// predictions listed), a prediction that is not float32 H x W x 33, NaN or infinite values
/// (with their position), grasp ids outside 1..33 and masks that vanish at 256x128;
/// CanceledError. Feedback: progress in frames.
GaoReport evaluateGao(const GaoOptions& options, Feedback& feedback);

/// One evaluated object of a frame: the grasps it affords (bit g-1 for grasp g) and its
/// score per grasp (the mean over its mask pixels; zero for `chance`).
struct GaoObjectScores {
    std::uint64_t grasps = 0;
    std::array<double, kGaoGraspCount> scores{};
};

/// The frames (stems) of `options.split` in the benchmark's order. Throws FileError.
std::vector<std::string> gaoSplitFrames(const GaoOptions& options);

/// The evaluated objects of each of `frames` (stems of the split, any subset: a shard), in
/// that order, one list per frame: the first half of evaluateGao(), which throws the same
/// errors (missing predictions are checked for these frames only).
std::vector<std::vector<GaoObjectScores>> scoreGaoFrames(const GaoOptions& options,
                                                         const std::vector<std::string>& frames,
                                                         Feedback& feedback);

/// The second half: the per-grasp APs and mAP over every object of `objects` (all frames of
/// the split, in the split's order, so sharded scores give the unsharded report exactly).
/// Throws FileError naming `where` when no object affords any grasp.
GaoReport gaoReportFromScores(const GaoOptions& options, std::int64_t frames,
                              const std::vector<GaoObjectScores>& objects,
                              const std::filesystem::path& where);

/// `{"split", "ap": {"G01": x, ...}, "mAP": m, "objects": n, "frames", "chance", "positives"}`
/// as `handprobe eval gao --json` prints it.
nlohmann::json gaoReportJson(const GaoReport& report);

} // namespace hp::core
