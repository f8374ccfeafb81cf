// SPDX-License-Identifier: GPL-3.0-or-later
// Pillow's libImaging/BoxBlur.c semantics: integer box passes with fixed-point fractional ends.
#include "core/imaging/pillowblur.h"

#include "core/base/error.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace hp::core {
namespace {

/// One horizontal pass over every row, in place. `line` is scratch space for one channel of
/// one row padded by `radius + 1` border copies on both sides.
void boxBlurRows(cv::Mat& image, float floatRadius)
{
    const int radius = int(floatRadius);
    // Pillow divides in float32: (UINT32)(1 << 24) / (floatRadius * 2 + 1).
    const auto ww = std::uint32_t(float(1u << 24) / (floatRadius * 2 + 1));
    const std::uint32_t fw = ((1u << 24) - std::uint32_t(radius * 2 + 1) * ww) / 2;
    const int width = image.cols;
    const int channels = image.channels();
    const int pad = radius + 1;
    std::vector<std::uint32_t> line(std::size_t(width) + 2 * pad);
    for (int y = 0; y < image.rows; ++y) {
        unsigned char* row = image.ptr<unsigned char>(y);
        for (int ch = 0; ch < channels; ++ch) {
            for (int i = 0; i < pad; ++i) {
                line[i] = row[ch];
                line[pad + width + i] = row[(width - 1) * channels + ch];
            }
            for (int x = 0; x < width; ++x)
                line[pad + x] = row[x * channels + ch];
            // p[i] is pixel i - pad; the window of x covers pixels x-radius .. x+radius.
            const std::uint32_t* p = line.data() + pad;
            std::uint32_t acc = 0;
            for (int i = -radius; i <= radius; ++i)
                acc += p[i];
            for (int x = 0; x < width; ++x) {
                const std::uint32_t bulk = acc * ww + (p[x - radius - 1] + p[x + radius + 1]) * fw;
                row[x * channels + ch] = static_cast<unsigned char>((bulk + (1u << 23)) >> 24);
                if (x + 1 < width)
                    acc += p[x + radius + 1] - p[x - radius];
            }
        }
    }
}

void checkInput(const cv::Mat& src, float radius)
{
    if (src.type() != CV_8UC1 && src.type() != CV_8UC3)
        throw InvalidArgument("image", "Pillow blurs need an 8-bit L or RGB image");
    if (!std::isfinite(radius) || radius < 0)
        throw InvalidArgument("radius", "must be a finite number >= 0");
}

} // namespace

float pillowGaussianBoxRadius(float sigma, int passes)
{
    // Pillow's _gaussian_blur_radius, with its float32 variables and double temporaries.
    const float sigma2 = sigma * sigma / float(passes);
    const float boxLength = float(std::sqrt(12.0 * sigma2 + 1.0));
    const float integer = float(std::floor((boxLength - 1.0) / 2.0));
    float fraction = (2 * integer + 1) * (integer * (integer + 1) - 3 * sigma2);
    fraction /= 6 * (sigma2 - (integer + 1) * (integer + 1));
    return integer + fraction;
}

cv::Mat pillowBoxBlur(const cv::Mat& src, float radius, int passes)
{
    checkInput(src, radius);
    if (passes < 1)
        throw InvalidArgument("passes", "must be at least 1");
    // The padded line needs radius+1 border copies; a radius beyond the image adds nothing
    // but border copies, so the size guard only keeps the scratch buffer bounded.
    if (radius > 1e6f)
        throw InvalidArgument("radius", "is absurdly large");
    cv::Mat out = src.clone();
    for (int i = 0; i < passes; ++i)
        boxBlurRows(out, radius);
    cv::Mat transposed;
    cv::transpose(out, transposed);
    for (int i = 0; i < passes; ++i)
        boxBlurRows(transposed, radius);
    cv::transpose(transposed, out);
    return out;
}

cv::Mat pillowGaussianBlur(const cv::Mat& src, float radius)
{
    checkInput(src, radius);
    constexpr int kPasses = 3;
    return pillowBoxBlur(src, pillowGaussianBoxRadius(radius, kPasses), kPasses);
}

} // namespace hp::core
