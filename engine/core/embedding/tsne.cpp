// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/embedding/tsne.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/embedding/parallel.h"
#include "core/embedding/pca.h"
#include "core/embedding/quadtree.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hp::core {
namespace {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Distance-matrix floats held per thread during the neighbour search (64 MiB).
constexpr std::int64_t kDistanceBudget = std::int64_t(16) << 20;
constexpr std::int64_t kMinPointsPerThread = 512;
constexpr int kBisectionSteps = 200;
constexpr double kEntropyTolerance = 1e-5;
constexpr double kInitialStd = 1e-4;
constexpr double kMinGain = 0.01;

/// Sparse symmetric P in compressed rows.
struct Affinities {
    std::vector<std::int64_t> rowStart; ///< rows + 1 offsets
    std::vector<std::int32_t> column;
    std::vector<double> value;
};

void validate(std::span<const float> data, std::int64_t rows, int dim, const TsneSettings& s)
{
    if (dim < 1 || rows < 0 || data.size() != std::size_t(rows) * std::size_t(dim))
        throw InvalidArgument("data", str(data.size(), " values are not ", rows, " rows of ", dim));
    if (rows < 4)
        throw InvalidArgument("data", str("t-SNE needs at least 4 rows, got ", rows));
    if (rows > std::numeric_limits<std::int32_t>::max())
        throw InvalidArgument("data", str(rows, " rows are too many"));
    if (!(s.perplexity >= 1 && s.perplexity <= 1000))
        throw InvalidArgument("perplexity", str(s.perplexity, " is outside [1, 1000]"));
    if (s.iterations < 1 || s.iterations > 100000)
        throw InvalidArgument("iterations", str(s.iterations, " is outside [1, 100000]"));
    if (!(s.theta >= 0 && s.theta <= 2))
        throw InvalidArgument("theta", str(s.theta, " is outside [0, 2]"));
    if (!(s.exaggeration >= 1 && s.exaggeration <= 100))
        throw InvalidArgument("exaggeration", str(s.exaggeration, " is outside [1, 100]"));
    if (s.exaggerationIterations < 0 || s.exaggerationIterations > s.iterations)
        throw InvalidArgument("exaggerationIterations",
                              str(s.exaggerationIterations, " is outside [0, iterations]"));
    if (!(s.learningRate >= 0 && std::isfinite(s.learningRate)))
        throw InvalidArgument("learningRate", str(s.learningRate, " is negative or not finite"));
    if (s.pcaDimensions < 0 || s.threads < 0)
        throw InvalidArgument(s.threads < 0 ? "threads" : "pcaDimensions", "is negative");
}

/// The k nearest rows of every row (squared Euclidean, self excluded), sorted by distance
/// then index: rows x k indices and distances.
void nearestNeighbours(std::span<const float> data, std::int64_t rows, int dim, int k, int threads,
                       Feedback& feedback, std::vector<std::int32_t>& index,
                       std::vector<float>& distance)
{
    feedback.setStage("neighbours");
    const Eigen::Map<const RowMatrixF> x(data.data(), rows, dim);
    const Eigen::VectorXf norms = x.rowwise().squaredNorm();
    index.resize(std::size_t(rows) * std::size_t(k));
    distance.resize(index.size());
    const std::int64_t blockRows = std::clamp<std::int64_t>(kDistanceBudget / rows, 1, 256);
    const std::int64_t step = blockRows * threads;
    for (std::int64_t start = 0; start < rows; start += step) {
        feedback.throwIfCanceled();
        feedback.setProgress(double(start), double(rows), "rows");
        const std::int64_t blocks =
            (std::min(rows, start + step) - start + blockRows - 1) / blockRows;
        detail::parallelFor(blocks, threads, 1, [&](std::int64_t b0, std::int64_t b1) {
            std::vector<std::pair<float, std::int32_t>> row(static_cast<std::size_t>(rows));
            for (std::int64_t b = b0; b < b1; ++b) {
                const std::int64_t r0 = start + b * blockRows;
                const std::int64_t r1 = std::min(rows, r0 + blockRows);
                const RowMatrixF gram = x.middleRows(r0, r1 - r0) * x.transpose();
                for (std::int64_t r = r0; r < r1; ++r) {
                    for (std::int64_t j = 0; j < rows; ++j)
                        row[std::size_t(j)] = {
                            std::max(0.0f, norms[r] + norms[j] - 2 * gram(r - r0, j)),
                            std::int32_t(j)};
                    row[std::size_t(r)].first = std::numeric_limits<float>::infinity();
                    std::nth_element(row.begin(), row.begin() + k, row.end());
                    std::sort(row.begin(), row.begin() + k);
                    for (int c = 0; c < k; ++c) {
                        index[std::size_t(r) * k + c] = row[std::size_t(c)].second;
                        distance[std::size_t(r) * k + c] = row[std::size_t(c)].first;
                    }
                }
            }
        });
    }
    feedback.setProgress(double(rows), double(rows), "rows");
}

/// Conditional p_j|i over the k neighbours, with the Gaussian width bisected so that the
/// entropy is log(perplexity); then symmetrised and normalised to sum 1.
Affinities affinities(const std::vector<std::int32_t>& index, const std::vector<float>& distance,
                      std::int64_t rows, int k, double perplexity, int threads, Feedback& feedback)
{
    feedback.setStage("affinities");
    std::vector<double> conditional(index.size());
    const double target = std::log(perplexity);
    detail::parallelFor(
        rows, threads, kMinPointsPerThread, [&](std::int64_t begin, std::int64_t end) {
            for (std::int64_t i = begin; i < end; ++i) {
                const float* d = distance.data() + i * k;
                double* p = conditional.data() + i * k;
                double beta = 1, lo = 0, hi = std::numeric_limits<double>::infinity();
                for (int step = 0; step < kBisectionSteps; ++step) {
                    double sum = 0, weighted = 0;
                    for (int c = 0; c < k; ++c) {
                        const double shifted = double(d[c]) - d[0];
                        p[c] = std::exp(-beta * shifted);
                        sum += p[c];
                        weighted += p[c] * shifted;
                    }
                    const double entropy = std::log(sum) + beta * weighted / sum;
                    for (int c = 0; c < k; ++c)
                        p[c] /= sum;
                    if (std::abs(entropy - target) < kEntropyTolerance)
                        break;
                    if (entropy > target) {
                        lo = beta;
                        beta = std::isinf(hi) ? beta * 2 : 0.5 * (beta + hi);
                    } else {
                        hi = beta;
                        beta = 0.5 * (beta + lo);
                    }
                }
            }
        });
    feedback.throwIfCanceled();

    // Both directions of every edge, bucketed by row, then merged per row.
    std::vector<std::int64_t> count(std::size_t(rows) + 1, 0);
    for (std::int64_t i = 0; i < rows; ++i)
        for (int c = 0; c < k; ++c) {
            ++count[std::size_t(i) + 1];
            ++count[std::size_t(index[std::size_t(i) * k + c]) + 1];
        }
    std::partial_sum(count.begin(), count.end(), count.begin());
    std::vector<std::pair<std::int32_t, double>> edges(std::size_t(count.back()));
    std::vector<std::int64_t> fill(count.begin(), count.end() - 1);
    for (std::int64_t i = 0; i < rows; ++i)
        for (int c = 0; c < k; ++c) {
            const std::int32_t j = index[std::size_t(i) * k + c];
            const double p = conditional[std::size_t(i) * k + c];
            edges[std::size_t(fill[std::size_t(i)]++)] = {j, p};
            edges[std::size_t(fill[std::size_t(j)]++)] = {std::int32_t(i), p};
        }
    Affinities out;
    out.rowStart.assign(std::size_t(rows) + 1, 0);
    const double scale = 1.0 / (2.0 * double(rows));
    for (std::int64_t i = 0; i < rows; ++i) {
        auto first = edges.begin() + count[std::size_t(i)];
        auto last = edges.begin() + count[std::size_t(i) + 1];
        std::sort(first, last);
        for (auto e = first; e != last; ++e) {
            const bool rowHasEntries =
                out.rowStart[std::size_t(i)] < std::int64_t(out.column.size());
            if (rowHasEntries && out.column.back() == e->first) {
                out.value.back() += e->second * scale;
            } else {
                out.column.push_back(e->first);
                out.value.push_back(e->second * scale);
            }
        }
        out.rowStart[std::size_t(i) + 1] = std::int64_t(out.column.size());
    }
    return out;
}

/// One gradient evaluation: attractive and repulsive parts per point and Z.
struct GradientPass {
    std::vector<double> attract, repel, weightSum;

    explicit GradientPass(std::int64_t rows)
        : attract(2 * std::size_t(rows))
        , repel(2 * std::size_t(rows))
        , weightSum(std::size_t(rows))
    {
    }

    /// Fills the parts for layout `y` and returns Z (summed in point order).
    double run(const std::vector<float>& y, const Affinities& p, double theta, int threads)
    {
        const auto rows = std::int64_t(weightSum.size());
        const QuadTree tree(y);
        detail::parallelFor(
            rows, threads, kMinPointsPerThread, [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t i = begin; i < end; ++i) {
                    double rx = 0, ry = 0;
                    weightSum[std::size_t(i)] = tree.repulsion(i, theta, rx, ry);
                    repel[2 * std::size_t(i)] = rx;
                    repel[2 * std::size_t(i) + 1] = ry;
                    double ax = 0, ay = 0;
                    const double xi = y[2 * std::size_t(i)], yi = y[2 * std::size_t(i) + 1];
                    for (std::int64_t e = p.rowStart[std::size_t(i)];
                         e < p.rowStart[std::size_t(i) + 1]; ++e) {
                        const std::size_t j = std::size_t(p.column[std::size_t(e)]);
                        const double dx = xi - y[2 * j], dy = yi - y[2 * j + 1];
                        const double pw = p.value[std::size_t(e)] / (1 + dx * dx + dy * dy);
                        ax += pw * dx;
                        ay += pw * dy;
                    }
                    attract[2 * std::size_t(i)] = ax;
                    attract[2 * std::size_t(i) + 1] = ay;
                }
            });
        return std::accumulate(weightSum.begin(), weightSum.end(), 0.0);
    }
};

double klDivergence(const std::vector<float>& y, const Affinities& p, double z)
{
    double kl = 0;
    for (std::size_t i = 0; i + 1 < p.rowStart.size(); ++i)
        for (std::int64_t e = p.rowStart[i]; e < p.rowStart[i + 1]; ++e) {
            const std::size_t j = std::size_t(p.column[std::size_t(e)]);
            const double dx = double(y[2 * i]) - y[2 * j], dy = double(y[2 * i + 1]) - y[2 * j + 1];
            const double q = 1 / ((1 + dx * dx + dy * dy) * z);
            const double pij = p.value[std::size_t(e)];
            if (pij > 0)
                kl += pij * std::log(pij / std::max(q, 1e-300));
        }
    return kl;
}

} // namespace

TsneResult computeTsne(std::span<const float> data, std::int64_t rows, int dim,
                       const TsneSettings& settings, Feedback& feedback)
{
    validate(data, rows, dim, settings);
    const int threads = detail::embeddingThreads(settings.threads);
    TsneResult out;
    out.perplexity = std::min(settings.perplexity, double(rows - 1) / 3.0);
    const int k =
        int(std::min<std::int64_t>(rows - 1, std::int64_t(std::ceil(3 * out.perplexity))));

    // Reduce with PCA when asked; the first two components also seed the layout.
    const bool reduce = settings.pcaDimensions > 0 && dim > settings.pcaDimensions;
    const int components =
        reduce ? int(std::min<std::int64_t>(settings.pcaDimensions, rows)) : std::min(2, dim);
    const PcaResult pca = computePca(data, rows, dim, components, feedback, threads);
    const std::span<const float> points = reduce ? std::span<const float>(pca.projected) : data;
    const int pointDim = reduce ? components : dim;

    std::vector<float> y(2 * std::size_t(rows), 0.0f);
    double sq = 0;
    for (std::int64_t i = 0; i < rows; ++i)
        sq += double(pca.projected[std::size_t(i) * components]) *
              pca.projected[std::size_t(i) * components];
    const double scale = sq > 0 ? kInitialStd / std::sqrt(sq / double(rows)) : 0;
    for (std::int64_t i = 0; i < rows; ++i)
        for (int c = 0; c < std::min(2, components); ++c)
            y[2 * std::size_t(i) + c] =
                float(pca.projected[std::size_t(i) * components + c] * scale);

    std::vector<std::int32_t> index;
    std::vector<float> distance;
    nearestNeighbours(points, rows, pointDim, k, threads, feedback, index, distance);
    const Affinities p = affinities(index, distance, rows, k, out.perplexity, threads, feedback);
    index = {};
    distance = {};

    feedback.setStage("layout");
    const double rate = settings.learningRate > 0
                            ? settings.learningRate
                            : std::max(double(rows) / settings.exaggeration, 50.0);
    std::vector<double> update(y.size(), 0.0), gains(y.size(), 1.0);
    GradientPass pass(rows);
    double z = 1;
    for (int it = 0; it < settings.iterations; ++it) {
        feedback.throwIfCanceled();
        feedback.setProgress(it, settings.iterations, "iterations");
        const bool early = it < settings.exaggerationIterations;
        const double exaggeration = early ? settings.exaggeration : 1.0;
        const double momentum = early ? 0.5 : 0.8;
        z = std::max(pass.run(y, p, settings.theta, threads), 1e-300);
        double meanX = 0, meanY = 0;
        for (std::size_t c = 0; c < y.size(); ++c) {
            const double grad = 4 * (exaggeration * pass.attract[c] - pass.repel[c] / z);
            // Gains grow where the gradient keeps its direction against the step, shrink
            // where it flips (Jacobs 1988), as in the reference t-SNE optimiser.
            gains[c] =
                (grad > 0) != (update[c] > 0) ? gains[c] + 0.2 : std::max(kMinGain, gains[c] * 0.8);
            update[c] = momentum * update[c] - rate * gains[c] * grad;
            y[c] = float(y[c] + update[c]);
            (c % 2 ? meanY : meanX) += y[c];
        }
        meanX /= double(rows);
        meanY /= double(rows);
        for (std::size_t c = 0; c < y.size(); ++c)
            y[c] = float(y[c] - (c % 2 ? meanY : meanX));
    }
    z = std::max(pass.run(y, p, settings.theta, threads), 1e-300);
    out.klDivergence = klDivergence(y, p, z);
    out.xy = std::move(y);
    feedback.setProgress(settings.iterations, settings.iterations, "iterations");
    return out;
}

} // namespace hp::core
