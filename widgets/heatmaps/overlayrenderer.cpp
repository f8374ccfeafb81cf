// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/overlayrenderer.h"

#include "widgets/heatmaps/heatmapimage.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hp::ui {

QImage renderHeatmap(const HeatmapImage& heat, const OverlayStyle& style)
{
    if (heat.isNull() || heat.values.size() != std::size_t(heat.width) * std::size_t(heat.height))
        return {};
    QImage out(heat.width, heat.height, QImage::Format_ARGB32_Premultiplied);
    // The 256 colours premultiplied by the opacity once, so a pixel is an index and a load.
    const int alpha = int(std::lround(255 * std::clamp(style.opacity, 0.0, 1.0)));
    std::array<QRgb, 256> premultiplied{};
    for (std::size_t i = 0; i < premultiplied.size(); ++i) {
        const QRgb c = colormapTable(style.colormap)[i];
        const auto pre = [alpha](int channel) { return (channel * alpha + 127) / 255; };
        premultiplied[i] = qRgba(pre(qRed(c)), pre(qGreen(c)), pre(qBlue(c)), alpha);
    }
    const double span = style.maximum - style.minimum;
    const bool degenerate = !(span > 0);
    const double scale = degenerate ? 0.0 : 1.0 / span;
    for (int y = 0; y < heat.height; ++y) {
        auto* line = reinterpret_cast<QRgb*>(out.scanLine(y));
        const float* row = heat.values.data() + std::size_t(y) * std::size_t(heat.width);
        for (int x = 0; x < heat.width; ++x) {
            const double v = row[x];
            if (std::isnan(v)) {
                line[x] = 0;
                continue;
            }
            const double d = v - style.minimum;
            const double t = std::clamp(degenerate ? (d >= 0 ? 1.0 : 0.0) : d * scale, 0.0, 1.0);
            line[x] = t < style.threshold ? 0 : premultiplied[std::size_t(t * 255 + 0.5)];
        }
    }
    return out;
}

std::pair<double, double> heatmapRange(const HeatmapImage& heat)
{
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (float v : heat.values)
        if (std::isfinite(v)) {
            lo = std::min(lo, double(v));
            hi = std::max(hi, double(v));
        }
    if (lo > hi)
        return {0.0, 1.0};
    return {lo, hi};
}

} // namespace hp::ui
