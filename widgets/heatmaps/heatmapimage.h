// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

namespace hp::ui {

/// A single-channel float image (a ROI, grasp or affordance map), row-major, any value range;
/// NaN marks "no value" (pixels no patch covered). Plain data, copyable.
struct HeatmapImage {
    int width = 0;
    int height = 0;
    std::vector<float> values; ///< width x height

    bool isNull() const noexcept { return width <= 0 || height <= 0; }
    /// The value at (x, y); the caller keeps x in [0, width) and y in [0, height).
    float at(int x, int y) const noexcept
    {
        return values[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

} // namespace hp::ui
