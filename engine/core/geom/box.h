// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace hp::core {

struct Vec2 {
    double x = 0;
    double y = 0;

    friend bool operator==(const Vec2&, const Vec2&) = default;
};

/// An axis-aligned box as `left, top, right, bottom` (the HOA convention), in whatever space
/// the caller uses: normalised [0,1] image coordinates for detections, or pixels.
/// Coordinates are doubles so that float32 values from files convert losslessly and
/// arithmetic matches the reference's Python floats.
struct Box {
    double left = 0;
    double top = 0;
    double right = 0;
    double bottom = 0;

    double width() const noexcept { return right - left; }
    double height() const noexcept { return bottom - top; }
    Vec2 center() const noexcept { return {(left + right) / 2, (top + bottom) / 2}; }
    double area() const noexcept;
    /// Every coordinate finite and left <= right, top <= bottom.
    bool isValid() const noexcept;
    /// Multiplies x by `fx` and y by `fy` (normalised <-> pixels).
    Box scaled(double fx, double fy) const noexcept;
    /// Scales width and height by `factor` about the centre.
    Box scaledAboutCenter(double factor) const noexcept;
    /// Each coordinate clamped to [lo, hi].
    Box clamped(double lo, double hi) const noexcept;

    friend bool operator==(const Box&, const Box&) = default;
};

/// Intersection over union; 0 when the boxes do not overlap (intersection clamped at 0),
/// as the reference tracker computes it.
double iou(const Box& a, const Box& b) noexcept;

} // namespace hp::core
