// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/boxsmoothing.h"

#include "core/tracks/medianfilter.h"

#include <algorithm>

namespace hp::core {

std::vector<Box> smoothAndDilate(std::span<const Box> boxes, const Quirks& quirks, int window,
                                 double dilation)
{
    std::vector<double> widths(boxes.size());
    std::vector<double> heights(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        widths[i] = boxes[i].width();
        heights[i] = boxes[i].height();
    }
    const EvenMedian even = quirks.upperMedian ? EvenMedian::Upper : EvenMedian::Mean;
    std::vector<double> mw(boxes.size());
    std::vector<double> mh(boxes.size());
    medianFilterPair(widths, heights, window, even, mw, mh);

    // 228x128 is half of the 456x256 frames the detector ran on.
    const double scale = 1 + dilation;
    std::vector<Box> out(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        const double side = std::max(mw[i] * scale * 228, mh[i] * scale * 128);
        const Vec2 c = boxes[i].center();
        out[i] =
            Box{c.x - side / 456, c.y - side / 256, c.x + side / 456, c.y + side / 256}.clamped(
                0.0, 1.0);
    }
    return out;
}

} // namespace hp::core
