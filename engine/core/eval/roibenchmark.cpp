// SPDX-License-Identifier: GPL-3.0-or-later
// EPIC-ROI evaluation (reference.md §6.3), streamed into 8-bit score histograms.
#include "core/eval/roibenchmark.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/framepool.h"
#include "core/imaging/pillowblur.h"
#include "core/imaging/pillowresample.h"
#include "core/imaging/pngreader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

namespace hp::core {
namespace {

constexpr std::size_t kVariants = kRoiCategories.size() * kRoiDilations.size();

std::filesystem::path gtPath(const RoiOptions& o, std::size_t variant, const std::string& frame)
{
    const RoiCategory& c = kRoiCategories[variant / kRoiDilations.size()];
    const int d = kRoiDilations[variant % kRoiDilations.size()];
    return o.gtRoot / str("GT", d, "_cat", c.id) / (frame + ".png");
}

std::filesystem::path predictionPath(const std::filesystem::path& folder, const std::string& frame)
{
    return folder / ("final_" + frame + ".png");
}

/// Decodes into `image` (reusing its buffer) and checks that it is 8-bit greyscale.
void readGreyPng(const std::filesystem::path& path, std::string_view what, cv::Mat& image)
{
    readPng(path, image);
    if (image.type() != CV_8UC1)
        throw FileError(path, str("expected an 8-bit greyscale ", what, ", got ", image.channels(),
                                  " channels"));
}

/// Whether a row holds a value other than 0/64/128/255: compares only, so that it vectorises
/// (the check runs over every pixel of every mask).
__attribute__((target_clones("avx2", "default"))) bool hasBadMaskValue(const unsigned char* row,
                                                                       int count)
{
    unsigned char bad = 0;
    for (int x = 0; x < count; ++x) {
        const unsigned char v = row[x];
        bad |= static_cast<unsigned char>((v != 0) & (v != 64) & (v != 128) & (v != 255));
    }
    return bad != 0;
}

/// Throws naming the first pixel that is not 0/64/128/255.
void checkMaskValues(const cv::Mat& mask, const std::filesystem::path& path)
{
    for (int y = 0; y < mask.rows; ++y) {
        const unsigned char* row = mask.ptr<unsigned char>(y);
        if (!hasBadMaskValue(row, mask.cols))
            continue;
        for (int x = 0; x < mask.cols; ++x)
            if (row[x] != 0 && row[x] != 64 && row[x] != 128 && row[x] != 255)
                throw FileError(path, str("mask value ", int(row[x]), " at x=", x, " y=", y,
                                          "; EPIC-ROI masks hold only 0, 64, 128 and 255"));
    }
}

/// Adds one ground-truth mask, resized by Pillow NEAREST, against the 384x216 prediction.
void accumulate(const cv::Mat& gt, const cv::Mat& prediction, ScoreHistogram& histogram,
                RoiCounts& counts)
{
    const std::vector<int> xs = pillowNearestIndices(gt.cols, kRoiEvalWidth);
    const std::vector<int> ys = pillowNearestIndices(gt.rows, kRoiEvalHeight);
    for (int y = 0; y < kRoiEvalHeight; ++y) {
        const unsigned char* g = gt.ptr<unsigned char>(ys[std::size_t(y)]);
        const unsigned char* p = prediction.ptr<unsigned char>(y);
        for (int x = 0; x < kRoiEvalWidth; ++x) {
            switch (g[xs[std::size_t(x)]]) {
            case 255:
                ++histogram.positives[p[x]];
                break;
            case 0:
                ++histogram.negatives[p[x]];
                break;
            case 64:
                ++counts.ignored;
                break;
            default:
                ++counts.hands;
                break;
            }
        }
    }
}

void checkGrey(const cv::Mat& image, const char* name)
{
    if (image.type() != CV_8UC1)
        throw InvalidArgument(name, "expected an 8-bit greyscale image");
}

} // namespace

const RoiCurve& RoiReport::at(std::string_view category, int dilation) const
{
    for (const RoiCurve& c : curves)
        if (c.category == category && c.dilation == dilation)
            return c;
    throw InvalidArgument(
        "category", str("no EPIC-ROI result for category ", category, " with dilation ", dilation));
}

cv::Mat prepareRoiPrediction(const cv::Mat& prediction, int blurRadius)
{
    checkGrey(prediction, "prediction");
    cv::Mat small =
        pillowResize(prediction, {kRoiEvalWidth, kRoiEvalHeight}, PillowFilter::Lanczos);
    if (blurRadius > 0)
        small = pillowGaussianBlur(small, float(blurRadius / kRoiEvalFactor));
    return small;
}

cv::Mat combineRoiWithMaskRcnn(const cv::Mat& prediction, const cv::Mat& maskRcnn, double weight,
                               int blurRadius)
{
    checkGrey(prediction, "prediction");
    checkGrey(maskRcnn, "Mask R-CNN prediction");
    if (prediction.size() != maskRcnn.size())
        throw InvalidArgument("prediction", "the method and Mask R-CNN maps differ in size");
    if (!std::isfinite(weight) || weight < 0)
        throw InvalidArgument("--mask-rcnn-weight", "must be a finite number >= 0");
    const cv::Mat method =
        blurRadius > 0 ? pillowGaussianBlur(prediction, float(blurRadius)) : prediction;
    // The reference's float64 expression for every (Mask R-CNN, method) value pair.
    std::vector<unsigned char> table(256 * 256);
    for (int m = 0; m < 256; ++m)
        for (int x = 0; x < 256; ++x) {
            const double p = std::clamp((weight * m + 1.0 * x) / (weight + 1.0) / 255.0, 0.0, 1.0);
            table[std::size_t(m) * 256 + std::size_t(x)] = static_cast<unsigned char>(p * 255.0);
        }
    cv::Mat combined(prediction.size(), CV_8UC1);
    for (int y = 0; y < combined.rows; ++y) {
        const unsigned char* m = maskRcnn.ptr<unsigned char>(y);
        const unsigned char* x = method.ptr<unsigned char>(y);
        unsigned char* out = combined.ptr<unsigned char>(y);
        for (int i = 0; i < combined.cols; ++i)
            out[i] = table[std::size_t(m[i]) * 256 + x[i]];
    }
    return pillowResize(combined, {kRoiEvalWidth, kRoiEvalHeight}, PillowFilter::Lanczos);
}

RoiReport evaluateRoi(const RoiOptions& options, Feedback& feedback)
{
    if (options.blurRadius < 0)
        throw InvalidArgument("--blur", "must be >= 0");
    for (const auto& [folder, name] :
         {std::pair{options.gtRoot, "--gt"}, std::pair{options.predictions, "--pred"}})
        if (!std::filesystem::is_directory(folder))
            throw FileError(folder, str("no such folder (", name, ")"));
    const bool withMaskRcnn = !options.maskRcnn.empty();
    if (withMaskRcnn && !std::filesystem::is_directory(options.maskRcnn))
        throw FileError(options.maskRcnn, "no such folder (--mask-rcnn)");
    if (withMaskRcnn && (!std::isfinite(options.maskRcnnWeight) || options.maskRcnnWeight < 0))
        throw InvalidArgument("--mask-rcnn-weight", "must be a finite number >= 0");

    RoiReport report;
    report.split = options.split;
    std::vector<std::string> missingFiles;
    for (const std::string& frame : readBenchmarkSplit(options.framesJson, options.split, ".png")) {
        const auto pred = predictionPath(options.predictions, frame);
        const auto mrcnn = predictionPath(options.maskRcnn, frame);
        const bool missing = !std::filesystem::exists(pred);
        const bool missingMask = withMaskRcnn && !std::filesystem::exists(mrcnn);
        if (missing)
            missingFiles.push_back(pred.filename().string());
        if (missingMask)
            missingFiles.push_back(mrcnn.string());
        (missing || missingMask ? report.missing : report.frames).push_back(frame);
    }
    if (!missingFiles.empty() && !options.allowMissing) {
        std::vector<std::string> shown(
            missingFiles.begin(),
            missingFiles.begin() + std::ptrdiff_t(std::min<std::size_t>(10, missingFiles.size())));
        throw FileError(options.predictions,
                        str(missingFiles.size(), " prediction file(s) missing for the ",
                            options.split, " split: ", join(shown, ", "),
                            missingFiles.size() > 10 ? ", ..." : "",
                            " (--allow-missing evaluates the rest)"));
    }
    if (report.frames.empty())
        throw FileError(options.predictions, "no predictions for any frame of the split");

    feedback.setStage(str("EPIC-ROI ", options.split));
    struct Accumulator {
        std::array<ScoreHistogram, kVariants> histograms;
        std::array<RoiCounts, kVariants> counts;
        cv::Mat mask; // decode buffer, reused for every mask of this worker
    };
    const int workers = workerCount(options.threads, report.frames.size());
    std::vector<Accumulator> perWorker(static_cast<std::size_t>(workers));
    forEachItem(report.frames.size(), workers, feedback, "frames", [&](std::size_t i, int worker) {
        const std::string& frame = report.frames[i];
        Accumulator& acc = perWorker[std::size_t(worker)];
        const auto path = predictionPath(options.predictions, frame);
        cv::Mat prediction;
        readGreyPng(path, "prediction", prediction);
        if (withMaskRcnn) {
            const auto maskPath = predictionPath(options.maskRcnn, frame);
            cv::Mat mask;
            readGreyPng(maskPath, "Mask R-CNN prediction", mask);
            if (mask.size() != prediction.size())
                throw FileError(path,
                                str("is ", prediction.cols, "x", prediction.rows,
                                    " but the Mask R-CNN prediction ", maskPath.string(), " is ",
                                    mask.cols, "x", mask.rows, "; combining needs equal sizes"));
            prediction = combineRoiWithMaskRcnn(prediction, mask, options.maskRcnnWeight,
                                                options.blurRadius);
        } else {
            prediction = prepareRoiPrediction(prediction, options.blurRadius);
        }
        for (std::size_t v = 0; v < kVariants; ++v) {
            if (feedback.isCanceled())
                throw CanceledError();
            const auto maskPath = gtPath(options, v, frame);
            readGreyPng(maskPath, "mask", acc.mask);
            checkMaskValues(acc.mask, maskPath);
            accumulate(acc.mask, prediction, acc.histograms[v], acc.counts[v]);
        }
    });

    for (std::size_t v = 0; v < kVariants; ++v) {
        RoiCurve curve;
        curve.category = std::string(kRoiCategories[v / kRoiDilations.size()].id);
        curve.dilation = kRoiDilations[v % kRoiDilations.size()];
        for (const Accumulator& acc : perWorker) {
            curve.histogram += acc.histograms[v];
            curve.counts.ignored += acc.counts[v].ignored;
            curve.counts.hands += acc.counts[v].hands;
        }
        curve.counts.positives = curve.histogram.positiveCount();
        curve.counts.negatives = curve.histogram.negativeCount();
        curve.curve = precisionRecallCurve(curve.histogram);
        curve.ap = trapezoidAveragePrecision(curve.curve);
        report.curves.push_back(std::move(curve));
    }
    return report;
}

namespace {

nlohmann::json numberOrNull(double v)
{
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

} // namespace

nlohmann::json roiReportJson(const RoiReport& report)
{
    nlohmann::json ap = nlohmann::json::object();
    nlohmann::json counts = nlohmann::json::object();
    for (const RoiCurve& c : report.curves) {
        const std::string d = std::to_string(c.dilation);
        ap[c.category][d] = numberOrNull(c.ap);
        counts[c.category][d] = {{"positives", c.counts.positives},
                                 {"negatives", c.counts.negatives},
                                 {"ignored", c.counts.ignored},
                                 {"hands", c.counts.hands}};
    }
    return {{"split", report.split},
            {"frames", report.frames.size()},
            {"missing", report.missing},
            {"ap", ap},
            {"counts", counts}};
}

nlohmann::json roiCurvesJson(const RoiReport& report)
{
    nlohmann::json curves = nlohmann::json::array();
    for (const RoiCurve& c : report.curves) {
        nlohmann::json recall = nlohmann::json::array();
        nlohmann::json precision = nlohmann::json::array();
        nlohmann::json threshold = nlohmann::json::array();
        for (const PrPoint& p : sortedByRecall(c.curve)) {
            recall.push_back(p.recall);
            precision.push_back(p.precision);
            threshold.push_back(numberOrNull(p.threshold));
        }
        std::string name;
        for (const RoiCategory& category : kRoiCategories)
            if (category.id == c.category)
                name = category.name;
        curves.push_back({{"category", c.category},
                          {"name", name},
                          {"dilation", c.dilation},
                          {"ap", numberOrNull(c.ap)},
                          {"recall", recall},
                          {"precision", precision},
                          {"threshold", threshold}});
    }
    return {{"split", report.split}, {"curves", curves}};
}

} // namespace hp::core
