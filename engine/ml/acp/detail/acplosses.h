// SPDX-License-Identifier: GPL-3.0-or-later
// The ACP losses (reference §5.3) and the GUN-71 classification loss (§5.5).
#pragma once

#include <torch/torch.h>

namespace hp::ml::detail {

/// Positive weight of the segmentation loss.
inline constexpr double kRoiPositiveWeight = 4.0;
/// Weight of the grasp loss in the total L = L_seg + 0.5·L_grasp.
inline constexpr double kGraspLossWeight = 0.5;
/// Classes labelled 0 per hand sample (the lowest-scoring ones).
inline constexpr int kGraspNegatives = 15;

/// ROI segmentation loss (§5.3): per-pixel BCEWithLogits with pos_weight p = 4,
///   ℓ(x, y) = -[p·y·log σ(x) + (1 - y)·log(1 - σ(x))],
/// averaged over every pixel of every sample. `logits`, `target` (0/1): N x 1 x 64 x 64.
torch::Tensor roiLoss(const torch::Tensor& logits, const torch::Tensor& target,
                      double positiveWeight = kRoiPositiveWeight);

/// Grasp pseudo-labels from GUN-71 (§5.3 steps 1-2): softmax over the first 33 of the 71
/// logits; the top-1 class gets label 1 and the 15 lowest get label 0; `mask` is 1 on those
/// 16 classes and 0 on the other 17. `gun71Logits`: H x 71.
struct GraspTargets {
    torch::Tensor labels; ///< H x 33 float
    torch::Tensor mask;   ///< H x 33 float
    torch::Tensor top1;   ///< H int64
};
GraspTargets graspTargets(const torch::Tensor& gun71Logits);

/// Running class weights of the grasp loss (§5.3 step 3; not in the paper): a counter
/// initialised to ones(33) adds the top-1 counts of every batch before its loss, and
/// w_c = (1/cnt_c) / Σ_k (1/cnt_k) · 33.
class GraspClassWeights {
public:
    GraspClassWeights();
    /// Adds the batch's top-1 classes (int64 tensor of class indices) and returns the weights.
    torch::Tensor update(const torch::Tensor& top1);
    torch::Tensor weights() const;
    /// The counter (33 float64), for checkpoints.
    const torch::Tensor& counts() const noexcept { return m_counts; }
    /// Restores a counter saved from counts(); throws c10::Error on a wrong shape.
    void setCounts(const torch::Tensor& counts);

private:
    torch::Tensor m_counts;
};

/// Grasp loss (§5.3 step 4): mean over the H hand samples of
///   Σ_c mask_c · w_c · BCEWithLogits(logit_c, label_c).
/// `logits`, `labels`, `mask`: H x 33; `weights`: 33. A 0-d zero when H = 0.
torch::Tensor graspLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                        const torch::Tensor& mask, const torch::Tensor& weights);

/// GUN-71 classification weights (§5.5): w_c = (Σn / n_c) · K / Σ_k (Σn / n_k) over the K
/// classes present; classes without samples get 0. `counts`: samples per class.
torch::Tensor inverseFrequencyWeights(const std::vector<std::int64_t>& counts);

} // namespace hp::ml::detail
