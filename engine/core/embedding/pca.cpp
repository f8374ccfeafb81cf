// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/embedding/pca.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/embedding/parallel.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <random>

namespace hp::core {
namespace {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixD = Eigen::MatrixXd;
constexpr int kExactMaxDim = 512;
constexpr int kOversampling = 10;
constexpr int kSubspaceIterations = 8;
constexpr std::int64_t kBlockRows = 4096;
constexpr std::int64_t kSumGroups = 16;

Eigen::Map<const RowMatrixF> block(std::span<const float> data, std::int64_t begin,
                                   std::int64_t end, int dim)
{
    return {data.data() + begin * dim, end - begin, dim};
}

void checkFinite(std::span<const float> data, int dim)
{
    const auto bad =
        std::find_if(data.begin(), data.end(), [](float v) { return !std::isfinite(v); });
    if (bad != data.end()) {
        const auto at = std::size_t(bad - data.begin());
        throw InvalidArgument("data", str("row ", at / std::size_t(dim), " column ",
                                          at % std::size_t(dim), " is not finite"));
    }
}

/// Sum of fn(rowBlock) over blocks of rows. The blocks are summed in a fixed number of
/// groups, each in order, and the groups in order, so the result does not depend on the
/// thread count and memory stays bounded.
template <typename Fn>
MatrixD sumOverBlocks(std::span<const float> data, std::int64_t rows, int dim, int threads,
                      Feedback& feedback, Eigen::Index outRows, Eigen::Index outCols, Fn fn)
{
    const std::int64_t blocks = (rows + kBlockRows - 1) / kBlockRows;
    const std::int64_t groups = std::min<std::int64_t>(blocks, kSumGroups);
    std::vector<MatrixD> partial(std::size_t(groups), MatrixD::Zero(outRows, outCols));
    detail::parallelFor(groups, threads, 1, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t g = begin; g < end; ++g)
            for (std::int64_t b = g; b < blocks; b += groups) {
                feedback.throwIfCanceled();
                const std::int64_t r0 = b * kBlockRows, r1 = std::min(rows, r0 + kBlockRows);
                partial[std::size_t(g)] += fn(block(data, r0, r1, dim));
            }
    });
    MatrixD sum = MatrixD::Zero(outRows, outCols);
    for (const MatrixD& p : partial)
        sum += p;
    return sum;
}

/// Orders eigenpairs descending and fixes each vector's sign (largest |coefficient| > 0).
void finishAxes(const Eigen::VectorXd& values, const MatrixD& vectors, int components,
                PcaResult& out)
{
    std::vector<Eigen::Index> order(std::size_t(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i)
        order[std::size_t(i)] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return values[a] > values[b]; });
    out.axes.assign(std::size_t(components) * std::size_t(out.dim), 0.0f);
    out.variance.resize(std::size_t(components));
    for (int c = 0; c < components; ++c) {
        Eigen::VectorXd v = vectors.col(order[std::size_t(c)]).normalized();
        Eigen::Index top = 0;
        v.cwiseAbs().maxCoeff(&top);
        if (v[top] < 0)
            v = -v;
        out.variance[std::size_t(c)] = std::max(0.0, values[order[std::size_t(c)]]);
        for (int d = 0; d < out.dim; ++d)
            out.axes[std::size_t(c) * std::size_t(out.dim) + std::size_t(d)] = float(v[d]);
    }
}

} // namespace

PcaResult computePca(std::span<const float> data, std::int64_t rows, int dim, int components,
                     Feedback& feedback, int threads)
{
    if (dim < 1 || rows < 0 || data.size() != std::size_t(rows) * std::size_t(dim))
        throw InvalidArgument("data", str(data.size(), " values are not ", rows, " rows of ", dim));
    if (rows < 2)
        throw InvalidArgument("data", str("PCA needs at least 2 rows, got ", rows));
    if (components < 1 || components > std::min<std::int64_t>(rows, dim))
        throw InvalidArgument("components", str(components, " is outside [1, ",
                                                std::min<std::int64_t>(rows, dim), "]"));
    checkFinite(data, dim);
    threads = detail::embeddingThreads(threads);
    feedback.setStage("PCA");

    PcaResult out;
    out.components = components;
    out.dim = dim;
    const double n = double(rows);
    const Eigen::VectorXd mean =
        sumOverBlocks(data, rows, dim, threads, feedback, dim, 1,
                      [](const auto& x) -> MatrixD {
                          return x.template cast<double>().colwise().sum().transpose();
                      }) /
        n;
    out.mean.resize(std::size_t(dim));
    for (int d = 0; d < dim; ++d)
        out.mean[std::size_t(d)] = float(mean[d]);
    const Eigen::RowVectorXf meanF = mean.transpose().cast<float>();
    // Centred blocks are formed per block only; the input is never copied whole.
    const auto centred = [&](const auto& x) -> RowMatrixF { return x.rowwise() - meanF; };

    const Eigen::VectorXd columnVariance =
        sumOverBlocks(
            data, rows, dim, threads, feedback, dim, 1,
            [&](const auto& x) -> MatrixD {
                return centred(x).template cast<double>().colwise().squaredNorm().transpose();
            }) /
        (n - 1);
    out.totalVariance = columnVariance.sum();

    if (dim <= kExactMaxDim) {
        const MatrixD covariance =
            sumOverBlocks(data, rows, dim, threads, feedback, dim, dim,
                          [&](const auto& x) -> MatrixD {
                              const MatrixD c = centred(x).template cast<double>();
                              MatrixD g = MatrixD::Zero(dim, dim);
                              g.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
                              return g;
                          }) /
            (n - 1);
        // The solver reads the lower triangle, the one rankUpdate filled.
        const Eigen::SelfAdjointEigenSolver<MatrixD> solver(covariance);
        finishAxes(solver.eigenvalues(), solver.eigenvectors(), components, out);
    } else {
        const int width = std::min(dim, components + kOversampling);
        std::mt19937_64 rng(0x5eed);
        std::normal_distribution<double> normal;
        MatrixD basis(dim, width);
        for (Eigen::Index i = 0; i < basis.size(); ++i)
            basis.data()[i] = normal(rng);
        const auto applyCovariance = [&](const MatrixD& v) {
            const Eigen::MatrixXf vf = v.cast<float>();
            return MatrixD(
                sumOverBlocks(data, rows, dim, threads, feedback, dim, width,
                              [&](const auto& x) -> MatrixD {
                                  const RowMatrixF c = centred(x);
                                  return (c.transpose() * (c * vf)).template cast<double>();
                              }) /
                (n - 1));
        };
        for (int it = 0; it < kSubspaceIterations; ++it) {
            feedback.setProgress(it, kSubspaceIterations + 1, "iterations");
            basis = Eigen::HouseholderQR<MatrixD>(applyCovariance(basis)).householderQ() *
                    MatrixD::Identity(dim, width);
        }
        const MatrixD small = basis.transpose() * applyCovariance(basis);
        const Eigen::SelfAdjointEigenSolver<MatrixD> solver(0.5 * (small + small.transpose()));
        finishAxes(solver.eigenvalues(), basis * solver.eigenvectors(), components, out);
    }

    out.projected.resize(std::size_t(rows) * std::size_t(components));
    const Eigen::Map<const RowMatrixF> axes(out.axes.data(), components, dim);
    detail::parallelFor(rows, threads, kBlockRows, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t r0 = begin; r0 < end; r0 += kBlockRows) {
            feedback.throwIfCanceled();
            const std::int64_t r1 = std::min(end, r0 + kBlockRows);
            Eigen::Map<RowMatrixF>(out.projected.data() + r0 * components, r1 - r0, components) =
                centred(block(data, r0, r1, dim)) * axes.transpose();
        }
    });
    feedback.setProgress(1, 1, "iterations");
    return out;
}

} // namespace hp::core
