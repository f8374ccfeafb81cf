// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/roi/roiregion.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/epic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hp::core {

std::string_view roiShapeName(RoiShape shape) noexcept
{
    switch (shape) {
    case RoiShape::Polygon:
        return "polygon";
    case RoiShape::Polyline:
        return "polyline";
    case RoiShape::Brush:
        return "brush";
    case RoiShape::Hand:
        return "hand";
    }
    return "polygon";
}

std::optional<RoiShape> parseRoiShape(std::string_view name) noexcept
{
    for (RoiShape s : {RoiShape::Polygon, RoiShape::Polyline, RoiShape::Brush, RoiShape::Hand})
        if (roiShapeName(s) == name)
            return s;
    return std::nullopt;
}

std::string_view roiCategoryName(int category) noexcept
{
    switch (category) {
    case 1:
        return "COCO Objects";
    case 2:
        return "Non-COCO Objects";
    case 3:
        return "COCO Parts";
    case 4:
        return "Non-COCO Parts";
    default:
        return "Uncertain";
    }
}

std::uint32_t roiCategoryColor(int category, bool hand) noexcept
{
    if (hand)
        return 0xffd000;
    switch (category) {
    case 1:
        return 0xff0000;
    case 2:
        return 0x00c000;
    case 3:
        return 0x0060ff;
    case 4:
        return 0xff00ff;
    default:
        return 0x909090;
    }
}

std::optional<RoiFrameName> parseRoiFrameName(std::string_view name)
{
    if (endsWith(name, ".png"))
        name.remove_suffix(4);
    const std::size_t marker = name.find("_frame_");
    if (marker == std::string_view::npos || !parseEpicVideoId(name.substr(0, marker)))
        return std::nullopt;
    const std::string_view digits = name.substr(marker + 7);
    if (digits.empty() || digits.size() > 12 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return std::nullopt;
    return RoiFrameName{std::string(name.substr(0, marker)), parseInt(digits, "frame number")};
}

std::string roiFrameName(std::string_view video, std::int64_t index)
{
    char number[24];
    std::snprintf(number, sizeof number, "%010lld", static_cast<long long>(index + 1));
    return str(video, "_frame_", number);
}

std::size_t minimumPoints(RoiShape shape) noexcept
{
    return shape == RoiShape::Polygon || shape == RoiShape::Hand ? 3 : 1;
}

void validateRoiRegion(const RoiRegion& region, std::string_view what)
{
    const std::string name(what);
    if (region.points.size() < minimumPoints(region.shape))
        throw InvalidArgument(name, str("a ", roiShapeName(region.shape), " needs at least ",
                                        minimumPoints(region.shape), " points, got ",
                                        region.points.size()));
    if (region.points.size() > kRoiMaxPoints)
        throw InvalidArgument(name,
                              str(region.points.size(), " points (at most ", kRoiMaxPoints, ")"));
    for (std::size_t k = 0; k < region.points.size(); ++k) {
        const Vec2& p = region.points[k];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > kRoiMaxCoordinate ||
            std::abs(p.y) > kRoiMaxCoordinate)
            throw InvalidArgument(
                name, str("point ", k, " (", p.x, ", ", p.y, ") is not a finite pixel coordinate"));
    }
    if (region.category < kRoiNoCategory || region.category > kRoiCategoryCount)
        throw InvalidArgument(name, str("category ", region.category, " is not 0..4"));
    if (region.shape == RoiShape::Hand && region.category != kRoiNoCategory)
        throw InvalidArgument(name, "a hand region has no EPIC-ROI category (use 0)");
    if ((region.shape == RoiShape::Polyline || region.shape == RoiShape::Brush) &&
        !(region.width > 0 && region.width <= kRoiMaxWidth))
        throw InvalidArgument(name,
                              str("width ", region.width, " is not in (0, ", kRoiMaxWidth, "]"));
    if (region.erase && region.shape != RoiShape::Brush)
        throw InvalidArgument(name, "only brush strokes can erase");
    if (!region.action.empty() &&
        std::find(kRoiActions.begin(), kRoiActions.end(), region.action) == kRoiActions.end())
        throw InvalidArgument(name, str("unknown action '", printable(region.action),
                                        "' (take, open, close, press, dry, turn, peel)"));
}

Box roiRegionBounds(const RoiRegion& region)
{
    constexpr double inf = std::numeric_limits<double>::infinity();
    Box b{inf, inf, -inf, -inf};
    for (const Vec2& p : region.points) {
        b.left = std::min(b.left, p.x);
        b.top = std::min(b.top, p.y);
        b.right = std::max(b.right, p.x);
        b.bottom = std::max(b.bottom, p.y);
    }
    if (region.points.empty())
        return {};
    if (region.shape == RoiShape::Polyline || region.shape == RoiShape::Brush) {
        const double r = region.width / 2;
        b = {b.left - r, b.top - r, b.right + r, b.bottom + r};
    }
    return b;
}

} // namespace hp::core
