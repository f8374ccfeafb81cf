// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/colormap.h"

#include <algorithm>
#include <cmath>

namespace hp::ui {
namespace {

// Nine evenly spaced samples (t = 0, 1/8, ..., 1) of matplotlib's viridis and inferno.
constexpr QRgb kViridis[9] = {0x440154, 0x472d7b, 0x3b528b, 0x2c728e, 0x21918c,
                              0x28ae80, 0x5ec962, 0xaddc30, 0xfde725};
constexpr QRgb kInferno[9] = {0x000004, 0x1f0c48, 0x550f6d, 0x88226a, 0xba3655,
                              0xe35933, 0xf98e09, 0xf9cb35, 0xfcffa4};

std::array<QRgb, 256> interpolated(const QRgb (&anchors)[9])
{
    std::array<QRgb, 256> table{};
    for (int i = 0; i < 256; ++i) {
        const double pos = i / 255.0 * 8.0;
        const int a = std::min(7, int(pos));
        const double f = pos - a;
        const auto mix = [&](int (*channel)(QRgb)) {
            return int(std::lround(channel(anchors[a]) * (1 - f) + channel(anchors[a + 1]) * f));
        };
        table[std::size_t(i)] = qRgb(mix(qRed), mix(qGreen), mix(qBlue));
    }
    return table;
}

std::array<QRgb, 256> jet()
{
    std::array<QRgb, 256> table{};
    const auto ramp = [](double v) { return int(std::lround(255 * std::clamp(v, 0.0, 1.0))); };
    for (int i = 0; i < 256; ++i) {
        const double t = i / 255.0;
        table[std::size_t(i)] =
            qRgb(ramp(1.5 - std::abs(4 * t - 3)), ramp(1.5 - std::abs(4 * t - 2)),
                 ramp(1.5 - std::abs(4 * t - 1)));
    }
    return table;
}

} // namespace

QString colormapName(Colormap map)
{
    switch (map) {
    case Colormap::Viridis:
        return QStringLiteral("viridis");
    case Colormap::Jet:
        return QStringLiteral("jet");
    case Colormap::Inferno:
        return QStringLiteral("inferno");
    }
    return {};
}

QStringList colormapNames()
{
    return {colormapName(Colormap::Viridis), colormapName(Colormap::Jet),
            colormapName(Colormap::Inferno)};
}

std::optional<Colormap> parseColormap(const QString& name)
{
    for (Colormap map : {Colormap::Viridis, Colormap::Jet, Colormap::Inferno})
        if (name.compare(colormapName(map), Qt::CaseInsensitive) == 0)
            return map;
    return std::nullopt;
}

const std::array<QRgb, 256>& colormapTable(Colormap map)
{
    static const std::array<QRgb, 256> viridis = interpolated(kViridis);
    static const std::array<QRgb, 256> inferno = interpolated(kInferno);
    static const std::array<QRgb, 256> jetTable = jet();
    switch (map) {
    case Colormap::Jet:
        return jetTable;
    case Colormap::Inferno:
        return inferno;
    case Colormap::Viridis:
        break;
    }
    return viridis;
}

QRgb colormapColour(Colormap map, double t)
{
    const double v = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
    return colormapTable(map)[std::size_t(std::lround(v * 255))];
}

} // namespace hp::ui
