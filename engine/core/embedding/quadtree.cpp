// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/embedding/quadtree.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hp::core {
namespace {

/// Deep enough for float coordinates; coincident points stop here in one leaf.
constexpr int kMaxDepth = 48;

} // namespace

QuadTree::QuadTree(std::span<const float> xy)
    : m_points(xy.begin(), xy.end())
{
    if (xy.size() % 2 != 0)
        throw InvalidArgument("points", str(xy.size(), " coordinates are not (x, y) pairs"));
    if (xy.size() / 2 > std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw InvalidArgument("points", str(xy.size() / 2, " points are too many"));
    const auto n = std::int32_t(xy.size() / 2);
    double minX = 0, maxX = 0, minY = 0, maxY = 0;
    for (std::int32_t i = 0; i < n; ++i) {
        const double x = m_points[2 * std::size_t(i)], y = m_points[2 * std::size_t(i) + 1];
        if (!std::isfinite(x) || !std::isfinite(y))
            throw InvalidArgument("points", str("point ", i, " is not finite"));
        minX = i ? std::min(minX, x) : x;
        maxX = i ? std::max(maxX, x) : x;
        minY = i ? std::min(minY, y) : y;
        maxY = i ? std::max(maxY, y) : y;
    }
    m_order.resize(std::size_t(n));
    for (std::int32_t i = 0; i < n; ++i)
        m_order[std::size_t(i)] = i;
    Cell root;
    root.centreX = 0.5 * (minX + maxX);
    root.centreY = 0.5 * (minY + maxY);
    root.half = 0.5 * std::max({maxX - minX, maxY - minY, 1e-12}) * (1 + 1e-9);
    m_cells.reserve(std::size_t(n) * 2 + 1);
    m_cells.push_back(root);
    build(0, 0, n, 0);
}

void QuadTree::build(std::int32_t cell, std::int32_t begin, std::int32_t end, int depth)
{
    double sx = 0, sy = 0;
    for (std::int32_t k = begin; k < end; ++k) {
        sx += m_points[2 * std::size_t(m_order[std::size_t(k)])];
        sy += m_points[2 * std::size_t(m_order[std::size_t(k)]) + 1];
    }
    Cell& c = m_cells[std::size_t(cell)];
    c.count = end - begin;
    c.begin = begin;
    c.end = end;
    if (c.count > 0) {
        c.massX = sx / c.count;
        c.massY = sy / c.count;
    }
    if (c.count <= 1 || depth >= kMaxDepth)
        return;
    const double cx = c.centreX, cy = c.centreY, h = c.half * 0.5;
    // Quadrants in order (x<cx,y<cy), (x>=cx,y<cy), (x<cx,y>=cy), (x>=cx,y>=cy).
    auto* first = m_order.data() + begin;
    auto* last = m_order.data() + end;
    const auto belowY = [&](std::int32_t i) { return m_points[2 * std::size_t(i) + 1] < cy; };
    const auto leftX = [&](std::int32_t i) { return m_points[2 * std::size_t(i)] < cx; };
    auto* midY = std::partition(first, last, belowY);
    auto* midLow = std::partition(first, midY, leftX);
    auto* midHigh = std::partition(midY, last, leftX);
    const std::int32_t bounds[5] = {begin, std::int32_t(midLow - m_order.data()),
                                    std::int32_t(midY - m_order.data()),
                                    std::int32_t(midHigh - m_order.data()), end};
    const auto child = std::int32_t(m_cells.size());
    m_cells[std::size_t(cell)].firstChild = child;
    for (int q = 0; q < 4; ++q) {
        Cell sub;
        sub.centreX = cx + ((q & 1) ? h : -h);
        sub.centreY = cy + ((q & 2) ? h : -h);
        sub.half = h;
        m_cells.push_back(sub);
    }
    for (int q = 0; q < 4; ++q)
        build(child + q, bounds[q], bounds[q + 1], depth + 1);
}

double QuadTree::repulsion(std::int64_t self, double theta, double& fx, double& fy) const
{
    const double x = m_points[2 * std::size_t(self)], y = m_points[2 * std::size_t(self) + 1];
    const double theta2 = theta * theta;
    double sum = 0;
    // Explicit stack: depth-first, at most 3 * kMaxDepth + 4 entries.
    std::int32_t stack[4 * kMaxDepth + 8];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Cell& c = m_cells[std::size_t(stack[--top])];
        if (c.count == 0)
            continue;
        const double dx = x - c.massX, dy = y - c.massY, d2 = dx * dx + dy * dy;
        const double side = 2 * c.half;
        if (c.firstChild < 0) {
            for (std::int32_t k = c.begin; k < c.end; ++k) {
                const std::int32_t j = m_order[std::size_t(k)];
                if (j == self)
                    continue;
                const double ex = x - m_points[2 * std::size_t(j)];
                const double ey = y - m_points[2 * std::size_t(j) + 1];
                const double w = 1 / (1 + ex * ex + ey * ey);
                sum += w;
                fx += w * w * ex;
                fy += w * w * ey;
            }
        } else if (side * side < theta2 * d2) {
            const double w = 1 / (1 + d2);
            sum += c.count * w;
            fx += c.count * w * w * dx;
            fy += c.count * w * w * dy;
        } else {
            for (int q = 0; q < 4; ++q)
                stack[top++] = c.firstChild + q;
        }
    }
    return sum;
}

} // namespace hp::core
