// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hp::core {

namespace {

std::uint8_t channel(double v) noexcept
{
    return std::uint8_t(std::clamp(std::lround(v), 0L, 255L));
}

} // namespace

Color Color::scaled(double factor) const noexcept
{
    return {channel(b * factor), channel(g * factor), channel(r * factor)};
}

Color Color::mixed(Color other, double t) const noexcept
{
    return {channel(b + (other.b - b) * t), channel(g + (other.g - g) * t),
            channel(r + (other.r - r) * t)};
}

std::string_view partName(Part part) noexcept
{
    switch (part) {
    case Part::Body:
        return "body";
    case Part::Interior:
        return "interior";
    case Part::Handle:
        return "handle";
    case Part::Knob:
        return "knob";
    case Part::Lid:
        return "lid";
    case Part::Rim:
        return "rim";
    case Part::Hand:
        return "hand";
    case Part::Arm:
        return "arm";
    }
    return "unknown";
}

Box objectBounds(const Shape& shape)
{
    return shapeBounds(shape,
                       [](const Primitive& p) { return p.part != Part::Arm && !p.detached; });
}

std::string_view roiExtentName(RoiExtent extent) noexcept
{
    return extent == RoiExtent::Objects ? "objects" : "parts";
}

bool isRoiRegion(const Primitive& p, bool portable, RoiExtent extent) noexcept
{
    return p.region || (extent == RoiExtent::Objects && portable);
}

void addRegionParts(const Shape& shape, bool portable, RoiExtent extent,
                    std::vector<std::string>& names)
{
    for (const Primitive& p : shape) {
        const std::string_view name = partName(p.part);
        if (isRoiRegion(p, portable, extent) &&
            std::find(names.begin(), names.end(), name) == names.end())
            names.emplace_back(name);
    }
}

std::vector<Vec2> ellipsePoints(Vec2 center, double rx, double ry, double angle, int segments)
{
    std::vector<Vec2> points;
    points.reserve(std::size_t(segments));
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    for (int i = 0; i < segments; ++i) {
        const double a = 2 * std::numbers::pi * i / segments;
        const double x = rx * std::cos(a);
        const double y = ry * std::sin(a);
        points.push_back({center.x + c * x - s * y, center.y + s * x + c * y});
    }
    return points;
}

std::vector<Vec2> roundedRect(double left, double top, double right, double bottom, double radius)
{
    radius = std::min({radius, (right - left) / 2, (bottom - top) / 2});
    if (radius <= 0)
        return {{left, top}, {right, top}, {right, bottom}, {left, bottom}};
    std::vector<Vec2> points;
    const Vec2 corners[4] = {{right - radius, top + radius},
                             {right - radius, bottom - radius},
                             {left + radius, bottom - radius},
                             {left + radius, top + radius}};
    constexpr int kSteps = 4;
    for (int c = 0; c < 4; ++c) {
        const double start = -std::numbers::pi / 2 + c * std::numbers::pi / 2;
        for (int i = 0; i <= kSteps; ++i) {
            const double a = start + (std::numbers::pi / 2) * i / kSteps;
            points.push_back(
                {corners[c].x + radius * std::cos(a), corners[c].y + radius * std::sin(a)});
        }
    }
    return points;
}

Vec2 Placement::apply(Vec2 p) const noexcept
{
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    return {offset.x + c * p.x - s * p.y, offset.y + s * p.x + c * p.y};
}

void placeShape(const Shape& shape, const Placement& placement, Shape& out)
{
    for (const Primitive& p : shape) {
        Primitive moved = p;
        for (Vec2& v : moved.points)
            v = placement.apply(v);
        out.push_back(std::move(moved));
    }
}

} // namespace hp::core
