// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/roi/roiregion.h"

#include <optional>
#include <span>

namespace hp::core {

/// A vertex of one of a frame's regions.
struct RoiVertexHit {
    std::size_t region = 0; ///< index into the regions searched
    std::size_t vertex = 0;
    double distance = 0; ///< in pixels
};

/// A point on an edge of a region: the edge from vertex `edge` to the next one.
struct RoiEdgeHit {
    std::size_t region = 0;
    std::size_t edge = 0;
    Vec2 point; ///< the closest point on the edge
    double distance = 0;
};

/// Whether a region's outline closes (polygons and hand regions) or is a line.
bool isClosedShape(RoiShape shape) noexcept;

/// The vertex nearest to `p` within `radius` (pixels) among `regions`, the later region
/// winning a tie (it is drawn on top); nullopt when none is that close.
std::optional<RoiVertexHit> nearestVertex(std::span<const RoiRegion> regions, Vec2 p,
                                          double radius);

/// The edge point nearest to `p` within `radius` among `regions` (closing edges included for
/// closed shapes); nullopt when none.
std::optional<RoiEdgeHit> nearestEdge(std::span<const RoiRegion> regions, Vec2 p, double radius);

/// The topmost region that covers `p` (inside a closed outline, or within width/2 of a line),
/// as an index into `regions`; nullopt when none.
std::optional<std::size_t> regionAt(std::span<const RoiRegion> regions, Vec2 p);

/// `p` moved onto the nearest vertex of `regions` within `radius`, or `p` itself: drawing
/// snaps to existing vertices so shared borders have no gaps. `skip` (when set) is a region
/// whose vertices do not attract (the one being edited).
Vec2 snapToVertex(std::span<const RoiRegion> regions, Vec2 p, double radius,
                  std::optional<std::size_t> skip = std::nullopt);

/// `region` with a new vertex `p` inserted after vertex `edge` (on the edge to the next).
RoiRegion insertVertex(RoiRegion region, std::size_t edge, Vec2 p);

/// `region` without vertex `vertex`; nullopt when the shape would have too few points left
/// (then the region as a whole is to be deleted).
std::optional<RoiRegion> removeVertex(RoiRegion region, std::size_t vertex);

/// Distance from `p` to the segment a-b, in pixels.
double distanceToSegment(Vec2 p, Vec2 a, Vec2 b) noexcept;

} // namespace hp::core
