// SPDX-License-Identifier: GPL-3.0-or-later
// Pillow's resampling (libImaging/Resample.c and Geometry.c semantics), re-derived so that the
// integer arithmetic, the coefficient rounding and the pass order are the same.
#include "core/imaging/pillowresample.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>

namespace hp::core {
namespace {

/// 8 bits of result plus two spare bits for the filters' negative lobes (Pillow: 32 - 8 - 2).
constexpr int kPrecisionBits = 22;

struct Filter {
    double (*weight)(double);
    double support;
};

double boxWeight(double x)
{
    return x > -0.5 && x <= 0.5 ? 1.0 : 0.0;
}

double bilinearWeight(double x)
{
    x = std::abs(x);
    return x < 1.0 ? 1.0 - x : 0.0;
}

double hammingWeight(double x)
{
    x = std::abs(x);
    if (x == 0.0)
        return 1.0;
    if (x >= 1.0)
        return 0.0;
    x *= std::numbers::pi;
    // Pillow writes these constants as float literals; keep their float values.
    return std::sin(x) / x * (double(0.54f) + double(0.46f) * std::cos(x));
}

double bicubicWeight(double x)
{
    constexpr double a = -0.5;
    x = std::abs(x);
    if (x < 1.0)
        return ((a + 2.0) * x - (a + 3.0)) * x * x + 1;
    if (x < 2.0)
        return (((x - 5) * x + 8) * x - 4) * a;
    return 0.0;
}

double sinc(double x)
{
    if (x == 0.0)
        return 1.0;
    x *= std::numbers::pi;
    return std::sin(x) / x;
}

double lanczosWeight(double x)
{
    return -3.0 <= x && x < 3.0 ? sinc(x) * sinc(x / 3) : 0.0;
}

Filter filterFor(PillowFilter filter)
{
    switch (filter) {
    case PillowFilter::Box:
        return {boxWeight, 0.5};
    case PillowFilter::Bilinear:
        return {bilinearWeight, 1.0};
    case PillowFilter::Hamming:
        return {hammingWeight, 1.0};
    case PillowFilter::Bicubic:
        return {bicubicWeight, 2.0};
    case PillowFilter::Lanczos:
        return {lanczosWeight, 3.0};
    case PillowFilter::Nearest:
        break;
    }
    throw InvalidArgument("filter", "nearest is not a convolution filter");
}

/// Per output index: the first source index, the tap count and `taps` fixed-point weights.
struct Coefficients {
    int taps = 0;
    std::vector<int> first;
    std::vector<int> count;
    std::vector<std::int32_t> weights; // outSize x taps
};

Coefficients precompute(int inSize, int outSize, const Filter& filter)
{
    const double scale = double(float(inSize)) / outSize;
    const double filterScale = std::max(scale, 1.0);
    const double support = filter.support * filterScale;
    Coefficients c;
    c.taps = int(std::ceil(support)) * 2 + 1;
    c.first.resize(outSize);
    c.count.resize(outSize);
    c.weights.assign(std::size_t(outSize) * c.taps, 0);
    std::vector<double> w(c.taps);
    const double invScale = 1.0 / filterScale;
    for (int xx = 0; xx < outSize; ++xx) {
        const double center = (xx + 0.5) * scale;
        // Pillow rounds the bounds with a truncating cast of value + 0.5.
        const int xmin = std::max(int(center - support + 0.5), 0);
        const int xmax = std::min(int(center + support + 0.5), inSize) - xmin;
        double sum = 0.0;
        for (int x = 0; x < xmax; ++x) {
            w[x] = filter.weight((x + xmin - center + 0.5) * invScale);
            sum += w[x];
        }
        std::int32_t* out = &c.weights[std::size_t(xx) * c.taps];
        for (int x = 0; x < xmax; ++x) {
            const double k = sum != 0.0 ? w[x] / sum : w[x];
            out[x] = std::int32_t(k < 0 ? -0.5 + k * (1 << kPrecisionBits)
                                        : 0.5 + k * (1 << kPrecisionBits));
        }
        c.first[xx] = xmin;
        c.count[xx] = std::max(xmax, 0);
    }
    return c;
}

unsigned char clip8(std::int32_t sum)
{
    return static_cast<unsigned char>(std::clamp(sum >> kPrecisionBits, 0, 255));
}

/// The horizontal kernels of an L image laid out for a fixed-length inner loop: every output
/// pixel reads `taps` (a multiple of 8) source pixels from `start`, with zero weights where
/// Pillow's kernel is shorter, so the compiler can vectorise the taps.
struct FixedTaps {
    int taps = 0;
    std::vector<int> start;
    std::vector<std::int32_t> weights; // outSize x taps
};

/// nullopt when the source row is shorter than the padded kernel (tiny images).
std::optional<FixedTaps> fixedTaps(const Coefficients& c, int inSize)
{
    FixedTaps f;
    f.taps = (c.taps + 7) / 8 * 8;
    if (f.taps > inSize)
        return std::nullopt;
    const std::size_t outSize = c.first.size();
    f.start.resize(outSize);
    f.weights.assign(outSize * std::size_t(f.taps), 0);
    for (std::size_t xx = 0; xx < outSize; ++xx) {
        const int start = std::min(c.first[xx], inSize - f.taps);
        f.start[xx] = start;
        std::copy_n(&c.weights[xx * std::size_t(c.taps)], c.count[xx],
                    &f.weights[xx * std::size_t(f.taps) + std::size_t(c.first[xx] - start)]);
    }
    return f;
}

// Integer sums are exact in any order, so these loops give Pillow's per-pixel sums while
// vectorising; AVX2 (8 x 32-bit multiplies) is picked at run time where the CPU has it.
__attribute__((target_clones("avx2", "default"))) void
horizontalGreyRow(const unsigned char* in, unsigned char* out, const FixedTaps& f)
{
    const std::size_t taps = std::size_t(f.taps);
    for (std::size_t xx = 0; xx < f.start.size(); ++xx) {
        const unsigned char* line = in + f.start[xx];
        const std::int32_t* k = &f.weights[xx * taps];
        std::int32_t sum = 1 << (kPrecisionBits - 1);
        for (std::size_t x = 0; x < taps; ++x)
            sum += std::int32_t(line[x]) * k[x];
        out[xx] = clip8(sum);
    }
}

__attribute__((target_clones("avx2", "default"))) void
accumulateRow(const unsigned char* in, std::int32_t weight, std::int32_t* sums, int count)
{
    for (int i = 0; i < count; ++i)
        sums[i] += std::int32_t(in[i]) * weight;
}

/// Horizontal pass over source rows [rowBegin, rowEnd).
cv::Mat resampleHorizontal(const cv::Mat& src, int outWidth, int rowBegin, int rowEnd,
                           const Coefficients& c)
{
    const int channels = src.channels();
    cv::Mat out(rowEnd - rowBegin, outWidth, src.type());
    if (channels == 1) {
        if (const std::optional<FixedTaps> f = fixedTaps(c, src.cols)) {
            for (int y = rowBegin; y < rowEnd; ++y)
                horizontalGreyRow(src.ptr<unsigned char>(y), out.ptr<unsigned char>(y - rowBegin),
                                  *f);
            return out;
        }
    }
    for (int y = rowBegin; y < rowEnd; ++y) {
        const unsigned char* in = src.ptr<unsigned char>(y);
        unsigned char* dst = out.ptr<unsigned char>(y - rowBegin);
        for (int xx = 0; xx < outWidth; ++xx) {
            const std::int32_t* k = &c.weights[std::size_t(xx) * c.taps];
            const unsigned char* line = in + std::size_t(c.first[xx]) * channels;
            const int n = c.count[xx];
            for (int ch = 0; ch < channels; ++ch) {
                std::int32_t sum = 1 << (kPrecisionBits - 1);
                for (int x = 0; x < n; ++x)
                    sum += std::int32_t(line[x * channels + ch]) * k[x];
                dst[xx * channels + ch] = clip8(sum);
            }
        }
    }
    return out;
}

/// Vertical pass; `rowOffset` is the source row that `src` row 0 stands for.
cv::Mat resampleVertical(const cv::Mat& src, int outHeight, int rowOffset, const Coefficients& c)
{
    const int values = src.cols * src.channels();
    cv::Mat out(outHeight, src.cols, src.type());
    std::vector<std::int32_t> sums(values);
    for (int yy = 0; yy < outHeight; ++yy) {
        const std::int32_t* k = &c.weights[std::size_t(yy) * c.taps];
        std::fill(sums.begin(), sums.end(), 1 << (kPrecisionBits - 1));
        for (int y = 0; y < c.count[yy]; ++y)
            accumulateRow(src.ptr<unsigned char>(c.first[yy] - rowOffset + y), k[y], sums.data(),
                          values);
        unsigned char* dst = out.ptr<unsigned char>(yy);
        for (int i = 0; i < values; ++i)
            dst[i] = clip8(sums[i]);
    }
    return out;
}

void checkSizes(int inSize, int outSize)
{
    if (inSize < 1 || outSize < 1)
        throw InvalidArgument("size", str("cannot resample ", inSize, " to ", outSize, " pixels"));
}

cv::Mat resizeNearest(const cv::Mat& src, cv::Size size)
{
    const std::vector<int> xs = pillowNearestIndices(src.cols, size.width);
    const std::vector<int> ys = pillowNearestIndices(src.rows, size.height);
    const std::size_t pixelBytes = src.elemSize();
    cv::Mat out(size, src.type());
    for (int y = 0; y < size.height; ++y) {
        const unsigned char* in = src.ptr<unsigned char>(ys[y]);
        unsigned char* dst = out.ptr<unsigned char>(y);
        for (int x = 0; x < size.width; ++x)
            std::copy_n(in + xs[x] * pixelBytes, pixelBytes, dst + x * pixelBytes);
    }
    return out;
}

} // namespace

std::vector<int> pillowNearestIndices(int inSize, int outSize)
{
    checkSizes(inSize, outSize);
    const double step = double(float(inSize)) / outSize;
    std::vector<int> index(outSize);
    // Pillow adds the step to a running double rather than multiplying; that matters for
    // steps that are not exact in binary.
    double position = step * 0.5;
    for (int x = 0; x < outSize; ++x) {
        index[x] = std::clamp(int(position), 0, inSize - 1);
        position += step;
    }
    return index;
}

std::vector<int> torchNearestIndices(int inSize, int outSize)
{
    checkSizes(inSize, outSize);
    const float scale = float(inSize) / float(outSize);
    std::vector<int> index(outSize);
    for (int x = 0; x < outSize; ++x)
        index[x] = std::min(int(std::floor(float(x) * scale)), inSize - 1);
    return index;
}

cv::Mat pillowResize(const cv::Mat& src, cv::Size size, PillowFilter filter)
{
    if (src.type() != CV_8UC1 && src.type() != CV_8UC3)
        throw InvalidArgument("image", "Pillow resampling needs an 8-bit L or RGB image");
    checkSizes(src.cols, size.width);
    checkSizes(src.rows, size.height);
    if (size == src.size())
        return src.clone();
    if (filter == PillowFilter::Nearest)
        return resizeNearest(src, size);

    const Filter f = filterFor(filter);
    const Coefficients vertical = precompute(src.rows, size.height, f);
    const bool needHorizontal = size.width != src.cols;
    const bool needVertical = size.height != src.rows;
    cv::Mat image = src;
    int rowOffset = 0;
    if (needHorizontal) {
        // Only the source rows the vertical pass reads are resampled horizontally.
        const int rowBegin = needVertical ? vertical.first.front() : 0;
        const int rowEnd = needVertical ? vertical.first.back() + vertical.count.back() : src.rows;
        image = resampleHorizontal(src, size.width, rowBegin, rowEnd,
                                   precompute(src.cols, size.width, f));
        rowOffset = rowBegin;
    }
    return needVertical ? resampleVertical(image, size.height, rowOffset, vertical) : image;
}

cv::Mat pillowCrop(const cv::Mat& src, double left, double top, double right, double bottom)
{
    if (src.depth() != CV_8U)
        throw InvalidArgument("image", "pillowCrop needs an 8-bit image");
    for (double v : {left, top, right, bottom})
        if (!std::isfinite(v) || std::abs(v) > 1e9)
            throw InvalidArgument("box", "crop box must be finite");
    // Python's round() rounds halves to even, as std::nearbyint does in the default mode.
    const int x0 = int(std::nearbyint(left));
    const int y0 = int(std::nearbyint(top));
    const int width = std::max(int(std::nearbyint(right)) - x0, 0);
    const int height = std::max(int(std::nearbyint(bottom)) - y0, 0);
    cv::Mat out = cv::Mat::zeros(height, width, src.type());
    const cv::Rect inside = cv::Rect(x0, y0, width, height) & cv::Rect(0, 0, src.cols, src.rows);
    if (inside.area() > 0)
        src(inside).copyTo(out(inside - cv::Point(x0, y0)));
    return out;
}

} // namespace hp::core
