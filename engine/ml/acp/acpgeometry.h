// SPDX-License-Identifier: GPL-3.0-or-later
// The geometry of ACP patches (reference §5.1, §5.7, §5.8): squares, their context boxes, the
// masked block of the network input and the inference grids. All boxes are in pixels of the
// image the patch is cut from. Pure; thread-safe.
#pragma once

#include "core/geom/box.h"

#include <string_view>
#include <vector>

namespace hp::ml {

class SampleRng;

/// Side of the network input (the context resized) and of the ROI output.
inline constexpr int kAcpInputSize = 128;
inline constexpr int kAcpOutputSize = 64;

/// Where the predicted square sits in its 2s x 2s context. BottomCentre is the paper's
/// asymmetric context [cx - s, cy - 1.5s, cx + s, cy + 0.5s]; Centre is the "symmetric
/// context" ablation (`mask_location: center`), the same box shifted down by s/2.
enum class ContextLayout { BottomCentre, Centre };

std::string_view contextLayoutName(ContextLayout layout) noexcept; ///< "bottom-centre", "centre"
/// Parses a name of contextLayoutName(); throws core::InvalidArgument naming `what`.
ContextLayout parseContextLayout(std::string_view text, std::string_view what = "context");

/// The block of the 128x128 input that hides the square: rows [top, top + size) x cols
/// [left, left + size). BottomCentre: rows 64..127 x cols 32..95; Centre: rows 32..95 x cols
/// 32..95.
struct MaskBlock {
    int top = 0;
    int left = 0;
    int size = 0;
};
MaskBlock maskBlock(ContextLayout layout) noexcept;

/// The context box of the square `square` (side s = its width): 2s x 2s around it, laid out
/// as `layout` says.
core::Box contextBox(const core::Box& square, ContextLayout layout) noexcept;

/// ACP's `BBox.scale(f)`: width and height times f about the centre.
core::Box scaleBox(const core::Box& box, double factor) noexcept;

/// ACP's `expand_to_square()` in an image of `width` x `height`: the shorter side grows to the
/// longer one by m = (long - short) / 2 on each side, unless that would cross the image border
/// on one side (coordinate < 0 or > the image size); then only the other side grows, by 2m.
/// It does not clip (a box wider than the image stays so).
core::Box expandToSquare(const core::Box& box, int width, int height) noexcept;

/// ACP's `sample_square_bbox(minw, minh, maxw, maxh)` inside `region`:
/// maxh = min(region.h, maxh), maxw = min(region.w, maxw); w ~ U(minw, min(maxh, maxw)),
/// h ~ U(minh, min(maxh, maxw)), then w = h = max(w, h); left ~ U(region.l, region.r - w),
/// top ~ U(region.t, region.b - h). Uniform draws follow NumPy: low + (high - low)·u, so
/// low > high still gives a value between the two.
core::Box sampleSquareInside(const core::Box& region, double minW, double minH, double maxW,
                             double maxH, SampleRng& rng);

/// `[int(v) for v in np.linspace(start, stop, count)]`: count values, the last exactly `stop`,
/// each truncated toward zero. count 1 gives {int(start)}; count < 1 gives none.
std::vector<int> linspaceInts(double start, double stop, int count);

/// The inference grid of one square size (§5.7, §5.8): squares [x, y, x + side, y + side] for
/// x in linspaceInts(0, width - side, columns) and y in linspaceInts(0, height - side, rows),
/// row by row (y outer, x inner). Empty when the image is smaller than the square.
std::vector<core::Box> gridSquares(int width, int height, double side, int columns, int rows);

} // namespace hp::ml
