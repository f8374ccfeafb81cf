// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/testpattern.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>

namespace hp::core {

TestPattern::TestPattern(int width, int height)
{
    if (width < 64 || height < 32)
        throw InvalidArgument("test pattern size", str(width, "x", height, " is below 64x32"));
    cv::RNG rng(std::uint64_t(width) * 7919 + std::uint64_t(height));
    cv::Mat noise(height, width, CV_8UC3);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(noise, noise, cv::Size(), std::max(1.5, width / 200.0));
    cv::normalize(noise, m_texture, 0, 255, cv::NORM_MINMAX);
}

cv::Rect TestPattern::bitBlock(int bit) const
{
    // Blocks along the top edge, a margin of one block on each side.
    const int blockWidth = std::max(2, width() / (kBits + 2));
    const int blockHeight = std::max(4, height() / 12);
    return {blockWidth * (bit + 1), 0, blockWidth, blockHeight};
}

cv::Mat TestPattern::frame(std::int64_t index) const
{
    const int w = width();
    const int h = height();
    // Pan the texture by a large step each frame (cyclic shift).
    const int dx = int((index * 37) % w);
    const int dy = int((index * 11) % h);
    cv::Mat out(h, w, CV_8UC3);
    m_texture(cv::Rect(dx, dy, w - dx, h - dy)).copyTo(out(cv::Rect(0, 0, w - dx, h - dy)));
    if (dx > 0)
        m_texture(cv::Rect(0, dy, dx, h - dy)).copyTo(out(cv::Rect(w - dx, 0, dx, h - dy)));
    if (dy > 0)
        m_texture(cv::Rect(dx, 0, w - dx, dy)).copyTo(out(cv::Rect(0, h - dy, w - dx, dy)));
    if (dx > 0 && dy > 0)
        m_texture(cv::Rect(0, 0, dx, dy)).copyTo(out(cv::Rect(w - dx, h - dy, dx, dy)));

    // Discs bouncing at different speeds.
    const int radius = std::max(3, std::min(w, h) / 10);
    for (int disc = 0; disc < 3; ++disc) {
        const auto bounce = [](std::int64_t t, int span) {
            const std::int64_t period = 2 * std::int64_t(std::max(span, 1));
            const std::int64_t p = t % period;
            return int(p < span ? p : period - p);
        };
        const int cx = bounce(index * (13 + 7 * disc) + disc * 101, w);
        const int cy = bounce(index * (5 + 3 * disc) + disc * 37, h);
        const cv::Scalar colour(disc == 0 ? 255 : 40, disc == 1 ? 255 : 40, disc == 2 ? 255 : 40);
        cv::circle(out, {cx, cy}, radius, colour, cv::FILLED, cv::LINE_8);
    }

    const double scale = std::max(0.3, h / 200.0);
    const cv::Point origin(std::max(2, w / 20), h - std::max(4, h / 12));
    cv::putText(out, std::to_string(index), origin, cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(255, 255, 255), std::max(1, int(scale * 2)), cv::LINE_8);

    // The readable number: bit b is a white (1) or black (0) block on a grey strip.
    out(cv::Rect(0, 0, w, bitBlock(0).height)).setTo(cv::Scalar(128, 128, 128));
    for (int bit = 0; bit < kBits; ++bit) {
        const bool one = ((index >> bit) & 1) != 0;
        out(bitBlock(bit)).setTo(one ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0));
    }
    return out;
}

std::int64_t TestPattern::readNumber(const cv::Mat& bgr) const
{
    if (bgr.type() != CV_8UC3 || bgr.cols != width() || bgr.rows != height())
        return -1;
    std::int64_t number = 0;
    for (int bit = 0; bit < kBits; ++bit) {
        cv::Rect block = bitBlock(bit);
        // Read the block's centre; its edges blur into the neighbours under lossy coding.
        block.x += block.width / 4;
        block.y += block.height / 4;
        block.width = std::max(1, block.width / 2);
        block.height = std::max(1, block.height / 2);
        const cv::Scalar mean = cv::mean(bgr(block));
        const double luma = (mean[0] + mean[1] + mean[2]) / 3;
        if (luma > 170)
            number |= std::int64_t(1) << bit;
        else if (luma > 85)
            return -1;
    }
    return number;
}

} // namespace hp::core
