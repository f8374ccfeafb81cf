// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/overlayrenderer.h"

#include "widgets/heatmaps/heatmapimage.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hp::ui {

QImage renderHeatmap(const HeatmapImage& heat, const OverlayStyle& style)
{
    if (heat.isNull() || heat.values.size() != std::size_t(heat.width) * std::size_t(heat.height))
        return {};
    QImage out(heat.width, heat.height, QImage::Format_ARGB32_Premultiplied);
    const auto& table = colormapTable(style.colormap);
    const int alpha = int(std::lround(255 * std::clamp(style.opacity, 0.0, 1.0)));
    const double span = style.maximum - style.minimum;
    const double scale = span > 0 ? 1.0 / span : std::numeric_limits<double>::infinity();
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
            const double t =
                std::clamp(std::isinf(scale) ? (d >= 0 ? 1.0 : 0.0) : d * scale, 0.0, 1.0);
            if (t < style.threshold) {
                line[x] = 0;
                continue;
            }
            const QRgb c = table[std::size_t(std::lround(t * 255))];
            // Premultiplied: each channel scaled by alpha, rounded.
            const auto pre = [alpha](int channel) { return (channel * alpha + 127) / 255; };
            line[x] = qRgba(pre(qRed(c)), pre(qGreen(c)), pre(qBlue(c)), alpha);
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
