// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/acppredictor.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/imaging/pillowresample.h"
#include "ml/acp/acpsampler.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpbatch.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/detail/prefetcher.h"
#include "ml/acp/heatmapaccumulator.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <optional>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

constexpr std::int64_t kInputFloats = 3 * kAcpInputSize * kAcpInputSize;
constexpr std::int64_t kOutputFloats = kAcpOutputSize * kAcpOutputSize;

double secondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void checkImage(const cv::Mat& image, const cv::Mat* handMask)
{
    if (image.type() != CV_8UC3 || image.empty())
        throw core::InvalidArgument("image", "expected a non-empty 8-bit RGB image");
    if (handMask && (handMask->type() != CV_8UC1 || handMask->size() != image.size()))
        throw core::InvalidArgument("--hand-mask", core::str("must be an 8-bit greyscale mask of ",
                                                             image.cols, "x", image.rows));
}

/// The squares whose context does not touch a hand region, and how many were dropped.
std::vector<core::Box> keptSquares(const std::vector<core::Box>& squares, const cv::Mat* handMask,
                                   ContextLayout layout, std::int64_t& skipped)
{
    skipped = 0;
    if (!handMask)
        return squares;
    const HandRegionFilter filter(*handMask);
    std::vector<core::Box> kept;
    kept.reserve(squares.size());
    for (const core::Box& s : squares) {
        if (filter.touchesHand(contextBox(s, layout)))
            ++skipped;
        else
            kept.push_back(s);
    }
    return kept;
}

/// Window origins along one axis of the fast path: 0, stride, ... while a window fits.
std::vector<int> windowOrigins(int padded, int steps)
{
    std::vector<int> out;
    if (padded < kAcpInputSize)
        return out;
    const int stride = steps > 1 ? std::max(1, (padded - 130) / (steps - 1)) : padded;
    for (int v = 0; v + kAcpInputSize <= padded; v += stride)
        out.push_back(v);
    return out;
}

struct Prepared {
    torch::Tensor input;
    std::int64_t first = 0;
    int count = 0;
};

} // namespace

void InferenceGrid::validate() const
{
    if (scales.empty())
        throw core::InvalidArgument("--scales", "needs at least one square size");
    for (const double s : scales)
        if (!std::isfinite(s) || s < 2 || s > 100000)
            throw core::InvalidArgument("--scales",
                                        core::str("square size ", s, " is not in 2..100000"));
    if (columns < 1 || rows < 1 || columns > 10000 || rows > 10000)
        throw core::InvalidArgument("--grid", core::str(columns, "x", rows, " is not in 1..10000"));
}

std::int64_t InferenceGrid::patchCount(int width, int height) const
{
    return std::int64_t(inferenceSquares(width, height, *this).size());
}

std::vector<double> parseScales(std::string_view text)
{
    std::vector<double> out;
    for (const std::string& part : core::split(text, ','))
        out.push_back(core::parseDouble(part, "--scales"));
    InferenceGrid{out, 1, 1}.validate();
    return out;
}

void parseGrid(std::string_view text, int& columns, int& rows)
{
    const std::vector<std::string> parts = core::split(core::toLower(text), 'x');
    if (parts.size() != 2)
        throw core::InvalidArgument("--grid", core::str("expected COLUMNSxROWS like 80x50, not '",
                                                        core::printable(text), "'"));
    columns = int(core::parseInt(parts[0], "--grid"));
    rows = int(core::parseInt(parts[1], "--grid"));
    InferenceGrid{{30}, columns, rows}.validate();
}

std::vector<core::Box> inferenceSquares(int width, int height, const InferenceGrid& grid)
{
    std::vector<core::Box> out;
    for (const double s : grid.scales) {
        const std::vector<core::Box> squares =
            gridSquares(width, height, s, grid.columns, grid.rows);
        out.insert(out.end(), squares.begin(), squares.end());
    }
    return out;
}

struct AcpPredictor::Impl {
    ModelCheckpointInfo info;
    AcpTrainConfig config;
    bool graspTrained = false;
    torch::Device device{torch::kCPU};
    std::optional<detail::AcpInference> net;
    int batch = 256;
    int chunk = 0; ///< PredictorOptions::cancelChunk

    /// Patches per network call: the batch, or the cancellation chunk when smaller.
    int callSize() const { return chunk > 0 ? std::min(batch, chunk) : batch; }

    /// Runs `count` patches, `prepare(i, out)` writing patch i's normalised floats.
    void run(std::int64_t count, const std::function<void(std::int64_t, float*)>& prepare,
             bool grasp, core::Feedback& feedback,
             const std::function<void(const PatchOutputs&)>& onBatch)
    {
        const std::int64_t batches = (count + batch - 1) / batch;
        const bool pinned = device.is_cuda();
        const int size = batch;
        detail::Prefetcher<Prepared> loader(batches, 2, [&](std::int64_t i) {
            Prepared p;
            p.first = i * size;
            p.count = int(std::min<std::int64_t>(size, count - p.first));
            p.input = torch::empty({p.count, 3, kAcpInputSize, kAcpInputSize},
                                   torch::TensorOptions().pinned_memory(pinned));
            float* data = p.input.data_ptr<float>();
            // A cancelled run never reaches the network again (cancellation is sticky and
            // forward() polls it first), so the rest of this batch is left uncut.
            for (int k = 0; k < p.count && !feedback.isCanceled(); ++k)
                prepare(p.first + k, data + k * kInputFloats);
            return p;
        });
        torch::NoGradGuard noGrad;
        std::int64_t done = 0;
        while (std::optional<Prepared> p = loader.next()) {
            forward(*p, grasp, feedback, onBatch);
            done += p->count;
            feedback.setProgress(double(done), double(count), "patches");
        }
    }

    /// One prepared batch through the network in calls of callSize() patches, polling
    /// cancellation before each; on CUDA out-of-memory the batch size is halved for this and
    /// later calls.
    void forward(const Prepared& p, bool grasp, core::Feedback& feedback,
                 const std::function<void(const PatchOutputs&)>& onBatch)
    {
        for (std::int64_t start = 0; start < p.count;) {
            feedback.throwIfCanceled();
            const std::int64_t n = std::min<std::int64_t>(callSize(), p.count - start);
            try {
                const torch::Tensor x = p.input.slice(0, start, start + n).to(device, true);
                const detail::AcpOutput out = net->forward(x, grasp);
                const torch::Tensor roi = torch::sigmoid(out.roi).cpu().contiguous();
                torch::Tensor scores;
                if (grasp)
                    scores = torch::sigmoid(out.grasp).cpu().contiguous();
                PatchOutputs outputs;
                outputs.first = p.first + start;
                outputs.count = int(n);
                outputs.roi = {roi.data_ptr<float>(), std::size_t(n * kOutputFloats)};
                if (scores.defined())
                    outputs.grasp = {scores.data_ptr<float>(), std::size_t(n * kGraspCount)};
                onBatch(outputs);
                start += n;
            } catch (const c10::OutOfMemoryError&) {
                if (batch <= 1)
                    throw core::Error("out of device memory even for one patch");
                batch = std::max(1, batch / 2);
            }
        }
    }
};

AcpPredictor::AcpPredictor(const fs::path& checkpoint, const PredictorOptions& options)
    : m_impl(std::make_unique<Impl>())
{
    configureRuntime(options.threads);
    const detail::ModelCheckpoint ckpt =
        detail::readModelCheckpoint(checkpoint, CheckpointKind::Acp);
    m_impl->info = ckpt.info;
    try {
        m_impl->config = AcpTrainConfig::fromJson(ckpt.info.config);
        m_impl->graspTrained =
            nlohmann::json::parse(ckpt.info.config).value("grasp_trained", false);
    } catch (const core::Error& e) {
        throw core::FileError(checkpoint, core::str("bad training config: ", e.what()));
    }
    m_impl->device = detail::parseDevice(options.device);
    detail::AcpNet net(m_impl->config.backbone);
    detail::loadModuleState(*net, ckpt.model, checkpoint);
    net->to(m_impl->device);
    m_impl->net.emplace(std::move(net));
    if (options.batch < 0 || options.batch > 65536)
        throw core::InvalidArgument("--batch", "must be 0..65536");
    m_impl->batch = options.batch > 0 ? options.batch : (m_impl->device.is_cuda() ? 512 : 256);
    if (options.cancelChunk < 0 || options.cancelChunk > 65536)
        throw core::InvalidArgument("cancel chunk", "must be 0..65536");
    m_impl->chunk = options.cancelChunk;
}

AcpPredictor::AcpPredictor(AcpPredictor&&) noexcept = default;
AcpPredictor& AcpPredictor::operator=(AcpPredictor&&) noexcept = default;
AcpPredictor::~AcpPredictor() = default;

const ModelCheckpointInfo& AcpPredictor::info() const noexcept
{
    return m_impl->info;
}
ContextLayout AcpPredictor::layout() const noexcept
{
    return m_impl->config.sampling.context;
}
bool AcpPredictor::hidesHand() const noexcept
{
    return m_impl->config.sampling.hideHand;
}
bool AcpPredictor::graspTrained() const noexcept
{
    return m_impl->graspTrained;
}
int AcpPredictor::batchSize() const noexcept
{
    return m_impl->batch;
}
int AcpPredictor::chunkSize() const noexcept
{
    return m_impl->callSize();
}

void AcpPredictor::runSquares(const cv::Mat& image, std::span<const core::Box> squares, bool grasp,
                              core::Feedback& feedback,
                              const std::function<void(const PatchOutputs&)>& onBatch)
{
    checkImage(image, nullptr);
    const ContextLayout layout = this->layout();
    const bool hide = hidesHand();
    m_impl->run(
        std::int64_t(squares.size()),
        [&](std::int64_t i, float* out) {
            const cv::Mat input = acpContextInput(image, squares[std::size_t(i)], layout, hide);
            if (input.empty())
                std::fill_n(out, kInputFloats, 0.0f);
            else
                detail::normalizeInto(input, out);
        },
        grasp, feedback, onBatch);
}

RoiResult AcpPredictor::predictRoi(const cv::Mat& image, const InferenceGrid& grid,
                                   const cv::Mat* handMask, bool redRule, core::Feedback& feedback)
{
    checkImage(image, handMask);
    grid.validate();
    const auto start = std::chrono::steady_clock::now();
    RoiResult result;
    const std::vector<core::Box> squares = keptSquares(
        inferenceSquares(image.cols, image.rows, grid), handMask, layout(), result.skipped);
    RoiAccumulator acc(image.cols, image.rows);
    runSquares(image, squares, false, feedback, [&](const PatchOutputs& out) {
        for (int k = 0; k < out.count; ++k)
            acc.add(squares[std::size_t(out.first + k)],
                    out.roi.subspan(std::size_t(k) * kOutputFloats, kOutputFloats));
    });
    result.patches = std::int64_t(squares.size());
    result.heatmap = acc.heatmap(redRule ? &image : nullptr);
    result.sum = acc.sum();
    result.count = acc.count();
    result.seconds = secondsSince(start);
    return result;
}

RoiResult AcpPredictor::predictRoiFast(const cv::Mat& image, const InferenceGrid& grid,
                                       const cv::Mat* handMask, bool redRule,
                                       core::Feedback& feedback)
{
    checkImage(image, handMask);
    grid.validate();
    const auto start = std::chrono::steady_clock::now();
    RoiResult result;
    RoiAccumulator acc(image.cols, image.rows);
    const MaskBlock block = maskBlock(layout());
    const int padTop = block.top, padLeft = block.left;
    const int padBottom = kAcpInputSize - block.top - block.size;
    const int padRight = kAcpInputSize - block.left - block.size;
    const bool hide = hidesHand();
    for (const double s : grid.scales) {
        const double f = kAcpInputSize / (2 * s);
        const int w = int(image.cols * f), h = int(image.rows * f);
        if (w < 1 || h < 1)
            continue;
        cv::Mat padded;
        cv::copyMakeBorder(core::pillowResize(image, {w, h}, core::PillowFilter::Lanczos), padded,
                           padTop, padBottom, padLeft, padRight, cv::BORDER_CONSTANT,
                           cv::Scalar::all(0));
        std::optional<HandRegionFilter> filter;
        if (handMask) {
            cv::Mat gt;
            cv::copyMakeBorder(core::pillowResize(*handMask, {w, h}, core::PillowFilter::Nearest),
                               gt, padTop, padBottom, padLeft, padRight, cv::BORDER_CONSTANT,
                               cv::Scalar(0));
            filter.emplace(gt);
        }
        std::vector<cv::Point> windows;
        for (const int y : windowOrigins(padded.rows, grid.rows))
            for (const int x : windowOrigins(padded.cols, grid.columns)) {
                if (filter && filter->touchesHand({double(x), double(y), x + 128.0, y + 128.0}))
                    ++result.skipped;
                else
                    windows.emplace_back(x, y);
            }
        cv::Mat sum(padded.size(), CV_32FC1, cv::Scalar(0));
        cv::Mat count(padded.size(), CV_32FC1, cv::Scalar(0));
        m_impl->run(
            std::int64_t(windows.size()),
            [&](std::int64_t i, float* out) {
                const cv::Point& o = windows[std::size_t(i)];
                cv::Mat window = padded(cv::Rect(o.x, o.y, kAcpInputSize, kAcpInputSize)).clone();
                if (hide)
                    window(cv::Rect(block.left, block.top, block.size, block.size))
                        .setTo(cv::Scalar::all(0));
                detail::normalizeInto(window, out);
            },
            false, feedback,
            [&](const PatchOutputs& out) {
                for (int k = 0; k < out.count; ++k) {
                    const cv::Point& o = windows[std::size_t(out.first + k)];
                    const cv::Rect area(o.x + block.left, o.y + block.top, block.size, block.size);
                    const cv::Mat map(kAcpOutputSize, kAcpOutputSize, CV_32FC1,
                                      const_cast<float*>(out.roi.data()) +
                                          std::size_t(k) * kOutputFloats);
                    if (block.size == kAcpOutputSize)
                        sum(area) += map;
                    else {
                        cv::Mat resized;
                        cv::resize(map, resized, area.size(), 0, 0, cv::INTER_LINEAR);
                        sum(area) += resized;
                    }
                    count(area) += 1.0;
                }
            });
        result.patches += std::int64_t(windows.size());
        const cv::Rect inner(padLeft, padTop, w, h);
        cv::Mat fullSum, fullCount;
        cv::resize(sum(inner), fullSum, image.size(), 0, 0, cv::INTER_LINEAR);
        cv::resize(count(inner), fullCount, image.size(), 0, 0, cv::INTER_NEAREST);
        acc.addSums(fullSum, fullCount);
    }
    result.heatmap = acc.heatmap(redRule ? &image : nullptr, 1e-8);
    result.sum = acc.sum();
    result.count = acc.count();
    // The bilinear sums reach a pixel or two past the NEAREST counts at the edges of what the
    // windows cover, and where sums and counts step at different places Σpred / Σcount can pass
    // 1; the reference's Σpred / (Σcount + 1e-8) gives up to ~1e8 there, out of range for its uint8
    // cast. Uncovered pixels are 0 as on the slow path, and the map stays a probability.
    result.heatmap.setTo(0, result.count == 0);
    cv::min(result.heatmap, 1.0, result.heatmap);
    result.seconds = secondsSince(start);
    return result;
}

GraspResult AcpPredictor::predictGrasp(const cv::Mat& image, const InferenceGrid& grid,
                                       const cv::Mat* handMask, core::Feedback& feedback)
{
    return dense(image, grid, handMask, false, feedback).grasp;
}

AffordanceResult AcpPredictor::predictAffordance(const cv::Mat& image, const InferenceGrid& grid,
                                                 const cv::Mat* handMask, core::Feedback& feedback)
{
    return dense(image, grid, handMask, true, feedback);
}

AffordanceResult AcpPredictor::dense(const cv::Mat& image, const InferenceGrid& grid,
                                     const cv::Mat* handMask, bool affordance,
                                     core::Feedback& feedback)
{
    checkImage(image, handMask);
    grid.validate();
    const auto start = std::chrono::steady_clock::now();
    AffordanceResult result;
    std::int64_t skipped = 0;
    const std::vector<core::Box> squares =
        keptSquares(inferenceSquares(image.cols, image.rows, grid), handMask, layout(), skipped);
    RoiAccumulator roi(image.cols, image.rows);
    GraspAccumulator grasp(image.cols, image.rows, kGraspCount);
    runSquares(image, squares, true, feedback, [&](const PatchOutputs& out) {
        for (int k = 0; k < out.count; ++k) {
            const core::Box& square = squares[std::size_t(out.first + k)];
            if (affordance)
                roi.add(square, out.roi.subspan(std::size_t(k) * kOutputFloats, kOutputFloats));
            grasp.add(square, out.grasp.subspan(std::size_t(k) * kGraspCount, kGraspCount));
        }
    });
    const double seconds = secondsSince(start);
    result.grasp.width = image.cols;
    result.grasp.height = image.rows;
    result.grasp.maps = grasp.average();
    result.grasp.patches = std::int64_t(squares.size());
    result.grasp.skipped = skipped;
    result.grasp.seconds = seconds;
    if (affordance) {
        result.roi.heatmap = roi.heatmap();
        result.roi.sum = roi.sum();
        result.roi.count = roi.count();
        result.roi.patches = result.grasp.patches;
        result.roi.skipped = skipped;
        result.roi.seconds = seconds;
        result.affordance = affordanceMaps(result.roi.heatmap, result.grasp.maps, kGraspCount);
    }
    return result;
}

} // namespace hp::ml
