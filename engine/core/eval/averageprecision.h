// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace hp::core {

/// Pooled 8-bit scores of a binary problem: how many positive and negative samples have each
/// score s/255, s = 0..255. Two of these hold a whole EPIC-ROI split exactly (no sorting, no
/// per-pixel storage). Adding is exact, so per-thread histograms can be merged in any order.
struct ScoreHistogram {
    std::array<std::int64_t, 256> positives{};
    std::array<std::int64_t, 256> negatives{};

    ScoreHistogram& operator+=(const ScoreHistogram& other) noexcept;
    std::int64_t positiveCount() const noexcept;
    std::int64_t negativeCount() const noexcept;
};

/// One point of a precision-recall curve; `threshold` is the score (0..1) at and above which
/// samples are called positive, NaN for the appended (recall 0, precision 1) end point.
struct PrPoint {
    double recall = 0;
    double precision = 0;
    double threshold = 0;
};

/// sklearn 1.0.1 `precision_recall_curve(y, s)` of 8-bit scores, in sklearn's order: one point
/// per distinct score present, from the lowest threshold that reaches full recall (the curve is
/// truncated there, as 1.0.1 does; 1.1+ no longer truncates) up to the highest threshold, then
/// (recall 0, precision 1). precision = TP/(TP+FP), recall = TP/P. Empty when there are no
/// positives (sklearn's recall would be NaN).
std::vector<PrPoint> precisionRecallCurve(const ScoreHistogram& histogram);

/// EPIC-ROI average precision (reference.md §6.3): the curve's points sorted by recall with
/// NumPy's argsort (its tie order included), then the trapezoid rule
/// AP = Σ_i (R_{i+1} - R_i)·(P_{i+1} + P_i)/2 (`np.trapz(precision, recall)`). Not sklearn's
/// step AP. NaN for an empty curve.
double trapezoidAveragePrecision(std::span<const PrPoint> curve);

/// The points as trapezoidAveragePrecision() integrates them (sorted by recall, NumPy's tie
/// order), e.g. for plotting the curve the AP describes.
std::vector<PrPoint> sortedByRecall(std::span<const PrPoint> curve);

/// sklearn `average_precision_score(labels, scores)` for one binary problem (same in 1.0.1 and
/// 1.2): the step integral AP = Σ_n (R_n - R_{n-1})·P_n over the distinct scores taken as
/// thresholds from the highest down, no interpolation; tied scores form one threshold.
/// Used by GAO (§7.2) and EPIC-STATES (§4.3). `labels[i]` non-zero marks a positive.
/// Returns nullopt when there is no positive (sklearn gives NaN). Throws InvalidArgument when
/// the spans differ in length or a score is NaN. O(n log n); thread-safe.
std::optional<double> averagePrecision(std::span<const double> scores,
                                       std::span<const std::uint8_t> labels);

} // namespace hp::core
