// SPDX-License-Identifier: GPL-3.0-or-later
// Dense inference with a trained ACP network (reference §5.7, §5.8): regions of interaction
// (the slow `inference_ROI` path and the fast rescale-and-unfold path), grasps afforded per
// pixel (GAO) and affordances (ROI x grasp). Torch-free facade.
#pragma once

#include "core/geom/box.h"
#include "ml/acp/acpcheckpoint.h"
#include "ml/acp/acpgeometry.h"
#include "ml/acp/graspclasses.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

/// Square sizes and grid of dense inference. ROI (§5.7): s ∈ {30, 50, 80} on an 80 x 50 grid
/// (12,000 patches at 1920x1080). GAO (§5.8): s = 80 on 40 x 40.
struct InferenceGrid {
    std::vector<double> scales{30, 50, 80};
    int columns = 80;
    int rows = 50;

    static InferenceGrid gao() { return {{80}, 40, 40}; }
    /// Throws core::InvalidArgument naming `--scales` / `--grid` when a value is out of range.
    void validate() const;
    /// Patches on a width x height image (before any hand filtering).
    std::int64_t patchCount(int width, int height) const;
};

/// Parses "30,50,80" and "80x50" (the CLI's --scales and --grid); throws
/// core::InvalidArgument naming the option.
std::vector<double> parseScales(std::string_view text);
void parseGrid(std::string_view text, int& columns, int& rows);

/// Every square of `grid` on a width x height image, scale by scale in the grid's order, each
/// scale's squares row by row (gridSquares).
std::vector<core::Box> inferenceSquares(int width, int height, const InferenceGrid& grid);

struct PredictorOptions {
    std::string device = "cpu"; ///< "cpu", "cuda", "cuda:N"
    /// Patches per network call; 0 chooses (256 on the CPU, 512 on CUDA, halved on CUDA
    /// out-of-memory until it fits).
    int batch = 0;
    int threads = 0; ///< LibTorch intra-op threads (0: all cores, or $HP_THREADS)
    /// Patches per network call inside a batch, cancellation polled before each call (0: the
    /// whole batch in one call). A small value lets a cancelled job give the device back after
    /// one such chunk instead of a whole batch (the GUI uses 32); outputs are the same up to
    /// float rounding (each patch is computed on its own, batch norm is in eval mode).
    int cancelChunk = 0;
};

/// The network outputs of one batch of patches, in patch order.
struct PatchOutputs {
    std::int64_t first = 0; ///< index of the batch's first patch
    int count = 0;
    std::span<const float> roi;   ///< count x 64 x 64 probabilities (sigmoid)
    std::span<const float> grasp; ///< count x 33 probabilities (sigmoid); empty unless asked
};

struct RoiResult {
    cv::Mat heatmap;          ///< CV_32FC1 in [0, 1], the image's size
    cv::Mat sum;              ///< CV_32FC1 accumulated probabilities
    cv::Mat count;            ///< CV_32FC1 patches per pixel
    std::int64_t patches = 0; ///< patches run through the network
    std::int64_t skipped = 0; ///< patches left out for touching a hand region
    double seconds = 0;
};

struct GraspResult {
    int width = 0;
    int height = 0;
    std::vector<float> maps; ///< H x W x 33 float32, row-major (the GAO evaluator's npy)
    std::int64_t patches = 0;
    std::int64_t skipped = 0;
    double seconds = 0;
};

struct AffordanceResult {
    RoiResult roi;
    GraspResult grasp;
    std::vector<float> affordance; ///< H x W x 33: roi · grasp per pixel
};

/// An ACP checkpoint loaded for inference. Images are CV_8UC3 RGB of any size. Every predict
/// call is blocking, reports progress in patches and polls cancellation before every network
/// call (once per batch, or per PredictorOptions::cancelChunk patches); a cancelled call throws
/// core::CanceledError. Patches are cut and normalised on a background thread while the
/// network runs; it stops cutting as soon as it sees the cancellation.
/// Not thread-safe: one predictor per thread (the GUI keeps one on its compute thread).
class AcpPredictor {
public:
    /// Loads an ACP checkpoint (model-only snapshots included). Throws core::FileError (not an
    /// ACP checkpoint, damaged), core::InvalidArgument (device).
    explicit AcpPredictor(const std::filesystem::path& checkpoint,
                          const PredictorOptions& options = {});
    AcpPredictor(AcpPredictor&&) noexcept;
    AcpPredictor& operator=(AcpPredictor&&) noexcept;
    ~AcpPredictor();

    const ModelCheckpointInfo& info() const noexcept;
    ContextLayout layout() const noexcept;
    bool hidesHand() const noexcept;
    /// The grasp head learnt from GUN-71 labels (else its outputs are meaningless).
    bool graspTrained() const noexcept;
    int batchSize() const noexcept;
    /// Patches per network call between cancellation checks (PredictorOptions::cancelChunk,
    /// at most the batch).
    int chunkSize() const noexcept;

    /// The network on the context patches of `squares` (§5.7: Pillow crop, ANTIALIAS to 128,
    /// the block zeroed, normalised); `onBatch` gets the outputs of each network call (at most
    /// chunkSize() patches, in order) on the calling thread.
    void runSquares(const cv::Mat& image, std::span<const core::Box> squares, bool grasp,
                    core::Feedback& feedback,
                    const std::function<void(const PatchOutputs&)>& onBatch);

    /// `inference_ROI.py`: every square of `grid`, skipping those whose context touches a 128
    /// pixel of `handMask` (optional, the image's size), pasted and averaged; with `redRule`
    /// pixels whose red value is 0 become 0.
    RoiResult predictRoi(const cv::Mat& image, const InferenceGrid& grid, const cv::Mat* handMask,
                         bool redRule, core::Feedback& feedback);

    /// `inference_ROIfast.py`: per scale s the image is rescaled by 128 / 2s (Pillow LANCZOS),
    /// padded so that every 128x128 window's hidden block is a square of the image, and
    /// unfolded with strides int((H' - 130) / (rows - 1)) and int((W' - 130) / (columns - 1));
    /// windows touching a hand pixel are dropped; the 64x64 outputs are folded (summed) back,
    /// the padding removed, sums resized bilinearly and counts NEAREST to the image size,
    /// summed over scales, final = Σpred / (Σcount + 1e-8), then 0 where no window reached and
    /// at most 1 (the bilinear sums spill past the NEAREST counts at the covered area's edges).
    RoiResult predictRoiFast(const cv::Mat& image, const InferenceGrid& grid,
                             const cv::Mat* handMask, bool redRule, core::Feedback& feedback);

    /// `inference_YCB.py`: sigmoid(grasp logits) of each square painted uniformly over it and
    /// averaged per class (uncovered pixels 0). Default grid: InferenceGrid::gao().
    GraspResult predictGrasp(const cv::Mat& image, const InferenceGrid& grid,
                             const cv::Mat* handMask, core::Feedback& feedback);

    /// `inference_affordances.py` with one network pass: the ROI map (without the red rule)
    /// and the grasp maps on the same grid, and their product.
    AffordanceResult predictAffordance(const cv::Mat& image, const InferenceGrid& grid,
                                       const cv::Mat* handMask, core::Feedback& feedback);

private:
    AffordanceResult dense(const cv::Mat& image, const InferenceGrid& grid, const cv::Mat* handMask,
                           bool affordance, core::Feedback& feedback);

    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace hp::ml
