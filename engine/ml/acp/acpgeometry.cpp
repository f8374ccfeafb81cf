// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/acpgeometry.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "ml/states/samplerng.h"

#include <algorithm>

namespace hp::ml {

std::string_view contextLayoutName(ContextLayout layout) noexcept
{
    return layout == ContextLayout::Centre ? "centre" : "bottom-centre";
}

ContextLayout parseContextLayout(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    if (t == "bottom-centre" || t == "bottom-center" || t == "bottom")
        return ContextLayout::BottomCentre;
    if (t == "centre" || t == "center" || t == "symmetric")
        return ContextLayout::Centre;
    throw core::InvalidArgument(std::string(what),
                                core::str("unknown context layout '", core::printable(text),
                                          "' (bottom-centre or centre)"));
}

MaskBlock maskBlock(ContextLayout layout) noexcept
{
    constexpr int s = kAcpInputSize / 2;
    return layout == ContextLayout::Centre ? MaskBlock{s / 2, s / 2, s} : MaskBlock{s, s / 2, s};
}

core::Box contextBox(const core::Box& square, ContextLayout layout) noexcept
{
    const double s = square.width();
    const core::Vec2 c = square.center();
    const double shift = layout == ContextLayout::Centre ? s / 2 : 0;
    return {c.x - s, c.y - 1.5 * s + shift, c.x + s, c.y + 0.5 * s + shift};
}

core::Box scaleBox(const core::Box& box, double factor) noexcept
{
    return box.scaledAboutCenter(factor);
}

core::Box expandToSquare(const core::Box& box, int width, int height) noexcept
{
    core::Box out = box;
    const double w = box.width();
    const double h = box.height();
    if (w < h) {
        const double m = (h - w) / 2;
        if (box.left - m < 0)
            out.right += 2 * m;
        else if (box.right + m > width)
            out.left -= 2 * m;
        else {
            out.left -= m;
            out.right += m;
        }
    } else if (h < w) {
        const double m = (w - h) / 2;
        if (box.top - m < 0)
            out.bottom += 2 * m;
        else if (box.bottom + m > height)
            out.top -= 2 * m;
        else {
            out.top -= m;
            out.bottom += m;
        }
    }
    return out;
}

core::Box sampleSquareInside(const core::Box& region, double minW, double minH, double maxW,
                             double maxH, SampleRng& rng)
{
    maxH = std::min(region.height(), maxH);
    maxW = std::min(region.width(), maxW);
    const double hi = std::min(maxH, maxW);
    const double w0 = rng.uniform(minW, hi);
    const double h0 = rng.uniform(minH, hi);
    const double side = std::max(w0, h0);
    const double left = rng.uniform(region.left, region.right - side);
    const double top = rng.uniform(region.top, region.bottom - side);
    return {left, top, left + side, top + side};
}

std::vector<int> linspaceInts(double start, double stop, int count)
{
    std::vector<int> out;
    if (count < 1)
        return out;
    out.reserve(std::size_t(count));
    if (count == 1) {
        out.push_back(int(start));
        return out;
    }
    const double step = (stop - start) / double(count - 1);
    for (int i = 0; i + 1 < count; ++i)
        out.push_back(int(double(i) * step + start));
    out.push_back(int(stop));
    return out;
}

std::vector<core::Box> gridSquares(int width, int height, double side, int columns, int rows)
{
    std::vector<core::Box> out;
    if (side <= 0 || side > width || side > height)
        return out;
    const std::vector<int> xs = linspaceInts(0, width - side, columns);
    const std::vector<int> ys = linspaceInts(0, height - side, rows);
    out.reserve(xs.size() * ys.size());
    for (const int y : ys)
        for (const int x : xs)
            out.push_back({double(x), double(y), x + side, y + side});
    return out;
}

} // namespace hp::ml
