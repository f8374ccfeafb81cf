// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/neighbours/cosineindex.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/neighbours/dotkernel.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>
#include <unordered_set>

namespace hp::core {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kEps = 1e-8;
/// Rows per thread below which splitting the pass costs more than it saves.
constexpr std::int64_t kMinRowsPerThread = 8192;

/// Runs `work(begin, end)` over [0, n) split into contiguous chunks on `threads` threads.
template <typename Work>
void parallelRows(std::int64_t n, int threads, const Work& work)
{
    const std::int64_t parts =
        std::max<std::int64_t>(1, std::min<std::int64_t>(threads, n / kMinRowsPerThread));
    if (parts == 1)
        return work(std::int64_t(0), n);
    std::vector<std::thread> pool;
    const std::int64_t chunk = (n + parts - 1) / parts;
    for (std::int64_t p = 1; p < parts; ++p)
        pool.emplace_back([&, p] { work(p * chunk, std::min(n, (p + 1) * chunk)); });
    work(0, std::min(n, chunk));
    for (auto& t : pool)
        t.join();
}

} // namespace

CosineIndex::CosineIndex(std::span<const float> data, std::int64_t rows, int dim)
    : m_data(data)
    , m_rows(rows)
    , m_dim(dim)
    , m_threads(int(std::max(1u, std::thread::hardware_concurrency())))
{
    if (dim < 1 || rows < 0 || data.size() != std::size_t(rows) * std::size_t(dim))
        throw InvalidArgument("embeddings",
                              str(data.size(), " values are not ", rows, " rows of ", dim));
    m_inverseNorms.resize(std::size_t(rows));
    parallelRows(rows, m_threads, [&](std::int64_t begin, std::int64_t end) {
        const Eigen::Map<const RowMatrix> block(data.data() + begin * dim, end - begin, dim);
        for (std::int64_t r = begin; r < end; ++r) {
            const float norm = block.row(r - begin).norm();
            m_inverseNorms[std::size_t(r)] = norm > 0 ? 1.0f / norm : 0.0f;
        }
    });
}

void CosineIndex::scores(std::span<const float> query, std::span<float> out) const
{
    if (query.size() != std::size_t(m_dim) || out.size() != std::size_t(m_rows))
        throw InvalidArgument("query",
                              str("has ", query.size(), " values, the embeddings ", m_dim));
    const double queryNorm =
        Eigen::Map<const Eigen::VectorXf>(query.data(), m_dim).cast<double>().norm();
    const bool avx2 = m_simd && detail::hasAvx2Fma();
    parallelRows(m_rows, m_threads, [&](std::int64_t begin, std::int64_t end) {
        float* o = out.data() + begin;
        if (avx2) {
            detail::dotRowsAvx2(m_data.data() + begin * m_dim, query.data(), end - begin, m_dim, o);
        } else {
            const Eigen::Map<const RowMatrix> block(m_data.data() + begin * m_dim, end - begin,
                                                    m_dim);
            Eigen::Map<Eigen::VectorXf>(o, end - begin).noalias() =
                block * Eigen::Map<const Eigen::VectorXf>(query.data(), m_dim);
        }
        // x·q / max(‖x‖‖q‖, eps): with the stored 1/‖x‖ this is a multiply unless the floor
        // applies (a zero or tiny vector).
        for (std::int64_t r = begin; r < end; ++r) {
            const float inv = m_inverseNorms[std::size_t(r)];
            const double denom = inv > 0 ? queryNorm / inv : 0.0;
            o[r - begin] = denom > kEps ? float(o[r - begin] / denom) : float(o[r - begin] / kEps);
        }
    });
}

std::vector<NeighbourHit> CosineIndex::search(std::span<const float> query,
                                              const NeighbourQuery& options) const
{
    if (!options.groups.empty() && options.groups.size() != std::size_t(m_rows))
        throw InvalidArgument("groups",
                              str(options.groups.size(), " groups for ", m_rows, " rows"));
    if (options.k < 1 || m_rows == 0)
        return {};
    std::vector<float> all(static_cast<std::size_t>(m_rows));
    scores(query, all);
    const bool grouped = !options.groups.empty();
    auto allowed = [&](std::int64_t r) {
        return r != options.excludeRow && !(grouped && options.excludeGroup >= 0 &&
                                            options.groups[std::size_t(r)] == options.excludeGroup);
    };
    // The best `take` allowed rows (per-thread heaps, merged), then the group rule on them in
    // score order. The rule only ever skips rows, so when `take` rows do not yield k results
    // a larger `take` is tried on the same scores.
    std::int64_t take = std::max(64, options.k * 8);
    for (;;) {
        std::vector<NeighbourHit> merged;
        std::int64_t allowedRows = 0;
        std::mutex mutex;
        parallelRows(m_rows, m_threads, [&](std::int64_t begin, std::int64_t end) {
            std::vector<NeighbourHit> heap; // front: the worst kept (comparator `ranksBefore`)
            std::int64_t count = 0;
            for (std::int64_t r = begin; r < end; ++r) {
                if (!allowed(r))
                    continue;
                ++count;
                const NeighbourHit hit{r, all[std::size_t(r)]};
                if (std::int64_t(heap.size()) < take) {
                    heap.push_back(hit);
                    std::push_heap(heap.begin(), heap.end(), ranksBefore);
                } else if (ranksBefore(hit, heap.front())) {
                    std::pop_heap(heap.begin(), heap.end(), ranksBefore);
                    heap.back() = hit;
                    std::push_heap(heap.begin(), heap.end(), ranksBefore);
                }
            }
            std::lock_guard lock(mutex);
            allowedRows += count;
            merged.insert(merged.end(), heap.begin(), heap.end());
        });
        std::sort(merged.begin(), merged.end(), ranksBefore);
        const bool complete = allowedRows <= take; // nothing was left out
        if (std::int64_t(merged.size()) > take)
            merged.resize(std::size_t(take));
        std::vector<NeighbourHit> result;
        std::unordered_set<std::int32_t> usedGroups;
        for (const NeighbourHit& hit : merged) {
            if (int(result.size()) >= options.k)
                break;
            if (grouped && options.onePerGroup &&
                !usedGroups.insert(options.groups[std::size_t(hit.row)]).second)
                continue;
            result.push_back(hit);
        }
        if (int(result.size()) >= options.k || complete || take >= m_rows)
            return result;
        take *= 4;
    }
}

} // namespace hp::core
