// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hp::core {

/// One non-zero entry of a cost matrix whose other entries are 0.
struct CostEdge {
    int row = 0;
    int col = 0;
    double cost = 0; ///< < 0
};

/// The non-zero pairs every optimal assignment of a sparse cost matrix uses, without solving
/// the dense matrix: the tracker's fast path (reference §2.1) for frames where tracks and
/// objects overlap in small clusters.
///
/// For an R x C matrix that is 0 except for negative `edges`, an assignment's cost is the sum
/// of the edges it uses, and every matching of edges extends to a full assignment (the other
/// pairs cost 0). So the edges an optimal assignment uses form a minimum-cost matching of the
/// edge graph, which splits into the graph's connected components. When each component has
/// one matching cheaper than all others by more than kMargin, every optimal assignment, and
/// so AssignmentSolver's whatever its tie-breaking, uses exactly those edges. The margin is far
/// above the solver's rounding (costs in [-1, 0), sizes of tens), so its float result agrees.
///
/// Components are found with column bit masks and solved by enumerating their matchings; a
/// star (one row, or rows sharing their only column: a lone edge, a track over two objects,
/// an object under two tracks) directly, as its matchings are the empty one and each edge.
/// More than 64 columns, another component with more than kMaxMatchings matchings, or a tie
/// within the margin make solve() return false, and the caller solves the dense matrix. Keeps its
/// buffers between calls (no allocation once they have grown); not thread-safe.
class SparseAssignment {
public:
    static constexpr double kMargin = 1e-9;
    static constexpr int kMaxMatchings = 256;

    /// Sets `colOfRow[r]` (size rows) to the column of row r's edge in every optimal
    /// assignment, or -1 when it uses none of row r's edges. `edges` must be sorted by row,
    /// with rows in [0, rows), cols in [0, cols), at most one per pair and costs < 0. Returns
    /// false, `colOfRow` unspecified, when a component is too large or has no clear optimum.
    bool solve(std::span<const CostEdge> edges, int rows, int cols, std::span<int> colOfRow);

private:
    void enumerate(std::size_t position, double cost, std::uint64_t usedCols);

    std::vector<int> m_rowBegin;          ///< first edge of each row (size R + 1)
    std::vector<std::uint64_t> m_rowCols; ///< per row: the columns of its edges
    std::vector<char> m_rowDone;          ///< rows already in a component
    std::vector<int> m_component;         ///< the rows of the component being solved
    std::vector<int> m_choice;            ///< per position of the component: edge or -1
    std::vector<int> m_bestChoice;        ///< the cheapest matching so far
    std::span<const CostEdge> m_edges;
    double m_best = 0;
    double m_second = 0;
    int m_leaves = 0;
};

} // namespace hp::core
