// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/assignmentsolver.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <cmath>
#include <limits>
#include <utility>

namespace hp::core {

std::span<const int> AssignmentSolver::solve(std::span<const double> cost, int rows, int cols)
{
    if (rows < 0 || cols < 0 || cost.size() != std::size_t(rows) * std::size_t(cols))
        throw InvalidArgument(
            "cost", str("has ", cost.size(), " values for a ", rows, " x ", cols, " matrix"));
    for (const double c : cost)
        if (!std::isfinite(c))
            throw InvalidArgument("cost", "holds a value that is not finite");
    m_result.assign(std::size_t(rows), -1);
    if (rows == 0 || cols == 0)
        return m_result;

    if (rows <= cols) {
        solveWide(cost.data(), rows, cols);
        for (int r = 0; r < rows; ++r)
            m_result[r] = m_colOfRow[r];
        return m_result;
    }
    // Tall: assign every column of the transpose, then read the pairs back per row.
    m_transposed.resize(cost.size());
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
            m_transposed[std::size_t(c) * rows + r] = cost[std::size_t(r) * cols + c];
    solveWide(m_transposed.data(), cols, rows);
    for (int c = 0; c < cols; ++c)
        m_result[m_colOfRow[c]] = c;
    return m_result;
}

// n <= m. Adds one row at a time along a shortest augmenting path (Dijkstra on reduced costs
// c[i][j] - u[i] - v[j] >= 0), then updates the potentials so reduced costs stay non-negative
// and zero on the matching.
void AssignmentSolver::solveWide(const double* cost, int n, int m)
{
    constexpr double kInf = std::numeric_limits<double>::infinity();
    m_rowPotential.assign(n, 0.0);
    m_colPotential.assign(m, 0.0);
    m_colOfRow.assign(n, -1);
    m_rowOfCol.assign(m, -1);
    m_pathCost.resize(m);
    m_pathRow.resize(m);
    m_openCols.resize(m);
    m_rowSeen.resize(n);
    m_colSeen.resize(m);
    double* u = m_rowPotential.data();
    double* v = m_colPotential.data();

    for (int start = 0; start < n; ++start) {
        std::fill(m_pathCost.begin(), m_pathCost.end(), kInf);
        std::fill(m_rowSeen.begin(), m_rowSeen.end(), 0);
        std::fill(m_colSeen.begin(), m_colSeen.end(), 0);
        // Open columns in descending order: with equal costs everywhere this yields the
        // identity assignment, as scipy does.
        int open = m;
        for (int k = 0; k < m; ++k)
            m_openCols[k] = m - 1 - k;

        int row = start;
        int sink = -1;
        double reached = 0; // length of the shortest path found so far
        while (sink < 0) {
            m_rowSeen[row] = 1;
            const double* c = cost + std::size_t(row) * m;
            double lowest = kInf;
            int lowestAt = -1;
            for (int k = 0; k < open; ++k) {
                const int j = m_openCols[k];
                const double d = reached + c[j] - u[row] - v[j];
                if (d < m_pathCost[j]) {
                    m_pathCost[j] = d;
                    m_pathRow[j] = row;
                }
                // Among equally short paths, one that ends on a free column finishes now.
                if (m_pathCost[j] < lowest || (m_pathCost[j] == lowest && m_rowOfCol[j] < 0)) {
                    lowest = m_pathCost[j];
                    lowestAt = k;
                }
            }
            // Finite costs always leave a reachable column (n <= m).
            const int j = m_openCols[lowestAt];
            m_openCols[lowestAt] = m_openCols[--open];
            m_colSeen[j] = 1;
            reached = lowest;
            if (m_rowOfCol[j] < 0)
                sink = j;
            else
                row = m_rowOfCol[j];
        }

        u[start] += reached;
        for (int i = 0; i < n; ++i)
            if (m_rowSeen[i] && i != start)
                u[i] += reached - m_pathCost[m_colOfRow[i]];
        for (int j = 0; j < m; ++j)
            if (m_colSeen[j])
                v[j] -= reached - m_pathCost[j];

        // Flip the path: every column on it takes the row that reached it.
        for (int j = sink;;) {
            const int i = m_pathRow[j];
            m_rowOfCol[j] = i;
            std::swap(m_colOfRow[i], j);
            if (i == start)
                break;
        }
    }
}

} // namespace hp::core
