// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <torch/torch.h>

namespace hp::ml::detail {

/// Temperature of every NT-Xent loss in the reference (§3.2).
inline constexpr double kNtXentTemperature = 0.1;

/// NT-Xent exactly as the reference implements it (`losses.NTXentLoss`, reference.md §3.2).
/// With R = concat(z_j, z_i) (2N x d, view 2 first) and S[a,b] = R_a·R_b / max(‖R_a‖‖R_b‖,
/// 1e-8), row a's positive is its partner p(a) = a ± N and its 2N-2 negatives are every other
/// b ≠ a; the loss is CrossEntropy(logits = [S_ap, S_neg...] / τ, target 0, sum) / 2N, i.e.
///   L = (1/2N) Σ_a [ log Σ_{b≠a} exp(S_ab/τ) - S_ap/τ ].
/// `zi`, `zj`: N x d (any N >= 1; the mask follows N, so a last partial batch works).
/// Differentiable; returns a 0-d tensor. Throws c10::Error on mismatched shapes.
torch::Tensor ntXentLoss(const torch::Tensor& zi, const torch::Tensor& zj,
                         double temperature = kNtXentTemperature);

/// TCN triplet loss (reference.md §3.7): mean over the batch of
///   max(0, margin + ‖a - p‖² - ‖a - n‖²)  (squared L2, margin 2, no normalisation).
/// `anchor`, `positive`, `negative`: N x d. Returns a 0-d tensor.
torch::Tensor tripletLoss(const torch::Tensor& anchor, const torch::Tensor& positive,
                          const torch::Tensor& negative, double margin = 2.0);

} // namespace hp::ml::detail
