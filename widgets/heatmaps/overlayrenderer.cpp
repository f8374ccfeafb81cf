// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/overlayrenderer.h"

#include "widgets/heatmaps/heatmapimage.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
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
    // Per pixel one float multiply-add and a table load: the index is (v - minimum) scaled to
    // [0, 255]; below the threshold's index (and NaN, which fails every comparison) is clear.
    const double span = style.maximum - style.minimum;
    const bool degenerate = !(span > 0);
    const float scale = degenerate ? 0.0f : float(255.0 / span);
    const float minimum = float(style.minimum);
    const float cut = float(std::clamp(style.threshold, 0.0, 1.0) * 255.0);
    for (int y = 0; y < heat.height; ++y) {
        auto* line = reinterpret_cast<QRgb*>(out.scanLine(y));
        const float* row = heat.values.data() + std::size_t(y) * std::size_t(heat.width);
        for (int x = 0; x < heat.width; ++x) {
            const float d = row[x] - minimum;
            const float t =
                degenerate ? (d >= 0 ? 255.0f : 0.0f) : std::clamp(d * scale, 0.0f, 255.0f);
            line[x] = (t >= cut && !std::isnan(d)) ? premultiplied[std::size_t(t + 0.5f)] : 0;
        }
    }
    return out;
}

HeatmapImage shrinkHeatmap(const HeatmapImage& heat, int maxSide)
{
    if (heat.isNull() || maxSide <= 0 || std::max(heat.width, heat.height) <= maxSide)
        return heat;
    const double factor = double(maxSide) / std::max(heat.width, heat.height);
    const int w = std::max(1, int(std::lround(heat.width * factor)));
    const int h = std::max(1, int(std::lround(heat.height * factor)));
    HeatmapImage out{w, h, std::vector<float>(std::size_t(w) * std::size_t(h))};
    const cv::Mat source(heat.height, heat.width, CV_32FC1, const_cast<float*>(heat.values.data()));
    cv::Mat target(h, w, CV_32FC1, out.values.data());
    cv::resize(source, target, target.size(), 0, 0, cv::INTER_AREA);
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

std::pair<double, double> stretchRange(const HeatmapImage& heat, Stretch stretch)
{
    switch (stretch) {
    case Stretch::Fixed:
        return {0.0, 1.0};
    case Stretch::MinMax:
        return heatmapRange(heat);
    case Stretch::Percentiles:
        break;
    }
    std::vector<float> finite;
    finite.reserve(heat.values.size());
    std::copy_if(heat.values.begin(), heat.values.end(), std::back_inserter(finite),
                 [](float v) { return std::isfinite(v); });
    if (finite.empty())
        return {0.0, 1.0};
    const auto rank = [&finite](double p) {
        const auto k = std::ptrdiff_t(std::lround(p * double(finite.size() - 1)));
        std::nth_element(finite.begin(), finite.begin() + k, finite.end());
        return double(finite[std::size_t(k)]);
    };
    const double lo = rank(0.02);
    return {lo, rank(0.98)};
}

} // namespace hp::ui
