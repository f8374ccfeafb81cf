// SPDX-License-Identifier: GPL-3.0-or-later
// Exact cosine nearest neighbours over embedding rows (reference.md §8), with the diversity
// rules of the visualisation: at most one result per video, the query's video excluded.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hp::core {

struct NeighbourHit {
    std::int64_t row = 0;
    float score = 0; ///< cosine similarity in [-1, 1]

    friend bool operator==(const NeighbourHit&, const NeighbourHit&) = default;
};

/// The order results are returned in: higher score first, ties by the lower row, so every
/// index gives the same list for the same scores.
inline bool ranksBefore(const NeighbourHit& a, const NeighbourHit& b) noexcept
{
    return a.score > b.score || (a.score == b.score && a.row < b.row);
}

struct NeighbourQuery {
    int k = 10;
    /// Group (video) of every row, for the two rules below; empty when they are not used.
    std::span<const std::int32_t> groups;
    /// At most one result per group: the best-scoring row of each (§8 "one per video").
    bool onePerGroup = false;
    /// Rows of this group are never returned (the query's own video); -1: none.
    std::int32_t excludeGroup = -1;
    /// This row is never returned (the query itself when it is in the database); -1: none.
    std::int64_t excludeRow = -1;
};

/// Exact cosine top-k over `rows` x `dim` row-major float32 vectors, which it borrows (the
/// caller keeps them alive and unchanged). Scores are x·q / max(‖x‖‖q‖, 1e-8), as torch's
/// CosineSimilarity; results are sorted by score, descending, ties by ascending row.
/// Row norms are computed once (Eigen); a query is one pass over the data on all cores with
/// an AVX2/FMA kernel when the CPU has one (Eigen's vectorised dot products otherwise).
///
/// Thread-safe for concurrent queries after construction.
class CosineIndex {
public:
    /// Throws InvalidArgument when data.size() != rows * dim or dim < 1.
    CosineIndex(std::span<const float> data, std::int64_t rows, int dim);

    std::int64_t size() const noexcept { return m_rows; }
    int dim() const noexcept { return m_dim; }
    std::span<const float> row(std::int64_t index) const noexcept
    {
        return m_data.subspan(std::size_t(index) * m_dim, std::size_t(m_dim));
    }

    /// Cosine score of `query` (dim values) against every row, into `out` (size() values).
    void scores(std::span<const float> query, std::span<float> out) const;

    /// The best `query.k` rows under the rules of `query`. Throws InvalidArgument when the
    /// query has the wrong length or `groups` is neither empty nor one per row.
    std::vector<NeighbourHit> search(std::span<const float> query,
                                     const NeighbourQuery& options) const;

    /// Worker threads used per query (default: the hardware's).
    void setThreads(int threads) noexcept { m_threads = threads < 1 ? 1 : threads; }
    /// Use the AVX2 kernel when the CPU has it (default); false forces the Eigen path.
    void setSimd(bool enabled) noexcept { m_simd = enabled; }

private:
    std::span<const float> m_data;
    std::int64_t m_rows;
    int m_dim;
    std::vector<float> m_inverseNorms; ///< 1/‖x‖ per row, 0 for a zero row
    int m_threads;
    bool m_simd = true;
};

} // namespace hp::core
