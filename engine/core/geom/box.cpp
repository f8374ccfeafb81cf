// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geom/box.h"

#include <algorithm>
#include <cmath>

namespace hp::core {

double Box::area() const noexcept
{
    return std::max(0.0, width()) * std::max(0.0, height());
}

bool Box::isValid() const noexcept
{
    return std::isfinite(left) && std::isfinite(top) && std::isfinite(right) &&
           std::isfinite(bottom) && left <= right && top <= bottom;
}

Box Box::scaled(double fx, double fy) const noexcept
{
    return {left * fx, top * fy, right * fx, bottom * fy};
}

Box Box::scaledAboutCenter(double factor) const noexcept
{
    const Vec2 c = center();
    const double hw = width() * factor / 2;
    const double hh = height() * factor / 2;
    return {c.x - hw, c.y - hh, c.x + hw, c.y + hh};
}

Box Box::clamped(double lo, double hi) const noexcept
{
    return {std::clamp(left, lo, hi), std::clamp(top, lo, hi), std::clamp(right, lo, hi),
            std::clamp(bottom, lo, hi)};
}

double iou(const Box& a, const Box& b) noexcept
{
    const double iw = std::max(0.0, std::min(a.right, b.right) - std::max(a.left, b.left));
    const double ih = std::max(0.0, std::min(a.bottom, b.bottom) - std::max(a.top, b.top));
    const double inter = iw * ih;
    if (inter <= 0)
        return 0.0;
    const double uni = a.width() * a.height() + b.width() * b.height() - inter;
    return uni > 0 ? inter / uni : 0.0;
}

} // namespace hp::core
