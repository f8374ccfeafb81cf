// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/boxsmoothing.h"

#include "core/tracks/medianfilter.h"

#include <algorithm>

namespace hp::core {
namespace {

/// The square around the raw box's centre with the smoothed width and height `mw`, `mh`.
Box dilatedSquare(const Box& raw, double mw, double mh, double dilation) noexcept
{
    // 228x128 is half of the 456x256 frames the detector ran on.
    const double scale = 1 + dilation;
    const double side = std::max(mw * scale * 228, mh * scale * 128);
    const Vec2 c = raw.center();
    return Box{c.x - side / 456, c.y - side / 256, c.x + side / 456, c.y + side / 256}.clamped(0.0,
                                                                                               1.0);
}

/// The widths and heights of `boxes`.
void sizesOf(std::span<const Box> boxes, std::vector<double>& widths, std::vector<double>& heights)
{
    widths.resize(boxes.size());
    heights.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        widths[i] = boxes[i].width();
        heights[i] = boxes[i].height();
    }
}

EvenMedian evenMedian(const Quirks& quirks) noexcept
{
    return quirks.upperMedian ? EvenMedian::Upper : EvenMedian::Mean;
}

} // namespace

std::vector<Box> smoothAndDilate(std::span<const Box> boxes, const Quirks& quirks, int window,
                                 double dilation)
{
    std::vector<double> widths, heights;
    sizesOf(boxes, widths, heights);
    std::vector<double> mw(boxes.size());
    std::vector<double> mh(boxes.size());
    medianFilterPair(widths, heights, window, evenMedian(quirks), mw, mh);
    std::vector<Box> out(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i)
        out[i] = dilatedSquare(boxes[i], mw[i], mh[i], dilation);
    return out;
}

std::vector<Box> smoothAndDilateAt(std::span<const Box> boxes, std::span<const int> at,
                                   const Quirks& quirks, int window, double dilation)
{
    std::vector<double> widths, heights;
    sizesOf(boxes, widths, heights);
    std::vector<double> mw(at.size());
    std::vector<double> mh(at.size());
    medianFilterPairAt(widths, heights, window, evenMedian(quirks), at, mw, mh);
    std::vector<Box> out(at.size());
    for (std::size_t k = 0; k < at.size(); ++k)
        out[k] = dilatedSquare(boxes[std::size_t(at[k])], mw[k], mh[k], dilation);
    return out;
}

} // namespace hp::core
