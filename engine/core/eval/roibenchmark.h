// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/eval/averageprecision.h"

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

class Feedback;

/// One EPIC-ROI category: the folder suffix ("1234") and the paper's name ("Overall").
struct RoiCategory {
    std::string_view id;
    std::string_view name;
};

/// The categories in the reference's order (1234 first) and the two slack variants
/// (GT0 = 0 %, GT20 = 1 % slack).
inline constexpr std::array<RoiCategory, 5> kRoiCategories = {{
    {"1234", "Overall"},
    {"1", "COCO Objects"},
    {"2", "Non-COCO Objects"},
    {"3", "COCO Parts"},
    {"4", "Non-COCO Parts"},
}};
inline constexpr std::array<int, 2> kRoiDilations = {0, 20};
/// Evaluation size: the 1920x1080 frames divided by the reference's factor 5.
inline constexpr int kRoiEvalWidth = 384;
inline constexpr int kRoiEvalHeight = 216;
inline constexpr int kRoiEvalFactor = 5;

/// What one EPIC-ROI evaluation reads (reference.md §6).
struct RoiOptions {
    std::filesystem::path gtRoot;      ///< holds GT{0,20}_cat{1,2,3,4,1234}/<name>.png
    std::filesystem::path framesJson;  ///< annotated_frames.json
    std::filesystem::path predictions; ///< final_<name>.png, 8-bit greyscale, any size
    std::string split = "test";        ///< "val" or "test"
    /// The reference's `bradius` in full-resolution pixels (25), 0 for no blur. Standalone it
    /// is applied after the resize as GaussianBlur(bradius / 5); with Mask R-CNN it is applied
    /// to the method's prediction at full resolution before the combination.
    int blurRadius = 0;
    std::filesystem::path maskRcnn; ///< Mask R-CNN predictions (final_<name>.png); empty: none
    double maskRcnnWeight = 2;      ///< w in (w·P_mrcnn + P_x) / (w + 1)
    bool allowMissing = false;      ///< evaluate the frames that have predictions
    int threads = 0;                ///< frames decoded in parallel; 0: up to 8 by the CPU count
};

/// Pooled pixel counts of one category and slack at 384x216 (GT 255 / 0 / 64 / 128).
struct RoiCounts {
    std::int64_t positives = 0;
    std::int64_t negatives = 0;
    std::int64_t ignored = 0;
    std::int64_t hands = 0;
};

/// Result for one category and slack variant.
struct RoiCurve {
    std::string category; ///< "1234", "1", ...
    int dilation = 0;     ///< 0 or 20
    RoiCounts counts;
    ScoreHistogram histogram;   ///< the pooled 8-bit scores of the positive/negative pixels
    std::vector<PrPoint> curve; ///< sklearn 1.0.1 precision_recall_curve order
    double ap = 0;              ///< trapezoid AP in [0,1]; NaN without positives
};

struct RoiReport {
    std::string split;
    std::vector<std::string> frames;  ///< evaluated frame names (without .png)
    std::vector<std::string> missing; ///< frames skipped for a missing prediction (allowMissing)
    std::vector<RoiCurve> curves;     ///< kRoiCategories order, each with dilation 0 then 20

    /// Throws InvalidArgument for an unknown category or dilation.
    const RoiCurve& at(std::string_view category, int dilation) const;
};

/// A standalone prediction as the reference scores it: Pillow ANTIALIAS resize of the 8-bit
/// map to 384x216, then GaussianBlur(blurRadius / 5) when blurRadius > 0 (integer division, as
/// `bradius // factor`). `prediction` is CV_8UC1 of any size. Throws InvalidArgument otherwise.
cv::Mat prepareRoiPrediction(const cv::Mat& prediction, int blurRadius);

/// Mask R-CNN + X (§6.3): blur X at full resolution when blurRadius > 0, then
/// uint8(clip((w·M + X)/(w + 1)/255, 0, 1)·255) (truncation) per pixel, then the ANTIALIAS
/// resize to 384x216. Both CV_8UC1 of the same size; throws InvalidArgument otherwise.
cv::Mat combineRoiWithMaskRcnn(const cv::Mat& prediction, const cv::Mat& maskRcnn, double weight,
                               int blurRadius);

/// Evaluates one method on a split: every category x slack (reference.md §6.3), streaming one
/// frame per worker thread (memory: a few full-resolution frames) into 8-bit score histograms.
/// Feedback: progress in frames, cancellation between files.
///
/// Throws FileError naming the file for a missing ground-truth mask, a mask with a value other
/// than 0/64/128/255, an unreadable or non-greyscale PNG, and, unless allowMissing, missing
/// predictions (all of them listed); InvalidArgument for bad options; CanceledError.
RoiReport evaluateRoi(const RoiOptions& options, Feedback& feedback);

/// `{"split", "frames", "missing", "ap": {"1234": {"0": x, "20": y}, ...}, "counts": {...}}`,
/// APs in [0,1] (null without positives), as `handprobe eval roi --json` prints it.
nlohmann::json roiReportJson(const RoiReport& report);
/// The PR points of every curve (sorted by recall, as the AP integrates them) for plots.
nlohmann::json roiCurvesJson(const RoiReport& report);

} // namespace hp::core
