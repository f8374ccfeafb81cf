// SPDX-License-Identifier: GPL-3.0-or-later
// Principal component analysis of embedding rows: the always-available 2-D map of the
// embedding view and the reduction t-SNE runs on.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hp::core {

class Feedback;

/// The leading principal axes of a point set and the points projected onto them.
struct PcaResult {
    int components = 0;
    int dim = 0;
    std::vector<float> mean;      ///< dim values
    std::vector<float> axes;      ///< components x dim, row-major, unit length, orthogonal
    std::vector<double> variance; ///< variance along each axis (sample, n - 1), descending
    double totalVariance = 0;     ///< sum of the per-column sample variances
    std::vector<float> projected; ///< rows x components, row-major: (x - mean) · axis
};

/// PCA of `rows` x `dim` row-major float32 values (borrowed for the call) onto the
/// `components` leading axes. Each axis's sign is fixed so that its largest-magnitude
/// coefficient is positive, so results are reproducible.
///
/// Method: for dim <= 512 the exact eigen-decomposition of the covariance (accumulated in
/// double); above, seeded subspace iteration on the covariance (applied as Xᵀ(Xv), never
/// formed) with 10 extra vectors and Rayleigh-Ritz, accurate to far below display precision.
/// Memory: O(dim² ) for the exact path, O(rows · (components + 10)) for the iterative one;
/// the input is never copied.
///
/// Throws InvalidArgument when the sizes disagree, rows < 2, components is outside
/// [1, min(rows, dim)], or a value is not finite (naming its row and column); CanceledError
/// when `feedback` is cancelled (polled per block of rows). Thread-safe (no shared state);
/// uses up to `threads` threads (0: the hardware's).
PcaResult computePca(std::span<const float> data, std::int64_t rows, int dim, int components,
                     Feedback& feedback, int threads = 0);

} // namespace hp::core
