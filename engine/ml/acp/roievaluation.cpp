// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/roievaluation.h"

#include "core/base/error.h"
#include "core/eval/roibenchmark.h"
#include "core/imaging/pillowresample.h"

#include <opencv2/imgproc.hpp>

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

RoiCurveDiagnostics roiCurveDiagnostics(const core::ScoreHistogram& histogram)
{
    std::vector<core::PrPoint> curve = core::precisionRecallCurve(histogram);
    if (curve.empty())
        return {std::nan(""), std::nan("")};
    curve.pop_back(); // the appended (R = 0, P = 1) point
    RoiCurveDiagnostics out;
    out.trapezoidNoEndPoint = curve.size() < 2 ? 0.0 : core::trapezoidAveragePrecision(curve);
    // sklearn's order runs from full recall down; the step sum runs from the top threshold.
    double previous = 0;
    for (auto p = curve.rbegin(); p != curve.rend(); ++p) {
        out.stepAveragePrecision += (p->recall - previous) * p->precision;
        previous = p->recall;
    }
    return out;
}

namespace {

/// Mean and standard deviation of `m` over the support pixels (two passes).
void moments(const cv::Mat& m, const cv::Mat& support, double& mean, double& stdDev)
{
    cv::Scalar mu, sd;
    cv::meanStdDev(m, mu, sd, support);
    mean = mu[0];
    stdDev = sd[0];
}

/// Pearson correlation of a and b over the support, centred first (no cancellation).
double pearson(const cv::Mat& a, const cv::Mat& b, const cv::Mat& support)
{
    double ma = 0, sa = 0, mb = 0, sb = 0;
    moments(a, support, ma, sa);
    moments(b, support, mb, sb);
    double cov = 0, n = 0;
    for (int y = 0; y < a.rows; ++y) {
        const float* pa = a.ptr<float>(y);
        const float* pb = b.ptr<float>(y);
        const std::uint8_t* s = support.ptr<std::uint8_t>(y);
        for (int x = 0; x < a.cols; ++x)
            if (s[x]) {
                cov += (pa[x] - ma) * (pb[x] - mb);
                n += 1;
            }
    }
    // A float map that is constant up to rounding has no correlation to speak of.
    const auto flat = [](double sd, double mean) {
        return !(sd > 1e-6 * std::max(1.0, std::abs(mean)));
    };
    if (flat(sa, ma) || flat(sb, mb))
        return std::nan("");
    return cov / n / (sa * sb);
}

/// G*(m·1_S) / G*(1_S), the map smoothed inside the support only (0 outside it).
cv::Mat smoothInside(const cv::Mat& m, const cv::Mat& inside, double sigma)
{
    cv::Mat masked, num, den;
    m.copyTo(masked);
    masked.setTo(0, inside == 0);
    cv::Mat weight;
    inside.convertTo(weight, CV_32FC1, 1.0 / 255);
    cv::GaussianBlur(masked, num, {0, 0}, sigma, sigma, cv::BORDER_CONSTANT);
    cv::GaussianBlur(weight, den, {0, 0}, sigma, sigma, cv::BORDER_CONSTANT);
    cv::Mat out = num / cv::max(den, 1e-12);
    out.setTo(0, inside == 0);
    return out;
}

} // namespace

MapAgreement compareHeatmaps(const cv::Mat& a, const cv::Mat& b, const cv::Mat& support,
                             double sigma)
{
    if (a.type() != CV_32FC1 || b.type() != CV_32FC1 || a.size() != b.size() ||
        support.type() != CV_8UC1 || support.size() != a.size())
        throw core::InvalidArgument("heatmap", "expected two float maps and an 8-bit support "
                                               "of one size");
    const cv::Mat inside = support != 0;
    const int n = cv::countNonZero(inside);
    if (n == 0)
        throw core::InvalidArgument("heatmap", "the support is empty");
    MapAgreement out;
    out.supportFraction = double(n) / double(a.total());
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    cv::minMaxLoc(diff, nullptr, &out.maxAbsDiff, nullptr, nullptr, inside);
    out.meanAbsDiff = cv::mean(diff, inside)[0];
    moments(a, inside, out.meanA, out.stdA);
    moments(b, inside, out.meanB, out.stdB);
    out.correlation = pearson(a, b, inside);
    const cv::Mat sa = smoothInside(a, inside, sigma), sb = smoothInside(b, inside, sigma);
    double mean = 0;
    moments(sa, inside, mean, out.smoothedStdA);
    moments(sb, inside, mean, out.smoothedStdB);
    cv::absdiff(sa, sb, diff);
    out.smoothedMeanAbsDiff = cv::mean(diff, inside)[0];
    out.smoothedCorrelation = pearson(sa, sb, inside);
    return out;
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
