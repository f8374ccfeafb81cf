// SPDX-License-Identifier: GPL-3.0-or-later
// Barnes-Hut quadtree over 2-D points: the O(n log n) repulsive forces of t-SNE
// (van der Maaten 2014, "Accelerating t-SNE using tree-based algorithms").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace hp::core {

/// A quadtree of n points given as interleaved (x, y) pairs, which it copies. Each cell keeps
/// its point count and centre of mass. Coincident points share a leaf (depth is bounded), so
/// any input builds in O(n log n) time and O(n) memory. Immutable after construction and safe
/// to query from several threads.
class QuadTree {
public:
    /// Throws InvalidArgument when xy has an odd length or a coordinate is not finite.
    explicit QuadTree(std::span<const float> xy);

    std::int64_t size() const noexcept { return std::int64_t(m_points.size() / 2); }

    /// The t-SNE repulsion on point `self` of the tree: with w_j = 1 / (1 + |y_self - y_j|²),
    /// adds Σ_{j≠self} w_j² (y_self - y_j) to (fx, fy) and returns Σ_{j≠self} w_j. A cell of
    /// side s at distance d from `self` stands for all its points (at its centre of mass) when
    /// s / d < theta; theta = 0 gives the exact sums.
    double repulsion(std::int64_t self, double theta, double& fx, double& fy) const;

private:
    struct Cell {
        double centreX = 0, centreY = 0, half = 0; ///< square bounds
        double massX = 0, massY = 0;               ///< centre of mass
        std::int32_t count = 0;
        std::int32_t firstChild = -1;    ///< four consecutive cells; -1 for a leaf
        std::int32_t begin = 0, end = 0; ///< the leaf's points in m_order
    };
    void build(std::int32_t cell, std::int32_t begin, std::int32_t end, int depth);

    std::vector<float> m_points;
    std::vector<std::int32_t> m_order;
    std::vector<Cell> m_cells;
};

} // namespace hp::core
