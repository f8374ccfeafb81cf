// SPDX-License-Identifier: GPL-3.0-or-later
// Progressive, cached heatmaps for the GUI (torch-free facade): a coarse pass (one scale, a
// sparse subset of its grid) arrives within seconds, refined passes follow, each pasted into
// the same accumulator, so the last pass is exactly the full protocol of §5.7. Results are
// cached on disk per (model, frame, settings).
#pragma once

#include "ml/acp/acppredictor.h"

#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

enum class HeatmapKind {
    Roi,        ///< regions of interaction (§5.7)
    Grasp,      ///< the 33 grasp maps (§5.8)
    Affordance, ///< ROI x grasp (§5.8)
};

std::string_view heatmapKindName(HeatmapKind kind) noexcept; ///< "roi", "grasp", "affordance"

struct HeatmapSettings {
    HeatmapKind kind = HeatmapKind::Roi;
    InferenceGrid grid;     ///< ROI default: 30/50/80 on 80x50
    bool redRule = true;    ///< pixels with red 0 become 0 (ROI kind only, as §5.7)
    int coarsePatches = 96; ///< at most this many patches in the first pass
};

/// The passes of a progressive run: indices into inferenceSquares(width, height, grid).
/// Pass 0 holds every k-th column and row of the largest scale (k the smallest stride giving at
/// most `coarsePatches` squares), pass 1 the rest of that scale, then one pass per remaining
/// scale from large to small. Every square is in exactly one pass.
std::vector<std::vector<std::int64_t>>
progressivePasses(int width, int height, const InferenceGrid& grid, int coarsePatches);

/// Reported after each pass.
struct HeatmapUpdate {
    int pass = 0;
    int passes = 0;
    bool final = false;
    /// CV_32FC1 ROI estimate so far. Before the final pass, pixels no square covers yet are
    /// filled from their neighbours (normalised Gaussian smoothing of sum and count) so a
    /// preview has no holes; the final map is the exact average.
    cv::Mat roi;
    double coverage = 0; ///< fraction of pixels covered by a computed square
    std::int64_t patchesDone = 0;
    std::int64_t patchesTotal = 0;
    double seconds = 0; ///< since compute() started
};

struct HeatmapResult {
    cv::Mat roi;             ///< CV_32FC1 (Grasp kind: the ROI map of the same patches)
    std::vector<float> maps; ///< H x W x 33 (Grasp: grasp maps; Affordance: ROI x grasp)
    std::int64_t patches = 0;
    bool fromCache = false;
    double seconds = 0;
};

/// The cache key of a frame (the caller's stable id, e.g. "P01_11:3279") and settings for the
/// checkpoint file `checkpoint` at optimiser step `step`: hex of a 64-bit FNV-1a hash of the
/// checkpoint (canonical path, size, modification time, step), the frame id, the settings and
/// the hand mask's bytes. Pure apart from stat() of the file; thread-safe.
std::string heatmapCacheKey(const std::filesystem::path& checkpoint, std::int64_t step,
                            std::string_view frameId, const HeatmapSettings& settings,
                            const cv::Mat* handMask = nullptr);

/// Looks a heatmap up in `cacheDir` without loading the network: the checkpoint's step comes
/// from its metadata (readModelCheckpointInfo, a few KB read), so a hit costs the PNG decode
/// (milliseconds) instead of the model load (seconds). The result of a `width` x `height`
/// image, or nullopt when there is no complete entry of that size; never throws for a damaged
/// entry or an unreadable checkpoint (nullopt: compute() will say what is wrong). Thread-safe.
std::optional<HeatmapResult> lookupCachedHeatmap(const std::filesystem::path& checkpoint,
                                                 const std::filesystem::path& cacheDir,
                                                 std::string_view frameId,
                                                 const HeatmapSettings& settings, int width,
                                                 int height, const cv::Mat* handMask = nullptr);

/// Thread-safety: compute() runs on one worker thread at a time; latest() and cancel via the
/// Feedback may be called from any thread.
class HeatmapPredictor {
public:
    /// Loads the checkpoint (see AcpPredictor). `cacheDir` empty: no cache; else created when
    /// first written (the project's `<name>.data/heatmaps/`).
    HeatmapPredictor(const std::filesystem::path& checkpoint, std::filesystem::path cacheDir,
                     const PredictorOptions& options = {});
    ~HeatmapPredictor();

    /// heatmapCacheKey() of this predictor's checkpoint and step.
    std::string cacheKey(std::string_view frameId, const HeatmapSettings& settings,
                         const cv::Mat* handMask = nullptr) const;
    /// The cached result, or nullopt. Never throws for a damaged cache entry (it is ignored).
    std::optional<HeatmapResult> cached(std::string_view frameId, const HeatmapSettings& settings,
                                        int width, int height,
                                        const cv::Mat* handMask = nullptr) const;

    /// Computes (or loads from the cache) the heatmap of `image` (CV_8UC3 RGB), calling
    /// `onUpdate` on this thread after every pass (once, final, for a cache hit). Blocking;
    /// progress in patches; cancellable between batches (core::CanceledError, nothing cached).
    HeatmapResult compute(const cv::Mat& image, std::string_view frameId,
                          const HeatmapSettings& settings, const cv::Mat* handMask,
                          core::Feedback& feedback,
                          const std::function<void(const HeatmapUpdate&)>& onUpdate = {});

    /// The last update of the running (or last) compute(), for polling. Thread-safe.
    std::optional<HeatmapUpdate> latest() const;

    AcpPredictor& predictor() noexcept { return m_predictor; }

private:
    void publish(const HeatmapUpdate& update,
                 const std::function<void(const HeatmapUpdate&)>& onUpdate);
    void store(const std::string& key, const HeatmapResult& result,
               const std::vector<core::Box>& squares, const std::vector<float>& scores) const;

    AcpPredictor m_predictor;
    std::filesystem::path m_checkpoint;
    std::filesystem::path m_cacheDir;
    mutable std::mutex m_mutex;
    std::optional<HeatmapUpdate> m_latest;
};

} // namespace hp::ml
