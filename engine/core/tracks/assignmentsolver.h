// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <span>
#include <vector>

namespace hp::core {

/// Minimum-cost rectangular linear assignment (the problem of scipy's
/// `linear_sum_assignment`): given an R x C cost matrix, choose min(R, C) (row, column) pairs,
/// no row or column twice, minimising the summed cost.
///
/// Shortest augmenting paths with dual potentials (Jonker-Volgenant style; Crouse 2016),
/// O(min(R,C)^2 * max(R,C)). A wide matrix is solved row by row; a tall one is solved on its
/// transpose. Where several assignments are optimal it breaks ties the way scipy 1.6 does
/// (columns are scanned from the highest index down and an unassigned column is preferred
/// among equally short paths), so the reference tracker's choices are reproduced; tests check
/// this against scipy and optimality against brute force.
///
/// The object keeps its work buffers between calls (the tracker solves one small problem per
/// frame). Not thread-safe; use one solver per thread.
class AssignmentSolver {
public:
    /// Solves `cost` (row-major, `rows * cols` finite values) and returns, for each row, its
    /// column or -1 when the row is unassigned (only when rows > cols). The span stays valid
    /// until the next call. Throws InvalidArgument when the size disagrees or a cost is not
    /// finite. Empty matrices give all -1.
    std::span<const int> solve(std::span<const double> cost, int rows, int cols);

private:
    void solveWide(const double* cost, int n, int m);

    std::vector<double> m_transposed;
    std::vector<double> m_rowPotential;
    std::vector<double> m_colPotential;
    std::vector<double> m_pathCost;
    std::vector<int> m_pathRow;
    std::vector<int> m_colOfRow;
    std::vector<int> m_rowOfCol;
    std::vector<int> m_openCols;
    std::vector<char> m_rowSeen;
    std::vector<char> m_colSeen;
    std::vector<int> m_result;
};

} // namespace hp::core
