// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/roi/roiediting.h"

#include <algorithm>
#include <cmath>

namespace hp::core {
namespace {

Vec2 closestOnSegment(Vec2 p, Vec2 a, Vec2 b) noexcept
{
    const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
    if (length2 == 0)
        return a;
    const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length2, 0.0, 1.0);
    return {a.x + t * dx, a.y + t * dy};
}

bool insidePolygon(std::span<const Vec2> points, Vec2 p) noexcept
{
    bool inside = false;
    for (std::size_t i = 0, j = points.size() - 1; i < points.size(); j = i++) {
        const Vec2 a = points[i], b = points[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
            inside = !inside;
    }
    return inside;
}

} // namespace

bool isClosedShape(RoiShape shape) noexcept
{
    return shape == RoiShape::Polygon || shape == RoiShape::Hand;
}

double distanceToSegment(Vec2 p, Vec2 a, Vec2 b) noexcept
{
    const Vec2 c = closestOnSegment(p, a, b);
    return std::hypot(p.x - c.x, p.y - c.y);
}

std::optional<RoiVertexHit> nearestVertex(std::span<const RoiRegion> regions, Vec2 p, double radius)
{
    std::optional<RoiVertexHit> best;
    for (std::size_t r = 0; r < regions.size(); ++r)
        for (std::size_t v = 0; v < regions[r].points.size(); ++v) {
            const Vec2 q = regions[r].points[v];
            const double d = std::hypot(p.x - q.x, p.y - q.y);
            if (d <= radius && (!best || d <= best->distance))
                best = RoiVertexHit{r, v, d};
        }
    return best;
}

std::optional<RoiEdgeHit> nearestEdge(std::span<const RoiRegion> regions, Vec2 p, double radius)
{
    std::optional<RoiEdgeHit> best;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const auto& pts = regions[r].points;
        const std::size_t edges =
            isClosedShape(regions[r].shape) && pts.size() > 2 ? pts.size() : pts.size() - 1;
        for (std::size_t e = 0; pts.size() > 1 && e < edges; ++e) {
            const Vec2 c = closestOnSegment(p, pts[e], pts[(e + 1) % pts.size()]);
            const double d = std::hypot(p.x - c.x, p.y - c.y);
            if (d <= radius && (!best || d <= best->distance))
                best = RoiEdgeHit{r, e, c, d};
        }
    }
    return best;
}

std::optional<std::size_t> regionAt(std::span<const RoiRegion> regions, Vec2 p)
{
    for (std::size_t r = regions.size(); r-- > 0;) {
        const RoiRegion& region = regions[r];
        if (region.points.empty())
            continue;
        if (isClosedShape(region.shape)) {
            if (region.points.size() > 2 && insidePolygon(region.points, p))
                return r;
            continue;
        }
        const auto& pts = region.points;
        for (std::size_t k = 0; k < pts.size(); ++k)
            if (distanceToSegment(p, pts[k], pts[std::min(k + 1, pts.size() - 1)]) <=
                region.width / 2)
                return r;
    }
    return std::nullopt;
}

Vec2 snapToVertex(std::span<const RoiRegion> regions, Vec2 p, double radius,
                  std::optional<std::size_t> skip)
{
    std::optional<RoiVertexHit> best;
    for (std::size_t r = 0; r < regions.size(); ++r) {
        if (skip && *skip == r)
            continue;
        if (const auto hit = nearestVertex(std::span(&regions[r], 1), p, radius);
            hit && (!best || hit->distance < best->distance))
            best = RoiVertexHit{r, hit->vertex, hit->distance};
    }
    return best ? regions[best->region].points[best->vertex] : p;
}

RoiRegion insertVertex(RoiRegion region, std::size_t edge, Vec2 p)
{
    const std::size_t at = std::min(edge + 1, region.points.size());
    region.points.insert(region.points.begin() + std::ptrdiff_t(at), p);
    return region;
}

std::optional<RoiRegion> removeVertex(RoiRegion region, std::size_t vertex)
{
    if (vertex >= region.points.size() || region.points.size() <= minimumPoints(region.shape))
        return std::nullopt;
    region.points.erase(region.points.begin() + std::ptrdiff_t(vertex));
    return region;
}

} // namespace hp::core
