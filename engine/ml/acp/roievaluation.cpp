// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/roievaluation.h"

#include "core/base/error.h"
#include "core/eval/roibenchmark.h"
#include "core/imaging/pillowresample.h"

#include <algorithm>
#include <cmath>

namespace hp::ml {

void poolRoiFrame(core::ScoreHistogram& histogram, const cv::Mat& groundTruth,
                  const cv::Mat& prediction8, int blurRadius)
{
    if (groundTruth.type() != CV_8UC1 || prediction8.type() != CV_8UC1)
        throw core::InvalidArgument("heatmap",
                                    "ground truth and prediction must be 8-bit greyscale");
    const cv::Size size(core::kRoiEvalWidth, core::kRoiEvalHeight);
    const cv::Mat gt = core::pillowResize(groundTruth, size, core::PillowFilter::Nearest);
    const cv::Mat pred = core::prepareRoiPrediction(prediction8, blurRadius);
    for (int y = 0; y < gt.rows; ++y) {
        const std::uint8_t* g = gt.ptr<std::uint8_t>(y);
        const std::uint8_t* p = pred.ptr<std::uint8_t>(y);
        for (int x = 0; x < gt.cols; ++x) {
            if (g[x] == 255)
                ++histogram.positives[p[x]];
            else if (g[x] == 0)
                ++histogram.negatives[p[x]];
        }
    }
}

double roiAveragePrecision(const core::ScoreHistogram& histogram)
{
    return core::trapezoidAveragePrecision(core::precisionRecallCurve(histogram));
}

cv::Mat uniformHeatmap(cv::Size size, int value)
{
    return cv::Mat(size, CV_8UC1, cv::Scalar(std::clamp(value, 0, 255)));
}

cv::Mat centreBiasHeatmap(cv::Size size, double sigmaFraction)
{
    cv::Mat out(size, CV_8UC1);
    const double sx = std::max(1e-6, sigmaFraction * size.width);
    const double sy = std::max(1e-6, sigmaFraction * size.height);
    for (int y = 0; y < size.height; ++y) {
        auto* row = out.ptr<std::uint8_t>(y);
        const double dy = (y + 0.5 - size.height / 2.0) / sy;
        for (int x = 0; x < size.width; ++x) {
            const double dx = (x + 0.5 - size.width / 2.0) / sx;
            row[x] = std::uint8_t(255.0 * std::exp(-0.5 * (dx * dx + dy * dy)));
        }
    }
    return out;
}

} // namespace hp::ml
