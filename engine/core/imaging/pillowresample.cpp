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
#include <cstring>
#include <list>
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

// Eight 32-bit sums (GCC/Clang vector extension: one AVX2 register in the avx2 clone, two SSE2
// registers otherwise).
using Sums8 = std::int32_t __attribute__((vector_size(32)));

/// sum += eight bytes widened to 32 bits (one vpmovzxbd) times `weight`; inlined so that it
/// compiles for each clone.
[[gnu::always_inline]] inline void addProduct(Sums8& sum, const unsigned char* in,
                                              std::int32_t weight)
{
    sum += Sums8{in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7]} * weight;
}

/// out[i] = clip8(bias + sum over taps t of rows[t][i] * weights[t]) for i < count: one output
/// row of a pass whose taps are whole rows. Blocks of 32 values keep their sums in registers
/// across all taps, so no sum goes through memory until it is rounded.
__attribute__((target_clones("avx2", "default"))) void
convolveRows(const unsigned char* const* rows, const std::int32_t* weights, int taps,
             unsigned char* __restrict out, int count)
{
    constexpr int kBlock = 32;
    constexpr std::int32_t kBias = 1 << (kPrecisionBits - 1);
    int begin = 0;
    for (; begin + kBlock <= count; begin += kBlock) {
        Sums8 s[kBlock / 8];
        for (Sums8& v : s)
            v = Sums8{} + kBias;
        for (int t = 0; t < taps; ++t) {
            const unsigned char* in = rows[t] + begin;
            const std::int32_t w = weights[t];
            for (int j = 0; j < kBlock / 8; ++j)
                addProduct(s[j], in + 8 * j, w);
        }
        std::int32_t sums[kBlock];
        std::memcpy(sums, s, sizeof sums);
        for (int i = 0; i < kBlock; ++i) // vectorised: packs with saturation
            out[begin + i] = clip8(sums[i]);
    }
    for (int i = begin; i < count; ++i) {
        std::int32_t sum = kBias;
        for (int t = 0; t < taps; ++t)
            sum += std::int32_t(rows[t][i]) * weights[t];
        out[i] = clip8(sum);
    }
}

/// The coefficients of one axis, with the grey kernel layout made on first use.
struct AxisKernel {
    Coefficients coefficients;
    bool fixedTried = false; ///< `fixed` was made (it stays empty for tiny images)
    std::optional<FixedTaps> fixed;
};

} // namespace

/// The kernels of recent axes and the working buffers.
struct PillowResizer::State {
    struct Entry {
        int inSize;
        int outSize;
        PillowFilter filter;
        AxisKernel kernel;
    };
    std::size_t capacity = 2;
    /// Most recently used first; a list, so a kernel in use stays put while another is added.
    std::list<Entry> entries;
    cv::Mat intermediate;  ///< horizontal pass output when a vertical pass follows
    cv::Mat transposed;    ///< multi-channel source rows, one source column per row
    cv::Mat transposedOut; ///< their horizontal pass, one output column per row
    std::vector<const unsigned char*> rows; ///< the source rows of one output row's taps

    AxisKernel& kernel(int inSize, int outSize, PillowFilter filter)
    {
        const auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) {
            return e.inSize == inSize && e.outSize == outSize && e.filter == filter;
        });
        if (it != entries.end()) {
            entries.splice(entries.begin(), entries, it);
        } else {
            if (entries.size() == capacity)
                entries.pop_back();
            entries.push_front({inSize,
                                outSize,
                                filter,
                                {precompute(inSize, outSize, filterFor(filter)), false, {}}});
        }
        return entries.front().kernel;
    }
};

namespace {

/// The horizontal pass of source rows [rowBegin, rowEnd) into `out` (rowEnd - rowBegin rows).
/// Grey rows use the fixed-length kernels; images with channels are transposed first, so that
/// each output column is a weighted sum of whole source columns (rows of the transposed image,
/// convolveRows), and the result is transposed back.
void resampleHorizontal(const cv::Mat& src, int rowBegin, int rowEnd, AxisKernel& kernel,
                        cv::Mat& out, cv::Mat& transposed, cv::Mat& transposedOut,
                        std::vector<const unsigned char*>& rows)
{
    const Coefficients& c = kernel.coefficients;
    const int channels = src.channels();
    if (channels == 1) {
        if (!kernel.fixedTried) {
            kernel.fixed = fixedTaps(c, src.cols);
            kernel.fixedTried = true;
        }
        if (kernel.fixed) {
            for (int y = rowBegin; y < rowEnd; ++y)
                horizontalGreyRow(src.ptr<unsigned char>(y), out.ptr<unsigned char>(y - rowBegin),
                                  *kernel.fixed);
            return;
        }
    }
    cv::transpose(src.rowRange(rowBegin, rowEnd), transposed);
    transposedOut.create(out.cols, rowEnd - rowBegin, src.type());
    const int values = (rowEnd - rowBegin) * channels;
    rows.resize(std::size_t(c.taps));
    for (int xx = 0; xx < out.cols; ++xx) {
        for (int x = 0; x < c.count[xx]; ++x)
            rows[std::size_t(x)] = transposed.ptr<unsigned char>(c.first[xx] + x);
        convolveRows(rows.data(), &c.weights[std::size_t(xx) * c.taps], c.count[xx],
                     transposedOut.ptr<unsigned char>(xx), values);
    }
    cv::transpose(transposedOut, out);
}

/// Vertical pass into `out`; `rowOffset` is the source row that `src` row 0 stands for.
void resampleVertical(const cv::Mat& src, int rowOffset, const Coefficients& c, cv::Mat& out,
                      std::vector<const unsigned char*>& rows)
{
    const int values = src.cols * src.channels();
    rows.resize(std::size_t(c.taps));
    for (int yy = 0; yy < out.rows; ++yy) {
        for (int y = 0; y < c.count[yy]; ++y)
            rows[std::size_t(y)] = src.ptr<unsigned char>(c.first[yy] - rowOffset + y);
        convolveRows(rows.data(), &c.weights[std::size_t(yy) * c.taps], c.count[yy],
                     out.ptr<unsigned char>(yy), values);
    }
}

void checkSizes(int inSize, int outSize)
{
    if (inSize < 1 || outSize < 1)
        throw InvalidArgument("size", str("cannot resample ", inSize, " to ", outSize, " pixels"));
}

void checkResize(const cv::Mat& src, cv::Size size)
{
    if (src.type() != CV_8UC1 && src.type() != CV_8UC3)
        throw InvalidArgument("image", "Pillow resampling needs an 8-bit L or RGB image");
    checkSizes(src.cols, size.width);
    checkSizes(src.rows, size.height);
}

void resizeNearest(const cv::Mat& src, cv::Mat& out)
{
    const std::vector<int> xs = pillowNearestIndices(src.cols, out.cols);
    const std::vector<int> ys = pillowNearestIndices(src.rows, out.rows);
    const std::size_t pixelBytes = src.elemSize();
    for (int y = 0; y < out.rows; ++y) {
        const unsigned char* in = src.ptr<unsigned char>(ys[y]);
        unsigned char* dst = out.ptr<unsigned char>(y);
        for (int x = 0; x < out.cols; ++x)
            std::copy_n(in + xs[x] * pixelBytes, pixelBytes, dst + x * pixelBytes);
    }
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

PillowResizer::PillowResizer(std::size_t cachedAxes)
    : m_state(std::make_unique<State>())
{
    // The two axes of one resize must both stay in the cache while it runs.
    m_state->capacity = std::max<std::size_t>(cachedAxes, 2);
}

PillowResizer::~PillowResizer() = default;

void PillowResizer::resize(const cv::Mat& src, cv::Mat& dst, PillowFilter filter)
{
    checkResize(src, dst.size());
    if (dst.type() != src.type())
        throw InvalidArgument("image", "the output of a resize must have the input's type");
    if (dst.size() == src.size()) {
        src.copyTo(dst);
        return;
    }
    if (filter == PillowFilter::Nearest) {
        resizeNearest(src, dst);
        return;
    }
    State& state = *m_state;
    const bool needHorizontal = dst.cols != src.cols;
    const bool needVertical = dst.rows != src.rows;
    if (!needVertical) {
        resampleHorizontal(src, 0, src.rows, state.kernel(src.cols, dst.cols, filter), dst,
                           state.transposed, state.transposedOut, state.rows);
        return;
    }
    const Coefficients& vertical = state.kernel(src.rows, dst.rows, filter).coefficients;
    if (!needHorizontal) {
        resampleVertical(src, 0, vertical, dst, state.rows);
        return;
    }
    // Only the source rows the vertical pass reads are resampled horizontally.
    const int rowBegin = vertical.first.front();
    const int rowEnd = vertical.first.back() + vertical.count.back();
    state.intermediate.create(rowEnd - rowBegin, dst.cols, src.type());
    resampleHorizontal(src, rowBegin, rowEnd, state.kernel(src.cols, dst.cols, filter),
                       state.intermediate, state.transposed, state.transposedOut, state.rows);
    resampleVertical(state.intermediate, rowBegin, vertical, dst, state.rows);
}

cv::Mat pillowResize(const cv::Mat& src, cv::Size size, PillowFilter filter)
{
    checkResize(src, size);
    cv::Mat out(size, src.type());
    PillowResizer(2).resize(src, out, filter);
    return out;
}

cv::Rect pillowCropRect(double left, double top, double right, double bottom)
{
    for (double v : {left, top, right, bottom})
        if (!std::isfinite(v) || std::abs(v) > 1e9)
            throw InvalidArgument("box", "crop box must be finite");
    // Python's round() rounds halves to even, as std::nearbyint does in the default mode.
    const int x0 = int(std::nearbyint(left));
    const int y0 = int(std::nearbyint(top));
    return {x0, y0, std::max(int(std::nearbyint(right)) - x0, 0),
            std::max(int(std::nearbyint(bottom)) - y0, 0)};
}

void pillowCrop(const cv::Mat& src, const cv::Rect& rect, cv::Mat& out)
{
    if (src.depth() != CV_8U)
        throw InvalidArgument("image", "pillowCrop needs an 8-bit image");
    out.create(rect.size(), src.type());
    const cv::Rect inside = rect & cv::Rect(0, 0, src.cols, src.rows);
    if (inside.size() != rect.size())
        out.setTo(cv::Scalar::all(0));
    if (inside.area() > 0)
        src(inside).copyTo(out(inside - rect.tl()));
}

cv::Mat pillowCrop(const cv::Mat& src, double left, double top, double right, double bottom)
{
    cv::Mat out;
    pillowCrop(src, pillowCropRect(left, top, right, bottom), out);
    return out;
}

} // namespace hp::core
