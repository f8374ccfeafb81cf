// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/heatmapcomputer.h"

#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/acp/graspclasses.h"

#include <QFile>
#include <QFileInfo>

#include <opencv2/core.hpp>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <optional>

namespace fs = std::filesystem;

namespace hp::ui {
namespace {

constexpr int kDrainIntervalMs = 30;
constexpr std::size_t kLoadedCheckpoints = 2; ///< A and B of a comparison

fs::path encoded(const QString& path)
{
    return QFile::encodeName(path).toStdString();
}

const cv::Mat* maskOf(const HeatmapRequest& request)
{
    return request.handMask.empty() ? nullptr : &request.handMask;
}

/// The cached map of `request`, or nullopt; never throws.
std::optional<ml::HeatmapResult> lookup(const HeatmapRequest& request)
{
    try {
        return ml::lookupCachedHeatmap(
            encoded(request.checkpoint), encoded(request.cacheDir), request.frameId.toStdString(),
            request.settings, request.frame.width(), request.frame.height(), maskOf(request));
    } catch (const std::exception&) {
        return std::nullopt; // the job computes it and says what is wrong
    }
}

/// The last delivery of a request: the ROI map, then for grasps and affordances the 33 maps;
/// the passes of the computation when it ran (`latest`).
HeatmapDelivery finalDelivery(const ml::HeatmapResult& result,
                              const std::optional<ml::HeatmapUpdate>& latest,
                              const HeatmapRequest& request)
{
    HeatmapDelivery d;
    d.final = true;
    d.fromCache = result.fromCache;
    d.coverage = 1;
    d.seconds = result.seconds;
    d.passes = 1;
    if (latest) {
        d.pass = latest->pass;
        d.passes = latest->passes;
        d.coverage = latest->coverage;
    }
    d.channels.push_back(heatmapImage(result.roi));
    if (request.settings.kind != ml::HeatmapKind::Roi) {
        std::vector<HeatmapImage> planes = heatmapPlanes(result.maps, request.frame.width(),
                                                         request.frame.height(), ml::kGraspCount);
        std::move(planes.begin(), planes.end(), std::back_inserter(d.channels));
    }
    return d;
}

} // namespace

struct HeatmapComputer::Shared {
    struct Pending {
        enum class Kind {
            Pass, ///< a pass of a compute job
            Hit,  ///< the lookup's final delivery: the request is done
            Miss  ///< the lookup found nothing: `request` becomes a job
        };
        Kind kind;
        int layer;
        std::uint64_t token;
        HeatmapDelivery delivery;
        std::optional<HeatmapRequest> request;
    };
    std::mutex mutex;
    std::deque<Pending> pending;
    ml::PredictorOptions options{.cancelChunk = kCancelChunk};

    /// Compute thread only: the compute pool runs one job at a time.
    struct Loaded {
        std::string key;
        std::unique_ptr<ml::HeatmapPredictor> predictor;
    };
    std::vector<Loaded> loaded; ///< least recently used first

    void push(Pending p)
    {
        std::lock_guard lock(mutex);
        pending.push_back(std::move(p));
    }

    /// The predictor of `checkpoint` (loaded once per file version, options and cache folder).
    ml::HeatmapPredictor& predictor(const fs::path& checkpoint, const fs::path& cacheDir,
                                    const ml::PredictorOptions& options)
    {
        std::error_code ec;
        const std::string key = core::str(
            checkpoint.string(), "|", cacheDir.string(), "|", fs::file_size(checkpoint, ec), "|",
            fs::last_write_time(checkpoint, ec).time_since_epoch().count(), "|", options.device,
            "|", options.batch, "|", options.threads, "|", options.cancelChunk);
        for (auto it = loaded.begin(); it != loaded.end(); ++it)
            if (it->key == key) {
                std::rotate(it, it + 1, loaded.end());
                return *loaded.back().predictor;
            }
        auto predictor = std::make_unique<ml::HeatmapPredictor>(checkpoint, cacheDir, options);
        if (loaded.size() >= kLoadedCheckpoints)
            loaded.erase(loaded.begin());
        loaded.push_back({key, std::move(predictor)});
        return *loaded.back().predictor;
    }
};

cv::Mat rgbMat(const QImage& image)
{
    const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
    if (rgb.isNull())
        return {};
    const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()),
                       std::size_t(rgb.bytesPerLine()));
    return view.clone();
}

HeatmapImage heatmapImage(const cv::Mat& map)
{
    if (map.empty() || map.type() != CV_32FC1)
        return {};
    HeatmapImage out{map.cols, map.rows, {}};
    out.values.resize(map.total());
    for (int y = 0; y < map.rows; ++y)
        std::copy_n(map.ptr<float>(y), map.cols, out.values.data() + std::size_t(y) * map.cols);
    return out;
}

std::vector<HeatmapImage> heatmapPlanes(const std::vector<float>& maps, int width, int height,
                                        int channels)
{
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    if (channels <= 0 || maps.size() != pixels * std::size_t(channels))
        return {};
    std::vector<HeatmapImage> planes(std::size_t(channels),
                                     HeatmapImage{width, height, std::vector<float>(pixels)});
    for (std::size_t i = 0; i < pixels; ++i)
        for (std::size_t c = 0; c < std::size_t(channels); ++c)
            planes[c].values[i] = maps[i * std::size_t(channels) + c];
    return planes;
}

HeatmapComputer::HeatmapComputer(JobRunner& runner, QObject* parent)
    : QObject(parent)
    , m_runner(runner)
    , m_shared(std::make_shared<Shared>())
{
    m_poll.setInterval(kDrainIntervalMs);
    connect(&m_poll, &QTimer::timeout, this, &HeatmapComputer::drain);
    connect(&m_runner, &JobRunner::jobFinished, this, &HeatmapComputer::onJobFinished);
}

HeatmapComputer::~HeatmapComputer()
{
    // The jobs hold the shared state, not this object; they stop at their next check.
    cancel(0);
    cancel(1);
}

void HeatmapComputer::setPredictorOptions(const ml::PredictorOptions& options)
{
    std::lock_guard lock(m_shared->mutex);
    m_shared->options = options;
}

void HeatmapComputer::start(int layer, HeatmapRequest request)
{
    layer &= 1;
    cancel(layer);
    const std::uint64_t token = ++m_tokens[std::size_t(layer)];
    m_lookups[std::size_t(layer)] = true;
    m_poll.start();
    m_loader.start([shared = m_shared, layer, token, request = std::move(request)]() mutable {
        using Kind = Shared::Pending::Kind;
        if (const std::optional<ml::HeatmapResult> hit = lookup(request))
            shared->push({Kind::Hit, layer, token, finalDelivery(*hit, std::nullopt, request), {}});
        else
            shared->push({Kind::Miss, layer, token, {}, std::move(request)});
    });
}

void HeatmapComputer::submitJob(int layer, std::uint64_t token, HeatmapRequest request)
{
    const QString title =
        tr("%1 heatmap %2 (%3)")
            .arg(QString::fromLatin1(ml::heatmapKindName(request.settings.kind).data()))
            .arg(layer ? QStringLiteral("B") : QStringLiteral("A"))
            .arg(QFileInfo(request.checkpoint).fileName());
    const auto body = [shared = m_shared, layer, token,
                       request = std::move(request)](core::Feedback& feedback) {
        using Kind = Shared::Pending::Kind;
        ml::PredictorOptions options;
        {
            std::lock_guard lock(shared->mutex);
            options = shared->options;
        }
        // Looked up again: a job queued before this one may have cached the same map.
        std::optional<ml::HeatmapResult> hit = lookup(request);
        std::optional<ml::HeatmapUpdate> latest;
        if (!hit) {
            const cv::Mat image = rgbMat(request.frame);
            feedback.setStage("loading the checkpoint");
            ml::HeatmapPredictor& predictor =
                shared->predictor(encoded(request.checkpoint), encoded(request.cacheDir), options);
            feedback.throwIfCanceled();
            hit = predictor.compute(
                image, request.frameId.toStdString(), request.settings, maskOf(request), feedback,
                [&](const ml::HeatmapUpdate& update) {
                    if (update.final) // delivered below, with the grasp maps
                        return;
                    HeatmapDelivery d{update.pass,     update.passes,  false, false,
                                      update.coverage, update.seconds, {}};
                    d.channels.push_back(heatmapImage(update.roi));
                    shared->push({Kind::Pass, layer, token, std::move(d), {}});
                });
            latest = predictor.latest();
        }
        shared->push({Kind::Pass, layer, token, finalDelivery(*hit, latest, request), {}});
    };
    m_jobs[std::size_t(layer)] = m_runner.submit(title, body, JobRunner::Pool::Compute);
}

void HeatmapComputer::cancel(int layer)
{
    layer &= 1;
    if (m_lookups[std::size_t(layer)]) {
        m_lookups[std::size_t(layer)] = false;
        ++m_tokens[std::size_t(layer)]; // its answer is dropped
    }
    if (const int id = m_jobs[std::size_t(layer)]) {
        m_runner.cancel(id);
        m_jobs[std::size_t(layer)] = 0;
        ++m_tokens[std::size_t(layer)]; // its queued passes are dropped
    }
    stopPollWhenIdle();
}

void HeatmapComputer::stopPollWhenIdle()
{
    if (!busy())
        m_poll.stop();
}

void HeatmapComputer::drain()
{
    std::deque<Shared::Pending> batch;
    {
        std::lock_guard lock(m_shared->mutex);
        batch.swap(m_shared->pending);
    }
    using Kind = Shared::Pending::Kind;
    for (Shared::Pending& p : batch) {
        const auto layer = std::size_t(p.layer);
        if (p.token != m_tokens[layer]) // superseded or cancelled
            continue;
        switch (p.kind) {
        case Kind::Pass:
            Q_EMIT updated(p.layer, p.delivery);
            break;
        case Kind::Hit:
            m_lookups[layer] = false;
            Q_EMIT updated(p.layer, p.delivery);
            stopPollWhenIdle();
            Q_EMIT finished(p.layer, JobOutcome{});
            break;
        case Kind::Miss:
            m_lookups[layer] = false;
            submitJob(p.layer, p.token, std::move(*p.request));
            break;
        }
    }
}

void HeatmapComputer::onJobFinished(int jobId, const JobOutcome& outcome)
{
    for (int layer = 0; layer < 2; ++layer) {
        if (jobId != m_jobs[std::size_t(layer)])
            continue;
        drain();
        m_jobs[std::size_t(layer)] = 0;
        stopPollWhenIdle();
        Q_EMIT finished(layer, outcome);
    }
}

} // namespace hp::ui
