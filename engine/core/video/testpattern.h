// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>

namespace hp::core {

/// Deterministic, high-motion BGR frames for video fixtures and benchmarks: a blurred noise
/// texture that pans fast, bouncing discs, the frame number as text, and the frame number as
/// a row of black/white blocks that survives lossy coding, so a decoded picture can be
/// checked against the number it should show (readNumber).
///
/// Sizes from 64x32 up; odd sizes are fine. Thread-safe after construction (frame() is
/// const and allocates its result).
class TestPattern {
public:
    /// Number of frame-number bits drawn; frames are numbered modulo 2^kBits.
    static constexpr int kBits = 16;

    /// Throws InvalidArgument for a size below 64x32.
    TestPattern(int width, int height);

    /// Frame `index` (>= 0) as a new CV_8UC3 image of the pattern's size.
    cv::Mat frame(std::int64_t index) const;

    /// The frame number drawn into `bgr` (a decoded frame of this pattern's size), or -1 when
    /// the blocks do not read cleanly (a block is neither dark nor bright).
    std::int64_t readNumber(const cv::Mat& bgr) const;

    int width() const noexcept { return m_texture.cols; }
    int height() const noexcept { return m_texture.rows; }

private:
    cv::Rect bitBlock(int bit) const;

    cv::Mat m_texture;
};

} // namespace hp::core
