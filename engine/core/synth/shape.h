// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// An 8-bit BGR colour (OpenCV channel order).
struct Color {
    std::uint8_t b = 0;
    std::uint8_t g = 0;
    std::uint8_t r = 0;

    /// Each channel times `factor`, clamped to [0,255].
    Color scaled(double factor) const noexcept;
    /// Linear blend: `t` = 0 gives this colour, 1 gives `other`.
    Color mixed(Color other, double t) const noexcept;
};

/// What a drawn piece of the world is. Boxes use everything but arms; the ROI ground truth
/// uses the pieces flagged `region`; masks mark hands and arms 128.
enum class Part : std::uint8_t {
    Body,     ///< the object itself (panels, bodies, blades)
    Interior, ///< inside of an open drawer, cupboard or fridge
    Handle,   ///< handles of drawers, fridges, knives, spoons
    Knob,     ///< cupboard knobs
    Lid,      ///< jar lids and bottle caps
    Rim,      ///< the opening of a jar or bottle without its lid
    Hand,     ///< palm and fingers
    Arm,      ///< wrist, forearm, sleeve
};

/// "body", "handle", ... (the names the ground truth JSON uses).
std::string_view partName(Part part) noexcept;

/// One thing to draw, in world units (1 unit = 1 pixel of the 456x256 detector frame at the
/// nominal camera zoom): a filled polygon, or a polyline of width `thickness`.
struct Primitive {
    std::vector<Vec2> points;
    Color color;
    double thickness = 0; ///< 0: filled polygon; > 0: open polyline this wide (round caps)
    Part part = Part::Body;
    bool region = false;   ///< an interaction region (ROI ground truth)
    bool detached = false; ///< drawn with its object but outside its box (a lid set aside)
};

using Shape = std::vector<Primitive>;

/// The axis-aligned bounds of every point of `shape` (polyline points grown by half their
/// width) whose part passes `include`; an invalid box (left > right) when none does.
template <typename Pred>
Box shapeBounds(const Shape& shape, Pred include);

/// Bounds of the parts that make an object's or hand's box (everything but arms and
/// detached parts).
Box objectBounds(const Shape& shape);

/// How much of an object the ROI ground truth marks (`handprobe synth --roi-regions`).
enum class RoiExtent : std::uint8_t {
    Parts,   ///< the graspable parts: handles, knobs, lids, rims, and whole vegetables
    Objects, ///< as EPIC-ROI's four categories: the whole of a portable object (COCO and
             ///< non-COCO objects), and the handles and knobs of fixtures (their parts)
};

std::string_view roiExtentName(RoiExtent extent) noexcept; ///< "parts", "objects"

/// Whether piece `p` of an object is an interaction region under `extent`; `portable` says
/// the object is carried (a jar, a knife) rather than a fixture (a drawer, a fridge).
bool isRoiRegion(const Primitive& p, bool portable, RoiExtent extent) noexcept;

/// Appends to `names` the part names ("handle", "lid", ...) of the regions of `shape` (an
/// object, portable or not, under `extent`) not already in it, in drawing order.
void addRegionParts(const Shape& shape, bool portable, RoiExtent extent,
                    std::vector<std::string>& names);

/// Points of an ellipse (centre, radii, rotation in radians), `segments` of them.
std::vector<Vec2> ellipsePoints(Vec2 center, double rx, double ry, double angle = 0,
                                int segments = 28);
/// Points of an axis-aligned rectangle with corners rounded by `radius` (4 points when 0).
std::vector<Vec2> roundedRect(double left, double top, double right, double bottom,
                              double radius = 0);

/// A rigid 2-D transform: rotate by `angle` (radians) about the origin, then move by `offset`.
struct Placement {
    Vec2 offset;
    double angle = 0;

    Vec2 apply(Vec2 p) const noexcept;
};

/// Applies `placement` to every point of `shape`, appending the result to `out`.
void placeShape(const Shape& shape, const Placement& placement, Shape& out);

template <typename Pred>
Box shapeBounds(const Shape& shape, Pred include)
{
    Box b{1e300, 1e300, -1e300, -1e300};
    for (const Primitive& p : shape) {
        if (!include(p))
            continue;
        const double grow = p.thickness / 2;
        for (const Vec2& v : p.points) {
            b.left = v.x - grow < b.left ? v.x - grow : b.left;
            b.top = v.y - grow < b.top ? v.y - grow : b.top;
            b.right = v.x + grow > b.right ? v.x + grow : b.right;
            b.bottom = v.y + grow > b.bottom ? v.y + grow : b.bottom;
        }
    }
    return b;
}

} // namespace hp::core
