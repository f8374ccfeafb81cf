// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/heatmaps/colormap.h"

#include <QImage>

namespace hp::ui {

struct HeatmapImage;

/// How a heatmap is drawn over a frame.
struct OverlayStyle {
    Colormap colormap = Colormap::Viridis;
    double opacity = 0.6;   ///< alpha of drawn pixels, [0, 1]
    double threshold = 0.0; ///< values below it (after normalising) are not drawn
    double minimum = 0.0;   ///< value mapped to the first colour
    double maximum = 1.0;   ///< value mapped to the last colour
};

/// The heatmap as an image of its own size: each pixel's value is normalised to
/// t = (v - minimum) / (maximum - minimum) (clamped to [0, 1]), coloured with the style's
/// map and given alpha = opacity, except pixels with t < threshold or a NaN value, which are
/// fully transparent. Format ARGB32_Premultiplied. An empty heatmap gives a null QImage; a
/// degenerate range (maximum <= minimum) maps every value >= minimum to t = 1.
/// Pure function, thread-safe (it may run in a job).
QImage renderHeatmap(const HeatmapImage& heat, const OverlayStyle& style);

/// `heat` shrunk (area average, NaN where any source pixel is NaN) so that neither side
/// exceeds `maxSide`; unchanged when it fits. What the canvas colour-maps: the screen never
/// shows more pixels than this, and a 1080p map renders in a fraction of the time. Thread-safe.
HeatmapImage shrinkHeatmap(const HeatmapImage& heat, int maxSide);

/// Smallest and largest finite value (0, 1 when there is none).
std::pair<double, double> heatmapRange(const HeatmapImage& heat);

/// Which values the first and last colours stand for.
enum class Stretch {
    Fixed,      ///< [0, 1], the probabilities as they are
    MinMax,     ///< the smallest and largest finite value of the map
    Percentiles ///< its 2nd and 98th percentile (a few outliers do not flatten the rest)
};

/// The value range `stretch` maps to the colour map for `heat`: Fixed [0, 1]; MinMax
/// heatmapRange(); Percentiles the finite values at sorted ranks round(0.02 (n - 1)) and
/// round(0.98 (n - 1)) (O(n), a copy of the finite values). [0, 1] for an empty or all-NaN
/// map. Thread-safe.
std::pair<double, double> stretchRange(const HeatmapImage& heat, Stretch stretch);

} // namespace hp::ui
