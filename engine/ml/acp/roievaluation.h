// SPDX-License-Identifier: GPL-3.0-or-later
// EPIC-ROI-style scoring of heatmaps on frames whose ground truth is at hand (the synthetic
// world's ROI masks), with the evaluator's own resampling and AP (core/eval), and the two
// reference heatmaps a learnt one must beat. Torch-free.
#pragma once

#include "core/eval/averageprecision.h"

#include <opencv2/core/mat.hpp>

namespace hp::ml {

/// Pools one frame as §6.3 does: the ground truth (CV_8UC1, 0 / 64 / 128 / 255, any size)
/// resized NEAREST to 384x216, the 8-bit prediction prepared by core::prepareRoiPrediction
/// (ANTIALIAS to 384x216, then GaussianBlur(blurRadius / 5) when blurRadius > 0), and the
/// pixels whose ground truth is exactly 255 (positive) or 0 (negative) added to `histogram`.
/// Throws core::InvalidArgument for other image types.
void poolRoiFrame(core::ScoreHistogram& histogram, const cv::Mat& groundTruth,
                  const cv::Mat& prediction8, int blurRadius = 0);

/// The trapezoid AP of the pooled pixels (core::trapezoidAveragePrecision of the sklearn 1.0.1
/// curve); NaN without positives.
double roiAveragePrecision(const core::ScoreHistogram& histogram);

/// Baselines: a constant map (every pixel `value`) and a centre bias, a Gaussian of standard
/// deviation `sigmaFraction` x the image size per axis at the image centre, scaled to 0..255.
cv::Mat uniformHeatmap(cv::Size size, int value = 128);
cv::Mat centreBiasHeatmap(cv::Size size, double sigmaFraction = 0.25);

/// The reference's `bradius` for ACP (25 full-resolution pixels, i.e. GaussianBlur(5) at the
/// 384x216 evaluation size whatever the frame's own size).
inline constexpr int kAcpBlurRadius = 25;

} // namespace hp::ml
