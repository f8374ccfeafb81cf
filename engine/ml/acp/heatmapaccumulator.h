// SPDX-License-Identifier: GPL-3.0-or-later
// Pasting per-patch network outputs into full-image maps (reference §5.7 "Pasting", §5.8),
// torch-free so the GUI and tests can use it directly.
#pragma once

#include "core/geom/box.h"

#include <opencv2/core/mat.hpp>

#include <span>

namespace hp::ml {

/// The image area a square covers when pasted: rows floor(t) .. floor(t) + bh and cols
/// floor(l) .. floor(l) + bw with bw = floor(r) - floor(l), bh = floor(b) - floor(t) (the size
/// the map is resized to), and the part of it inside the image.
struct PasteArea {
    int left = 0, top = 0, width = 0, height = 0; ///< the full area (bw x bh)
    cv::Rect inside;                              ///< clipped to the image (may be empty)
};
PasteArea pasteArea(const core::Box& square, int imageWidth, int imageHeight) noexcept;

/// ROI maps averaged over overlapping squares: each 64x64 probability map is resized with
/// torch-style bilinear interpolation (align_corners False: cv::resize INTER_LINEAR on
/// float) to bw x bh and added to `sum` over its area, `count` gets +1 there;
/// heatmap = sum / (count + 1e-5). Not thread-safe.
class RoiAccumulator {
public:
    RoiAccumulator(int width, int height);

    /// Adds one patch: `map` is side x side floats (64 x 64 from the network), row-major.
    void add(const core::Box& square, std::span<const float> map, int side = 64);
    /// Adds a summed map and its counts of the same size (the fast path's per-scale result).
    void addSums(const cv::Mat& sum, const cv::Mat& count);

    /// sum / (count + eps) as CV_32FC1; with `image` (CV_8UC3 RGB of the same size), pixels
    /// whose red value is 0 are set to 0 (§5.7).
    cv::Mat heatmap(const cv::Mat* image = nullptr, double eps = 1e-5) const;
    /// The fraction of pixels covered by at least one square.
    double coverage() const;
    const cv::Mat& sum() const noexcept { return m_sum; }
    const cv::Mat& count() const noexcept { return m_count; }
    int width() const noexcept { return m_sum.cols; }
    int height() const noexcept { return m_sum.rows; }

private:
    cv::Mat m_sum;   ///< CV_32FC1
    cv::Mat m_count; ///< CV_32FC1
};

/// Per-class scores painted uniformly over each square (§5.8): sum[y, x, c] += score_c over the
/// square's paste area, count += 1; average = sum / (count + 1e-5) (0 where nothing covers).
/// Uses per-row difference arrays, so a patch costs O(rows x classes), not O(area x classes).
class GraspAccumulator {
public:
    GraspAccumulator(int width, int height, int classes);

    void add(const core::Box& square, std::span<const float> scores);
    /// The H x W x classes float32 average, row-major (the `final_<stem>.npy` layout).
    std::vector<float> average(double eps = 1e-5) const;
    int classes() const noexcept { return m_classes; }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }

private:
    int m_width, m_height, m_classes;
    std::vector<float> m_diff;      ///< H x (W + 1) x classes row differences
    std::vector<float> m_countDiff; ///< H x (W + 1)
};

/// ROI x grasp per pixel (§5.8 `inference_affordances.py`): out[y, x, c] = roi[y, x] ·
/// grasp[y, x, c]. `roi` CV_32FC1 H x W; `grasp` H x W x classes. Throws
/// core::InvalidArgument when the sizes disagree.
std::vector<float> affordanceMaps(const cv::Mat& roi, std::span<const float> grasp, int classes);

/// `uint8(255 · clip(map, 0, 1))` with truncation, as the reference saves `final_<name>.png`.
cv::Mat heatmapToGray8(const cv::Mat& map);

} // namespace hp::ml

namespace hp::ml {

/// `hand_cond` of §5.7: tells whether the context crop of a square (Pillow-rounded, zero
/// padded outside the image) holds a hand/arm pixel (value 128) of an EPIC-ROI-style mask, in
/// O(1) per query from an integral image. Thread-safe after construction.
class HandRegionFilter {
public:
    /// `mask` CV_8UC1 of the image size (GT0_cat1234 or any 0/64/128/255 mask).
    explicit HandRegionFilter(const cv::Mat& mask);
    bool touchesHand(const core::Box& context) const;

private:
    cv::Mat m_integral; ///< CV_32S, (H + 1) x (W + 1)
};

} // namespace hp::ml
