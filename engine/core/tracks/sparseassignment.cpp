// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/sparseassignment.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <numeric>

namespace hp::core {

// Depth-first over the component's rows: each row takes none or one of its edges to a free
// column. Every leaf is a distinct matching.
void SparseAssignment::enumerate(std::size_t position, double cost, std::uint64_t usedCols)
{
    if (position == m_component.size()) {
        ++m_leaves;
        if (cost < m_best) {
            m_second = m_best;
            m_best = cost;
            std::copy(m_choice.begin(), m_choice.begin() + std::ptrdiff_t(position),
                      m_bestChoice.begin());
        } else if (cost < m_second) {
            m_second = cost;
        }
        return;
    }
    const int row = m_component[position];
    m_choice[position] = -1;
    enumerate(position + 1, cost, usedCols);
    for (int e = m_rowBegin[std::size_t(row)];
         e < m_rowBegin[std::size_t(row) + 1] && m_leaves <= kMaxMatchings; ++e) {
        const CostEdge& edge = m_edges[std::size_t(e)];
        const std::uint64_t bit = std::uint64_t(1) << edge.col;
        if (usedCols & bit)
            continue;
        m_choice[position] = e;
        enumerate(position + 1, cost + edge.cost, usedCols | bit);
    }
}

bool SparseAssignment::solve(std::span<const CostEdge> edges, int rows, int cols,
                             std::span<int> colOfRow)
{
    std::fill(colOfRow.begin(), colOfRow.end(), -1);
    if (edges.empty())
        return true;
    if (cols > 64)
        return false;
    // Most frames: no two edges share a row or a column, and each edge stands alone.
    std::uint64_t seenCols = 0;
    bool lone = true;
    for (std::size_t e = 0; e < edges.size() && lone; ++e) {
        const std::uint64_t bit = std::uint64_t(1) << edges[e].col;
        lone = !(seenCols & bit) && (e == 0 || edges[e - 1].row != edges[e].row);
        seenCols |= bit;
    }
    if (lone) {
        for (const CostEdge& e : edges) {
            if (!(-e.cost > kMargin))
                return false;
            colOfRow[std::size_t(e.row)] = e.col;
        }
        return true;
    }
    m_edges = edges;
    m_rowBegin.assign(std::size_t(rows) + 1, 0);
    m_rowCols.assign(std::size_t(rows), 0);
    for (const CostEdge& e : edges) {
        ++m_rowBegin[std::size_t(e.row) + 1];
        m_rowCols[std::size_t(e.row)] |= std::uint64_t(1) << e.col;
    }
    std::partial_sum(m_rowBegin.begin(), m_rowBegin.end(), m_rowBegin.begin());
    m_rowDone.assign(std::size_t(rows), 0);
    m_choice.resize(std::size_t(rows));
    m_bestChoice.resize(std::size_t(rows));

    for (int r = 0; r < rows; ++r) {
        if (m_rowDone[std::size_t(r)] || !m_rowCols[std::size_t(r)])
            continue;
        // Grow the component: rows sharing a column with it join until none does.
        m_component.assign(1, r);
        std::uint64_t componentCols = m_rowCols[std::size_t(r)];
        for (bool grew = true; grew;) {
            grew = false;
            for (int other = r + 1; other < rows; ++other) {
                if (!m_rowDone[std::size_t(other)] &&
                    (m_rowCols[std::size_t(other)] & componentCols)) {
                    m_rowDone[std::size_t(other)] = 1;
                    m_component.push_back(other);
                    componentCols |= m_rowCols[std::size_t(other)];
                    grew = true;
                }
            }
        }
        // A star (one row, or rows whose only column is the same one): its matchings are
        // the empty one and each single edge, so the two cheapest are found in one pass.
        if (m_component.size() == 1 || std::popcount(componentCols) == 1) {
            double best = 0;
            double second = std::numeric_limits<double>::infinity();
            int bestEdge = -1;
            for (const int row : m_component) {
                const int last = m_rowBegin[std::size_t(row) + 1];
                for (int e = m_rowBegin[std::size_t(row)]; e < last; ++e) {
                    const double cost = edges[std::size_t(e)].cost;
                    if (cost < best) {
                        second = best;
                        best = cost;
                        bestEdge = e;
                    } else if (cost < second) {
                        second = cost;
                    }
                }
            }
            if (!(second - best > kMargin))
                return false;
            colOfRow[std::size_t(edges[std::size_t(bestEdge)].row)] =
                edges[std::size_t(bestEdge)].col;
            continue;
        }
        m_best = m_second = std::numeric_limits<double>::infinity();
        m_leaves = 0;
        enumerate(0, 0.0, 0);
        if (m_leaves > kMaxMatchings || !(m_second - m_best > kMargin))
            return false;
        for (std::size_t k = 0; k < m_component.size(); ++k)
            if (m_bestChoice[k] >= 0)
                colOfRow[std::size_t(m_component[k])] = edges[std::size_t(m_bestChoice[k])].col;
    }
    return true;
}

} // namespace hp::core
