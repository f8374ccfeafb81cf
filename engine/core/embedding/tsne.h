// SPDX-License-Identifier: GPL-3.0-or-later
// Barnes-Hut t-SNE: the non-linear 2-D map of the embedding view, for up to ~50k points.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hp::core {

class Feedback;

struct TsneSettings {
    /// Effective number of neighbours per point; lowered to (rows - 1) / 3 for small inputs.
    double perplexity = 30;
    int iterations = 750;
    /// Barnes-Hut accuracy: a cell of side s at distance d is one body when s / d < theta.
    double theta = 0.5;
    double exaggeration = 12;
    int exaggerationIterations = 250;
    /// Gradient step; 0 picks max(rows / exaggeration, 50) (Belkina et al. 2019).
    double learningRate = 0;
    /// Inputs with more columns are first reduced to this many with PCA; 0: never.
    int pcaDimensions = 50;
    /// Worker threads (0: the hardware's). The result does not depend on it.
    int threads = 0;
};

struct TsneResult {
    std::vector<float> xy;   ///< rows x 2, row-major
    double perplexity = 0;   ///< the perplexity used
    double klDivergence = 0; ///< KL(P‖Q) of the final layout (Barnes-Hut estimate of Z)
};

/// t-SNE (van der Maaten & Hinton 2008) with Barnes-Hut gradients (van der Maaten 2014) of
/// `rows` x `dim` row-major float32 values (borrowed for the call).
///
/// P: exact k-nearest neighbours (k = 3 · perplexity, squared Euclidean distance) with
/// Gaussian kernels whose widths are bisected to the perplexity, symmetrised
/// p_ij = (p_j|i + p_i|j) / 2n. Q: Student-t, q_ij = w_ij / Z, w_ij = 1 / (1 + |y_i - y_j|²).
/// Gradient ∂KL/∂y_i = 4 (Σ_j p_ij w_ij (y_i - y_j) - Σ_j w_ij² (y_i - y_j) / Z).
/// Optimiser: momentum 0.5 then 0.8, per-coordinate gains, P exaggerated for the first
/// iterations; initialised with the PCA layout scaled to a standard deviation of 1e-4
/// (deterministic: no random state).
///
/// Cost: O(rows² · dim') for the neighbour search (dim' ≤ pcaDimensions) and
/// O(iterations · rows log rows) for the layout; memory O(rows · perplexity).
/// Progress: stages "PCA", "neighbours" (rows), "affinities", "layout" (iterations);
/// cancellation is polled per block and per iteration.
///
/// Throws InvalidArgument when the sizes disagree, rows < 4, a value is not finite, or a
/// setting is out of range (naming it); CanceledError when cancelled.
TsneResult computeTsne(std::span<const float> data, std::int64_t rows, int dim,
                       const TsneSettings& settings, Feedback& feedback);

} // namespace hp::core
