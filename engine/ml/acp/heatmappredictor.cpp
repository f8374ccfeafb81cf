// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/heatmappredictor.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/npy.h"
#include "ml/acp/acpcheckpoint.h"
#include "ml/acp/heatmapaccumulator.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

constexpr int kPatchColumns = 4 + kGraspCount; ///< l, t, r, b, then the 33 grasp scores

struct Fnv {
    std::uint64_t h = 1469598103934665603ull;
    void add(const void* data, std::size_t n)
    {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) {
            h ^= p[i];
            h *= 1099511628211ull;
        }
    }
    void add(std::string_view s)
    {
        add(s.data(), s.size());
        add("\x1f", 1);
    }
};

bool wantsGrasp(HeatmapKind kind)
{
    return kind != HeatmapKind::Roi;
}

/// The cache entry `key` of a `width` x `height` image, or nullopt (absent, another size,
/// damaged: a damaged entry is recomputed).
std::optional<HeatmapResult> readCacheEntry(const fs::path& cacheDir, const std::string& key,
                                            HeatmapKind kind, int width, int height)
{
    try {
        const fs::path png = cacheDir / (key + ".roi.png");
        if (!fs::exists(png))
            return std::nullopt;
        const cv::Mat raw = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
        if (raw.type() != CV_16UC1 || raw.cols != width || raw.rows != height)
            return std::nullopt;
        HeatmapResult result;
        raw.convertTo(result.roi, CV_32F, 1.0 / 65535);
        result.fromCache = true;
        if (wantsGrasp(kind)) {
            const core::NdArray patches = core::readNpy(cacheDir / (key + ".patches.npy"));
            if (patches.dtype != core::DType::Float32 || patches.shape.size() != 2 ||
                patches.shape[1] != kPatchColumns)
                return std::nullopt;
            const std::span<const float> v = patches.values<float>();
            GraspAccumulator grasp(width, height, kGraspCount);
            for (std::int64_t i = 0; i < patches.shape[0]; ++i) {
                const float* row = v.data() + i * kPatchColumns;
                grasp.add({row[0], row[1], row[2], row[3]}, {row + 4, std::size_t(kGraspCount)});
            }
            result.patches = patches.shape[0];
            result.maps = grasp.average();
            if (kind == HeatmapKind::Affordance)
                result.maps = affordanceMaps(result.roi, result.maps, kGraspCount);
        }
        return result;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

/// The exact average where covered; elsewhere the normalised Gaussian smoothing of the
/// covered values, computed at 1/8 resolution (a preview, never the final map).
cv::Mat previewMap(const RoiAccumulator& acc, double sigma)
{
    const cv::Mat exact = acc.heatmap();
    const cv::Mat covered = acc.count() > 0;
    if (cv::countNonZero(covered) == int(covered.total()))
        return exact;
    constexpr int kFactor = 8;
    const cv::Size small(std::max(1, exact.cols / kFactor), std::max(1, exact.rows / kFactor));
    cv::Mat cover;
    covered.convertTo(cover, CV_32F, 1.0 / 255);
    cv::Mat num, den;
    cv::resize(exact.mul(cover), num, small, 0, 0, cv::INTER_AREA);
    cv::resize(cover, den, small, 0, 0, cv::INTER_AREA);
    const double s = std::max(1.0, sigma / kFactor);
    cv::GaussianBlur(num, num, {0, 0}, s);
    cv::GaussianBlur(den, den, {0, 0}, s);
    cv::Mat fill;
    cv::divide(num, den + 1e-6, fill);
    cv::resize(fill, fill, exact.size(), 0, 0, cv::INTER_LINEAR);
    cv::Mat out = fill;
    exact.copyTo(out, covered);
    return out;
}

} // namespace

std::string_view heatmapKindName(HeatmapKind kind) noexcept
{
    switch (kind) {
    case HeatmapKind::Roi:
        return "roi";
    case HeatmapKind::Grasp:
        return "grasp";
    case HeatmapKind::Affordance:
        return "affordance";
    }
    return "?";
}

std::vector<std::vector<std::int64_t>>
progressivePasses(int width, int height, const InferenceGrid& grid, int coarsePatches)
{
    struct Scale {
        double side;
        std::int64_t offset;
        std::int64_t count;
    };
    std::vector<Scale> scales;
    std::int64_t offset = 0;
    for (const double s : grid.scales) {
        const auto n = std::int64_t(gridSquares(width, height, s, grid.columns, grid.rows).size());
        scales.push_back({s, offset, n});
        offset += n;
    }
    std::stable_sort(scales.begin(), scales.end(),
                     [](const Scale& a, const Scale& b) { return a.side > b.side; });
    std::vector<std::vector<std::int64_t>> passes;
    bool first = true;
    for (const Scale& scale : scales) {
        if (scale.count == 0)
            continue;
        if (!first) {
            std::vector<std::int64_t> pass(std::size_t(scale.count));
            for (std::int64_t i = 0; i < scale.count; ++i)
                pass[std::size_t(i)] = scale.offset + i;
            passes.push_back(std::move(pass));
            continue;
        }
        first = false;
        const int cols = grid.columns, rows = grid.rows;
        int k = 1;
        while (std::int64_t((cols + k - 1) / k) * ((rows + k - 1) / k) > std::max(1, coarsePatches))
            ++k;
        std::vector<std::int64_t> coarse, rest;
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c)
                (r % k == 0 && c % k == 0 ? coarse : rest)
                    .push_back(scale.offset + std::int64_t(r) * cols + c);
        passes.push_back(std::move(coarse));
        if (!rest.empty())
            passes.push_back(std::move(rest));
    }
    return passes;
}

HeatmapPredictor::HeatmapPredictor(const fs::path& checkpoint, fs::path cacheDir,
                                   const PredictorOptions& options)
    : m_predictor(checkpoint, options)
    , m_checkpoint(checkpoint)
    , m_cacheDir(std::move(cacheDir))
{
}

HeatmapPredictor::~HeatmapPredictor() = default;

std::string heatmapCacheKey(const fs::path& checkpoint, std::int64_t step, std::string_view frameId,
                            const HeatmapSettings& settings, const cv::Mat* handMask)
{
    Fnv fnv;
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(checkpoint, ec);
    fnv.add((ec ? checkpoint : canonical).string());
    fnv.add(core::str(fs::file_size(checkpoint, ec), ":",
                      fs::last_write_time(checkpoint, ec).time_since_epoch().count(), ":", step));
    fnv.add(frameId);
    std::string scales;
    for (const double s : settings.grid.scales)
        scales += core::str(s, ",");
    fnv.add(core::str(heatmapKindName(settings.kind), "|", scales, "|", settings.grid.columns, "x",
                      settings.grid.rows, "|",
                      settings.redRule && settings.kind == HeatmapKind::Roi));
    if (handMask && !handMask->empty()) {
        const cv::Mat m = handMask->isContinuous() ? *handMask : handMask->clone();
        fnv.add(m.data, m.total() * m.elemSize());
    }
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(fnv.h));
    return text;
}

std::optional<HeatmapResult> lookupCachedHeatmap(const fs::path& checkpoint,
                                                 const fs::path& cacheDir, std::string_view frameId,
                                                 const HeatmapSettings& settings, int width,
                                                 int height, const cv::Mat* handMask)
{
    if (cacheDir.empty())
        return std::nullopt;
    std::int64_t step = 0;
    try {
        step = readModelCheckpointInfo(checkpoint).step;
    } catch (const std::exception&) {
        return std::nullopt; // loading it says why
    }
    return readCacheEntry(cacheDir, heatmapCacheKey(checkpoint, step, frameId, settings, handMask),
                          settings.kind, width, height);
}

std::string HeatmapPredictor::cacheKey(std::string_view frameId, const HeatmapSettings& settings,
                                       const cv::Mat* handMask) const
{
    return heatmapCacheKey(m_checkpoint, m_predictor.info().step, frameId, settings, handMask);
}

std::optional<HeatmapResult> HeatmapPredictor::cached(std::string_view frameId,
                                                      const HeatmapSettings& settings, int width,
                                                      int height, const cv::Mat* handMask) const
{
    if (m_cacheDir.empty())
        return std::nullopt;
    return readCacheEntry(m_cacheDir, cacheKey(frameId, settings, handMask), settings.kind, width,
                          height);
}

void HeatmapPredictor::publish(const HeatmapUpdate& update,
                               const std::function<void(const HeatmapUpdate&)>& onUpdate)
{
    {
        std::lock_guard lock(m_mutex);
        m_latest = update;
    }
    if (onUpdate)
        onUpdate(update);
}

std::optional<HeatmapUpdate> HeatmapPredictor::latest() const
{
    std::lock_guard lock(m_mutex);
    return m_latest;
}

HeatmapResult HeatmapPredictor::compute(const cv::Mat& image, std::string_view frameId,
                                        const HeatmapSettings& settings, const cv::Mat* handMask,
                                        core::Feedback& feedback,
                                        const std::function<void(const HeatmapUpdate&)>& onUpdate)
{
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    if (image.type() != CV_8UC3 || image.empty())
        throw core::InvalidArgument("image", "expected a non-empty 8-bit RGB image");
    settings.grid.validate();
    if (std::optional<HeatmapResult> hit =
            cached(frameId, settings, image.cols, image.rows, handMask)) {
        HeatmapUpdate update{0, 1, true, hit->roi, 1.0, 0, 0, elapsed()};
        publish(update, onUpdate);
        hit->seconds = elapsed();
        return *hit;
    }
    const std::vector<core::Box> squares = inferenceSquares(image.cols, image.rows, settings.grid);
    std::optional<HandRegionFilter> filter;
    if (handMask)
        filter.emplace(*handMask);
    const std::vector<std::vector<std::int64_t>> passes =
        progressivePasses(image.cols, image.rows, settings.grid, settings.coarsePatches);
    std::vector<std::vector<core::Box>> passSquares;
    std::int64_t total = 0;
    for (const auto& pass : passes) {
        std::vector<core::Box> kept;
        for (const std::int64_t i : pass) {
            const core::Box& s = squares[std::size_t(i)];
            if (!filter || !filter->touchesHand(contextBox(s, m_predictor.layout())))
                kept.push_back(s);
        }
        total += std::int64_t(kept.size());
        passSquares.push_back(std::move(kept));
    }

    const bool grasp = wantsGrasp(settings.kind);
    RoiAccumulator roi(image.cols, image.rows);
    std::optional<GraspAccumulator> graspAcc;
    if (grasp)
        graspAcc.emplace(image.cols, image.rows, kGraspCount);
    std::vector<core::Box> done;
    std::vector<float> scores;
    const double previewSigma = 0.06 * std::max(image.cols, image.rows);
    feedback.setStage(core::str(heatmapKindName(settings.kind), " heatmap"));
    std::int64_t computed = 0;
    for (std::size_t p = 0; p < passSquares.size(); ++p) {
        const std::vector<core::Box>& list = passSquares[p];
        core::SubFeedback sub(feedback, total ? double(computed) / total : 0,
                              total ? double(computed + std::int64_t(list.size())) / total : 1);
        m_predictor.runSquares(image, list, grasp, sub, [&](const PatchOutputs& out) {
            for (int k = 0; k < out.count; ++k) {
                const core::Box& square = list[std::size_t(out.first + k)];
                roi.add(square, out.roi.subspan(std::size_t(k) * 4096, 4096));
                if (grasp) {
                    const auto s = out.grasp.subspan(std::size_t(k) * kGraspCount, kGraspCount);
                    graspAcc->add(square, s);
                    done.push_back(square);
                    scores.insert(scores.end(), s.begin(), s.end());
                }
            }
        });
        computed += std::int64_t(list.size());
        const bool last = p + 1 == passSquares.size();
        if (!last) {
            publish({int(p), int(passSquares.size()), false, previewMap(roi, previewSigma),
                     roi.coverage(), computed, total, elapsed()},
                    onUpdate);
        }
    }

    HeatmapResult result;
    const bool redRule = settings.redRule && settings.kind == HeatmapKind::Roi;
    result.roi = roi.heatmap(redRule ? &image : nullptr);
    result.patches = total;
    if (grasp) {
        result.maps = graspAcc->average();
        if (settings.kind == HeatmapKind::Affordance)
            result.maps = affordanceMaps(result.roi, result.maps, kGraspCount);
    }
    result.seconds = elapsed();
    publish({int(passSquares.size()) - 1, int(passSquares.size()), true, result.roi, roi.coverage(),
             computed, total, result.seconds},
            onUpdate);
    if (!m_cacheDir.empty())
        store(cacheKey(frameId, settings, handMask), result, done, scores);
    return result;
}

void HeatmapPredictor::store(const std::string& key, const HeatmapResult& result,
                             const std::vector<core::Box>& squares,
                             const std::vector<float>& scores) const
{
    fs::create_directories(m_cacheDir);
    cv::Mat raw;
    result.roi.convertTo(raw, CV_16U, 65535.0);
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", raw, png))
        throw core::FileError(m_cacheDir / (key + ".roi.png"), "could not encode the heatmap");
    if (!squares.empty()) {
        std::vector<float> rows;
        rows.reserve(squares.size() * kPatchColumns);
        for (std::size_t i = 0; i < squares.size(); ++i) {
            const core::Box& b = squares[i];
            rows.insert(rows.end(), {float(b.left), float(b.top), float(b.right), float(b.bottom)});
            rows.insert(rows.end(), scores.begin() + std::ptrdiff_t(i * kGraspCount),
                        scores.begin() + std::ptrdiff_t((i + 1) * kGraspCount));
        }
        core::writeNpy(
            m_cacheDir / (key + ".patches.npy"),
            core::NdArray::from<float>({std::int64_t(squares.size()), kPatchColumns}, rows));
    }
    // The PNG last: its presence marks a complete entry.
    core::writeFileAtomic(m_cacheDir / (key + ".roi.png"),
                          std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

} // namespace hp::ml
