// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/acp/heatmappredictor.h"
#include "widgets/heatmaps/heatmapimage.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/video/serialloader.h"

#include <QImage>
#include <QObject>
#include <QString>
#include <QTimer>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace hp::ui {

/// What to compute: the heatmap of `frame` with an ACP checkpoint.
struct HeatmapRequest {
    QString checkpoint; ///< ACP checkpoint file
    QImage frame;       ///< the source picture, any format (converted to RGB on the worker)
    QString frameId;    ///< the stable cache id of the picture ("P01_11:3279", "file:...")
    ml::HeatmapSettings settings;
    QString cacheDir; ///< `<project>.data/heatmaps/`; empty: no cache
    /// §5.7's hand filter: CV_8UC1 of the frame's size, 128 on hands (squares whose context
    /// touches one are skipped); empty: none. Part of the cache key.
    cv::Mat handMask;
};

/// One pass of a running computation, ready for the canvas.
struct HeatmapDelivery {
    int pass = 0;
    int passes = 0;
    bool final = false;
    bool fromCache = false;
    double coverage = 0; ///< fraction of the frame covered by computed squares
    double seconds = 0;  ///< since the job's compute() started
    /// The ROI map (previews of every kind: the ROI estimate so far); final for the grasp and
    /// affordance kinds followed by the 33 maps (channel g for grasp g).
    std::vector<HeatmapImage> channels;
};

/// Runs ml::HeatmapPredictor for the two layers of the heatmap view as compute jobs of the
/// JobRunner (so they are serialized with every other compute job, show progress in the Jobs
/// dock and cancel from there). A request is first looked up in the cache by key
/// (ml::lookupCachedHeatmap: the checkpoint's metadata only) on a loader thread of its own, so
/// a hit arrives within milliseconds without loading the network even while a long compute
/// job (training, t-SNE, embedding) holds the device, and needs no job; a miss becomes a
/// compute job, which looks again when it starts (a job queued before it may have cached the
/// same map) and otherwise loads the checkpoint, and loaded
/// checkpoints are kept between jobs (at most two), so a second request on the same
/// checkpoint starts at once. Each pass is converted to HeatmapImages on the worker and handed to
/// the GUI thread through a queue drained by a 30 ms timer, so no job ever calls into a widget and
/// the GUI thread only copies finished planes. GUI thread only (the jobs are internal).
class HeatmapComputer : public QObject {
    Q_OBJECT
public:
    /// Patches per network call between cancellation checks (PredictorOptions::cancelChunk)
    /// unless setPredictorOptions() says otherwise: a superseded or cancelled job gives the
    /// compute pool back after at most this many (~0.5 s of ResNet-18 on two cores) instead of
    /// a whole batch of 256, so the next request's coarse preview is not queued behind it.
    static constexpr int kCancelChunk = 32;

    explicit HeatmapComputer(JobRunner& runner, QObject* parent = nullptr);
    ~HeatmapComputer() override;

    /// Starts `request` for `layer` (0 or 1), cancelling the layer's previous lookup or job:
    /// the cache lookup, then (on a miss) the compute job. A hit gives one final updated() and
    /// finished() (Succeeded) without a job.
    void start(int layer, HeatmapRequest request);
    /// Cancels the layer's lookup or job (nothing is cached for it).
    void cancel(int layer);
    /// The compute job of `layer`, 0 when none (also while its cache lookup runs).
    int job(int layer) const noexcept { return m_jobs[std::size_t(layer & 1)]; }
    /// A lookup or job of either layer is under way.
    bool busy() const noexcept { return m_jobs[0] || m_jobs[1] || m_lookups[0] || m_lookups[1]; }

    /// Device, batch, threads and cancellation chunk of the checkpoints loaded from now on
    /// (tests: small batches); replaces the default (CPU, automatic batch, kCancelChunk).
    void setPredictorOptions(const ml::PredictorOptions& options);

Q_SIGNALS:
    /// A pass of `layer` arrived (in order: coarse first, the final one last).
    void updated(int layer, const hp::ui::HeatmapDelivery& delivery);
    /// The job of `layer` ended; after its last updated().
    void finished(int layer, const hp::ui::JobOutcome& outcome);

private:
    struct Shared;
    void drain();
    void submitJob(int layer, std::uint64_t token, HeatmapRequest request);
    void onJobFinished(int jobId, const JobOutcome& outcome);
    void stopPollWhenIdle();

    JobRunner& m_runner;
    std::shared_ptr<Shared> m_shared;
    std::array<int, 2> m_jobs{};
    std::array<bool, 2> m_lookups{};         ///< a cache lookup of the layer is under way
    std::array<std::uint64_t, 2> m_tokens{}; ///< passes of older jobs are dropped
    QTimer m_poll;
    SerialLoader m_loader; ///< the cache lookups, one at a time (milliseconds each)
};

/// The RGB pixels of `image` as CV_8UC3 (a copy). Thread-safe.
cv::Mat rgbMat(const QImage& image);

/// A CV_32FC1 map as a HeatmapImage (a copy); other types give an empty one. Thread-safe.
HeatmapImage heatmapImage(const cv::Mat& map);

/// Splits an H x W x C interleaved array into C planes. Thread-safe.
std::vector<HeatmapImage> heatmapPlanes(const std::vector<float>& maps, int width, int height,
                                        int channels);

} // namespace hp::ui
