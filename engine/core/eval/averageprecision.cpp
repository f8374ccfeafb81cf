// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eval/averageprecision.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/eval/numpyargsort.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hp::core {

ScoreHistogram& ScoreHistogram::operator+=(const ScoreHistogram& other) noexcept
{
    for (std::size_t i = 0; i < 256; ++i) {
        positives[i] += other.positives[i];
        negatives[i] += other.negatives[i];
    }
    return *this;
}

std::int64_t ScoreHistogram::positiveCount() const noexcept
{
    return std::accumulate(positives.begin(), positives.end(), std::int64_t(0));
}

std::int64_t ScoreHistogram::negativeCount() const noexcept
{
    return std::accumulate(negatives.begin(), negatives.end(), std::int64_t(0));
}

std::vector<PrPoint> precisionRecallCurve(const ScoreHistogram& histogram)
{
    const std::int64_t totalPositives = histogram.positiveCount();
    if (totalPositives == 0)
        return {};
    // Thresholds from the highest score down, as sklearn's cumulative sums run.
    std::vector<PrPoint> descending;
    std::int64_t tp = 0;
    std::int64_t fp = 0;
    for (int s = 255; s >= 0; --s) {
        if (histogram.positives[std::size_t(s)] == 0 && histogram.negatives[std::size_t(s)] == 0)
            continue;
        tp += histogram.positives[std::size_t(s)];
        fp += histogram.negatives[std::size_t(s)];
        descending.push_back(
            {double(tp) / double(totalPositives), double(tp) / double(tp + fp), double(s) / 255.0});
        if (tp == totalPositives)
            break; // sklearn 1.0.1 stops at the first threshold with full recall
    }
    std::vector<PrPoint> curve(descending.rbegin(), descending.rend());
    curve.push_back({0.0, 1.0, std::numeric_limits<double>::quiet_NaN()});
    return curve;
}

std::vector<PrPoint> sortedByRecall(std::span<const PrPoint> curve)
{
    std::vector<double> recall(curve.size());
    std::transform(curve.begin(), curve.end(), recall.begin(),
                   [](const PrPoint& p) { return p.recall; });
    std::vector<PrPoint> sorted;
    sorted.reserve(curve.size());
    for (std::size_t i : numpyArgsort(recall))
        sorted.push_back(curve[i]);
    return sorted;
}

double trapezoidAveragePrecision(std::span<const PrPoint> curve)
{
    if (curve.empty())
        return std::numeric_limits<double>::quiet_NaN();
    const std::vector<PrPoint> sorted = sortedByRecall(curve);
    double area = 0;
    for (std::size_t i = 1; i < sorted.size(); ++i)
        area += (sorted[i].recall - sorted[i - 1].recall) *
                (sorted[i].precision + sorted[i - 1].precision) / 2.0;
    return area;
}

std::optional<double> averagePrecision(std::span<const double> scores,
                                       std::span<const std::uint8_t> labels)
{
    if (scores.size() != labels.size())
        throw InvalidArgument("labels",
                              str(labels.size(), " labels for ", scores.size(), " scores"));
    for (double s : scores)
        if (std::isnan(s))
            throw InvalidArgument("scores", "NaN score");
    const auto positives = std::int64_t(
        std::count_if(labels.begin(), labels.end(), [](std::uint8_t l) { return l != 0; }));
    if (positives == 0)
        return std::nullopt;
    std::vector<std::size_t> order(scores.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
    double ap = 0;
    double previousRecall = 0;
    std::int64_t tp = 0;
    std::int64_t seen = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
        tp += labels[order[i]] != 0;
        ++seen;
        // A threshold ends where the next score differs (ties are one threshold).
        if (i + 1 < order.size() && scores[order[i + 1]] == scores[order[i]])
            continue;
        const double recall = double(tp) / double(positives);
        ap += (recall - previousRecall) * (double(tp) / double(seen));
        previousRecall = recall;
    }
    return ap;
}

} // namespace hp::core
