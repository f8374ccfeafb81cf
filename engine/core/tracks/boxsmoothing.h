// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"
#include "core/tracks/quirks.h"

#include <span>
#include <vector>

namespace hp::core {

/// `filter_and_dilate_track` (reference §2.1, window 10, dilation 0.2) on a sequence of
/// normalised ltrb boxes:
///
///   w' = median_filter(r - l, 10) * 1.2 * 228,  h' = median_filter(b - t, 10) * 1.2 * 128
///   side = max(w', h')          (pixels of a 228x128 half-resolution frame)
///   l, r = cx -/+ side / 456,   t, b = cy -/+ side / 256,   each clipped to [0, 1]
///
/// with (cx, cy) the centre of the raw box. The result is square in 456x256 pixels with side
/// 1.2 * max(median width px, median height px). medianFilter with scipy's windows and reflect
/// borders; Quirks::upperMedian picks the even-window median. Returns one box per input box.
std::vector<Box> smoothAndDilate(std::span<const Box> boxes, const Quirks& quirks, int window = 10,
                                 double dilation = 0.2);

/// smoothAndDilate(boxes, ...)[at[k]] for each k (bit-identical), computed only at those
/// positions (medianFilterPairAt): the miner needs the boxes of the sampled entries only.
/// Returns at.size() boxes. Throws InvalidArgument when a position is outside `boxes`.
std::vector<Box> smoothAndDilateAt(std::span<const Box> boxes, std::span<const int> at,
                                   const Quirks& quirks, int window = 10, double dilation = 0.2);

} // namespace hp::core
