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

/// Diagnostics of the pooled curve, not the EPIC-ROI metric (that is roiAveragePrecision):
/// the same sklearn 1.0.1 points without the appended (R = 0, P = 1) point, integrated by the
/// trapezoid rule (a constant map has one point left: 0) and by sklearn's step rule
/// Σ (R_n - R_{n-1})·P_n from R_0 = 0 (`average_precision_score`: a constant map gives the
/// positive rate). The appended point is what gives any constant map (1 + positive rate) / 2
/// under the exact metric. NaN without positives.
struct RoiCurveDiagnostics {
    double trapezoidNoEndPoint = 0;
    double stepAveragePrecision = 0;
};
RoiCurveDiagnostics roiCurveDiagnostics(const core::ScoreHistogram& histogram);

/// How closely two heatmaps of one image agree (e.g. the slow and fast ROI paths), over the
/// `support` pixels (CV_8UC1, non-zero where both maps are defined: both paths covered them).
/// Smoothed figures use normalised convolution inside the support, G*(m·1_S) / G*(1_S) with a
/// Gaussian of `sigma` px, so pixels outside it (uncovered, 0 in a map) do not leak in; a
/// plain blur of the maps would pull one map down along its uncovered strips and, on maps with
/// little low-frequency structure, make that dip the whole smoothed signal. Correlations are
/// Pearson's, NaN when a map is constant on the support.
struct MapAgreement {
    double supportFraction = 0; ///< support pixels / all pixels
    double maxAbsDiff = 0;
    double meanAbsDiff = 0;
    double meanA = 0, stdA = 0, meanB = 0, stdB = 0; ///< raw maps on the support
    double correlation = 0;
    double smoothedStdA = 0, smoothedStdB = 0;
    double smoothedMeanAbsDiff = 0;
    double smoothedCorrelation = 0;
};
/// `a`, `b`: CV_32FC1 of one size. Throws core::InvalidArgument for other types or sizes, or
/// an empty support.
MapAgreement compareHeatmaps(const cv::Mat& a, const cv::Mat& b, const cv::Mat& support,
                             double sigma);

/// Baselines: a constant map (every pixel `value`) and a centre bias, a Gaussian of standard
/// deviation `sigmaFraction` x the image size per axis at the image centre, scaled to 0..255.
cv::Mat uniformHeatmap(cv::Size size, int value = 128);
cv::Mat centreBiasHeatmap(cv::Size size, double sigmaFraction = 0.25);

/// The reference's `bradius` for ACP (25 full-resolution pixels, i.e. GaussianBlur(5) at the
/// 384x216 evaluation size whatever the frame's own size).
inline constexpr int kAcpBlurRadius = 25;

} // namespace hp::ml
