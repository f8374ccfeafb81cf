// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QRgb>
#include <QString>
#include <QStringList>

#include <array>
#include <optional>

namespace hp::ui {

/// Colour maps of the heatmap overlays: perceptually uniform viridis and inferno, and jet
/// (for comparison with the paper's figures).
enum class Colormap { Viridis, Jet, Inferno };

/// "viridis", "jet", "inferno".
QString colormapName(Colormap map);
QStringList colormapNames();
/// The map named `name` (case-insensitive), or nullopt.
std::optional<Colormap> parseColormap(const QString& name);

/// 256 opaque colours from value 0 (index 0) to 1 (index 255). Viridis and inferno
/// interpolate linearly (in sRGB) between nine published samples of each map; jet is the
/// classic piecewise-linear blue-cyan-yellow-red ramp. Thread-safe (built once).
const std::array<QRgb, 256>& colormapTable(Colormap map);
/// The table entry for `t` in [0, 1] (clamped; NaN gives index 0).
QRgb colormapColour(Colormap map, double t);

} // namespace hp::ui
