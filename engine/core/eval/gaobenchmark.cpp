// SPDX-License-Identifier: GPL-3.0-or-later
// GAO evaluation (reference.md §7.2).
#include "core/eval/gaobenchmark.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/eval/averageprecision.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/framepool.h"
#include "core/imaging/pillowresample.h"
#include "core/io/gao.h"
#include "core/io/npy.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace hp::core {
namespace {

constexpr std::array<std::string_view, kGaoGraspCount> kGraspNames = {
    "Large Diameter",
    "Small Diameter",
    "Medium Wrap",
    "Adducted Thumb",
    "Light Tool",
    "Prismatic 4 Finger",
    "Prismatic 3 Finger",
    "Prismatic 2 Finger",
    "Palmar Pinch",
    "Power Disk",
    "Power Sphere",
    "Precision Disk",
    "Precision Sphere",
    "Tripod",
    "Fixed Hook",
    "Lateral",
    "Index Finger Extension",
    "Extension Type",
    "Distal",
    "Writing Tripod",
    "Tripod Variation",
    "Parallel Extension",
    "Adduction Grip",
    "Tip Pinch",
    "Lateral Tripod",
    "Sphere 4-Finger",
    "Quadpod",
    "Sphere 3-Finger",
    "Stick",
    "Palmar",
    "Ring",
    "Ventral",
    "Inferior Pincer",
};

/// round(255·p, 1) as NumPy does it on float32: multiply by 10 (float32), rint, divide by 10.
float roundedScore(float p)
{
    const float scaled = 255.0f * p;
    return std::nearbyint(scaled * 10.0f) / 10.0f;
}

std::vector<GaoObjectScores> scoreFrame(const GaoFrame& frame,
                                        const std::filesystem::path& framePath,
                                        const std::filesystem::path& predictionPath, bool chance)
{
    std::vector<GaoObjectScores> rows(frame.ordMasks.size());
    for (std::size_t k = 0; k < rows.size(); ++k)
        for (int g : frame.ordTax[k]) {
            if (g < 1 || g > kGaoGraspCount)
                throw FileError(framePath, str("evaluated object ", k, " has grasp id ", g,
                                               ", expected 1..", kGaoGraspCount));
            rows[k].grasps |= std::uint64_t(1) << (g - 1);
        }
    if (chance)
        return rows;

    const NdArray array = readNpy(predictionPath);
    if (array.dtype != DType::Float32 || array.shape.size() != 3 ||
        array.shape[2] != kGaoGraspCount || array.shape[0] < 1 || array.shape[1] < 1)
        throw FileError(predictionPath, str("expected float32 H x W x ", kGaoGraspCount, ", got ",
                                            dtypeCode(array.dtype), " ", array.shapeText()));
    const int height = int(array.shape[0]);
    const int width = int(array.shape[1]);
    const std::span<const float> values = array.values<float>();
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i])) {
            const std::size_t pixel = i / kGaoGraspCount;
            throw FileError(predictionPath,
                            str(std::isnan(values[i]) ? "NaN" : "infinite value", " at row ",
                                pixel / std::size_t(width), ", column ", pixel % std::size_t(width),
                                ", grasp ", i % kGaoGraspCount + 1));
        }
    const std::vector<int> ys = torchNearestIndices(height, kGaoEvalHeight);
    const std::vector<int> xs = torchNearestIndices(width, kGaoEvalWidth);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const cv::Mat& mask = frame.ordMasks[k];
        const std::vector<int> my = pillowNearestIndices(mask.rows, kGaoEvalHeight);
        const std::vector<int> mx = pillowNearestIndices(mask.cols, kGaoEvalWidth);
        std::array<double, kGaoGraspCount> sums{};
        std::int64_t pixels = 0;
        for (int y = 0; y < kGaoEvalHeight; ++y) {
            const unsigned char* m = mask.ptr<unsigned char>(my[std::size_t(y)]);
            const float* row = values.data() + std::size_t(ys[std::size_t(y)]) *
                                                   std::size_t(width) * kGaoGraspCount;
            for (int x = 0; x < kGaoEvalWidth; ++x) {
                if (m[mx[std::size_t(x)]] != 255)
                    continue;
                const float* p = row + std::size_t(xs[std::size_t(x)]) * kGaoGraspCount;
                for (int c = 0; c < kGaoGraspCount; ++c)
                    sums[std::size_t(c)] += roundedScore(p[c]);
                ++pixels;
            }
        }
        if (pixels == 0)
            throw FileError(framePath, str("evaluated object ", k, " has no mask pixel at ",
                                           kGaoEvalWidth, "x", kGaoEvalHeight));
        for (int c = 0; c < kGaoGraspCount; ++c)
            rows[k].scores[std::size_t(c)] = sums[std::size_t(c)] / double(pixels);
    }
    return rows;
}

} // namespace

std::string_view gaoGraspName(int grasp) noexcept
{
    return grasp >= 1 && grasp <= kGaoGraspCount ? kGraspNames[std::size_t(grasp - 1)]
                                                 : std::string_view();
}

std::vector<std::string> gaoSplitFrames(const GaoOptions& options)
{
    return readBenchmarkSplit(options.dataset / "annotated_frames.json", options.split, ".jpg");
}

std::vector<std::vector<GaoObjectScores>>
scoreGaoFrames(const GaoOptions& options, const std::vector<std::string>& stems, Feedback& feedback)
{
    const std::filesystem::path frameDir = options.dataset / options.split;
    auto framePath = [&](const std::string& stem) { return frameDir / (stem + "_proc.xz"); };
    auto predictionPath = [&](const std::string& stem) {
        return options.predictions / ("final_" + stem + ".npy");
    };
    if (!options.chance) {
        if (!std::filesystem::is_directory(options.predictions))
            throw FileError(options.predictions, "no such folder (--pred)");
        std::vector<std::string> missing;
        for (const std::string& stem : stems)
            if (!std::filesystem::exists(predictionPath(stem)))
                missing.push_back("final_" + stem + ".npy");
        if (!missing.empty()) {
            const std::size_t shown = std::min<std::size_t>(missing.size(), 10);
            throw FileError(
                options.predictions,
                str(missing.size(), " prediction file(s) missing for the ", options.split,
                    " split: ",
                    join({missing.begin(), missing.begin() + std::ptrdiff_t(shown)}, ", "),
                    missing.size() > shown ? ", ..." : ""));
        }
    }

    feedback.setStage(str("GAO ", options.split));
    std::vector<std::vector<GaoObjectScores>> perFrame(stems.size());
    // Each prediction is H x W x 33 floats (40 MB at 640x480): at most four in flight.
    const int threads =
        options.threads > 0 ? options.threads : std::min(workerCount(0, stems.size()), 4);
    forEachItem(stems.size(), threads, feedback, "frames", [&](std::size_t i, int) {
        const std::filesystem::path path = framePath(stems[i]);
        perFrame[i] =
            scoreFrame(loadGaoFrame(path), path, predictionPath(stems[i]), options.chance);
    });
    return perFrame;
}

GaoReport gaoReportFromScores(const GaoOptions& options, std::int64_t frames,
                              const std::vector<GaoObjectScores>& objects,
                              const std::filesystem::path& where)
{
    GaoReport report;
    report.split = options.split;
    report.chance = options.chance;
    report.frames = frames;
    report.objects = std::int64_t(objects.size());
    std::vector<double> scores(objects.size());
    std::vector<std::uint8_t> labels(objects.size());
    double sum = 0;
    for (int c = 0; c < kGaoGraspCount; ++c) {
        GaoGraspAp grasp;
        grasp.grasp = c + 1;
        for (std::size_t i = 0; i < objects.size(); ++i) {
            labels[i] = (objects[i].grasps >> c) & 1u;
            scores[i] = objects[i].scores[std::size_t(c)];
            grasp.positives += labels[i];
        }
        if (grasp.positives == 0)
            continue; // the reference gives these AP 0 and leaves them out of the mean
        grasp.chance = double(grasp.positives) / double(objects.size());
        grasp.ap = options.chance ? grasp.chance : *averagePrecision(scores, labels);
        sum += grasp.ap;
        report.grasps.push_back(grasp);
    }
    if (report.grasps.empty())
        throw FileError(where, "no evaluated object affords any grasp");
    report.mAP = sum / double(report.grasps.size());
    return report;
}

GaoReport evaluateGao(const GaoOptions& options, Feedback& feedback)
{
    const std::vector<std::string> stems = gaoSplitFrames(options);
    std::vector<GaoObjectScores> objects;
    for (std::vector<GaoObjectScores>& rows : scoreGaoFrames(options, stems, feedback))
        objects.insert(objects.end(), rows.begin(), rows.end());
    return gaoReportFromScores(options, std::int64_t(stems.size()), objects,
                               options.dataset / options.split);
}

nlohmann::json gaoReportJson(const GaoReport& report)
{
    nlohmann::json ap = nlohmann::json::object();
    nlohmann::json positives = nlohmann::json::object();
    for (const GaoGraspAp& g : report.grasps) {
        std::ostringstream key;
        key << 'G' << std::setw(2) << std::setfill('0') << g.grasp;
        ap[key.str()] = g.ap;
        positives[key.str()] = g.positives;
    }
    return {{"split", report.split},
            {"chance", report.chance},
            {"frames", report.frames},
            {"objects", report.objects},
            {"ap", ap},
            {"mAP", report.mAP},
            {"positives", positives}};
}

} // namespace hp::core
