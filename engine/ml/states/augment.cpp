// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/augment.h"

#include "core/base/error.h"
#include "core/imaging/pillowresample.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace hp::ml {
namespace {

constexpr float kGrayR = 0.2989f;
constexpr float kGrayG = 0.587f;
constexpr float kGrayB = 0.114f;
constexpr std::array<float, 3> kMean{0.485f, 0.456f, 0.406f};
constexpr std::array<float, 3> kStd{0.229f, 0.224f, 0.225f};

inline float clamp01(float v) noexcept
{
    return std::min(1.0f, std::max(0.0f, v));
}

/// out = clamp(f·x + (1-f)·y): torchvision's _blend.
inline float blend(float x, float y, float f) noexcept
{
    return clamp01(f * x + (1.0f - f) * y);
}

void grayPlane(const RgbImage& image, std::vector<float>& gray)
{
    const std::size_t n = image.planeSize();
    gray.resize(n);
    const float* r = image.plane(0);
    const float* g = image.plane(1);
    const float* b = image.plane(2);
    for (std::size_t i = 0; i < n; ++i)
        gray[i] = kGrayR * r[i] + kGrayG * g[i] + kGrayB * b[i];
}

/// Reflection index of x in [0, n): -1 -> 1, n -> n-2 (ReflectionPad2d), n >= 2.
inline int reflect(int x, int n) noexcept
{
    if (x < 0)
        x = -x;
    if (x >= n)
        x = 2 * n - 2 - x;
    return x;
}

/// Four floats in one register (GCC/Clang vector extensions); each lane computes exactly the
/// scalar expression, so vectorised code here gives the scalar result to the bit.
using F4 = float __attribute__((vector_size(16)));

/// out[x] = Σ_k w[k]·src[k][x] for x < n, summed from 0 in k order (the per-pixel loop's
/// result to the bit), four pixels at a time in a register.
void weightedSum(const float* const* src, const float* w, int taps, int n, float* out) noexcept
{
    int x = 0;
    for (; x + 4 <= n; x += 4) {
        F4 acc{};
        for (int k = 0; k < taps; ++k) {
            F4 v;
            std::memcpy(&v, src[k] + x, sizeof v);
            acc += w[k] * v;
        }
        std::memcpy(out + x, &acc, sizeof acc);
    }
    for (; x < n; ++x) {
        float acc = 0;
        for (int k = 0; k < taps; ++k)
            acc += w[k] * src[k][x];
        out[x] = acc;
    }
}

/// torch's cubic convolution weights for fraction t (A = -0.75), taps at -1, 0, 1, 2.
std::array<float, 4> cubicWeights(float t) noexcept
{
    constexpr float a = -0.75f;
    auto near = [](float x) { return ((a + 2) * x - (a + 3)) * x * x + 1; };
    auto far = [](float x) { return ((a * x - 5 * a) * x + 8 * a) * x - 4 * a; };
    return {far(t + 1), near(t), near(1 - t), far(2 - t)};
}

} // namespace

RgbImage toRgbImage(const cv::Mat& rgb8)
{
    if (rgb8.type() != CV_8UC3)
        throw core::InvalidArgument("image", "expected an 8-bit RGB image");
    RgbImage out(rgb8.cols, rgb8.rows);
    float* r = out.plane(0);
    float* g = out.plane(1);
    float* b = out.plane(2);
    constexpr float kScale = 1.0f / 255.0f;
    for (int y = 0; y < rgb8.rows; ++y) {
        const std::uint8_t* row = rgb8.ptr<std::uint8_t>(y);
        const std::size_t base = std::size_t(y) * rgb8.cols;
        for (int x = 0; x < rgb8.cols; ++x) {
            r[base + x] = row[3 * x] * kScale;
            g[base + x] = row[3 * x + 1] * kScale;
            b[base + x] = row[3 * x + 2] * kScale;
        }
    }
    return out;
}

cv::Mat toMat8(const RgbImage& image)
{
    cv::Mat out(image.height, image.width, CV_8UC3);
    for (int y = 0; y < image.height; ++y) {
        std::uint8_t* row = out.ptr<std::uint8_t>(y);
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c)
                row[3 * x + c] = std::uint8_t(
                    std::lround(clamp01(image.plane(c)[std::size_t(y) * image.width + x]) * 255));
    }
    return out;
}

CropBox drawResizedCrop(int width, int height, SampleRng& rng, double scaleLo, double scaleHi,
                        double ratioLo, double ratioHi)
{
    const double area = double(width) * height;
    const double logLo = std::log(ratioLo);
    const double logHi = std::log(ratioHi);
    for (int attempt = 0; attempt < 10; ++attempt) {
        const double target = area * rng.uniform(scaleLo, scaleHi);
        const double aspect = std::exp(rng.uniform(logLo, logHi));
        // Python's round() is half to even; std::nearbyint in the default mode is too.
        const int w = int(std::nearbyint(std::sqrt(target * aspect)));
        const int h = int(std::nearbyint(std::sqrt(target / aspect)));
        if (w > 0 && w <= width && h > 0 && h <= height) {
            CropBox box;
            box.height = h;
            box.width = w;
            box.top = int(rng.index(height - h + 1));
            box.left = int(rng.index(width - w + 1));
            return box;
        }
    }
    const double inRatio = double(width) / height;
    CropBox box{0, 0, height, width};
    if (inRatio < ratioLo)
        box.height = int(std::nearbyint(width / ratioLo));
    else if (inRatio > ratioHi)
        box.width = int(std::nearbyint(height * ratioHi));
    box.top = (height - box.height) / 2;
    box.left = (width - box.width) / 2;
    return box;
}

ColorJitterParams drawColorJitter(SampleRng& rng, const ColorJitterStrength& s)
{
    ColorJitterParams p;
    p.apply = rng.chance(s.probability);
    // torch.randperm(4): a uniform permutation (Fisher-Yates).
    for (int i = 3; i > 0; --i)
        std::swap(p.order[std::size_t(i)], p.order[std::size_t(rng.index(i + 1))]);
    p.brightness = rng.uniform(std::max(0.0, 1 - s.brightness), 1 + s.brightness);
    p.contrast = rng.uniform(std::max(0.0, 1 - s.contrast), 1 + s.contrast);
    p.saturation = rng.uniform(std::max(0.0, 1 - s.saturation), 1 + s.saturation);
    p.hue = rng.uniform(-s.hue, s.hue);
    return p;
}

void adjustBrightness(RgbImage& image, double factor)
{
    const float f = float(factor);
    for (float& v : image.pixels)
        v = clamp01(v * f);
}

void adjustContrast(RgbImage& image, double factor)
{
    std::vector<float> gray;
    grayPlane(image, gray);
    const double sum = std::accumulate(gray.begin(), gray.end(), 0.0);
    const float mean = gray.empty() ? 0.0f : float(sum / double(gray.size()));
    const float f = float(factor);
    for (float& v : image.pixels)
        v = blend(v, mean, f);
}

void adjustSaturation(RgbImage& image, double factor)
{
    std::vector<float> gray;
    grayPlane(image, gray);
    const float f = float(factor);
    for (int c = 0; c < 3; ++c) {
        float* p = image.plane(c);
        for (std::size_t i = 0; i < gray.size(); ++i)
            p[i] = blend(p[i], gray[i], f);
    }
}

void adjustHue(RgbImage& image, double factor)
{
    // torchvision functional_tensor _rgb2hsv / _hsv2rgb, four pixels at a time (F4: each lane
    // computes torchvision's float expressions in its order, so the result is that of a
    // per-pixel loop to the bit). The two
    // fmod(·, 1) are exact subtractions here: h/6 + 1 lies in [5/6, 11/6] and h + shift in
    // (-1/2, 3/2) (a negative remainder gets + 1, as torchvision's % does).
    if (!(std::abs(factor) <= 0.5))
        throw core::InvalidArgument("hue factor", "must be in [-0.5, 0.5] (torchvision)");
    using I4 = std::int32_t __attribute__((vector_size(16)));
    const F4 zero{}, one = zero + 1.0f, shift = zero + float(factor);
    auto vmax = [](F4 a, F4 b) { return a < b ? b : a; }; // std::max
    auto vmin = [](F4 a, F4 b) { return b < a ? b : a; }; // std::min
    auto clamp = [&](F4 v) { return vmin(one, vmax(zero, v)); };
    auto hsv = [&](F4 r, F4 g, F4 b, F4& ro, F4& go, F4& bo) {
        const F4 maxc = vmax(r, vmax(g, b));
        const F4 minc = vmin(r, vmin(g, b));
        const auto equal = maxc == minc;
        const F4 cr = maxc - minc;
        const F4 s = cr / (equal ? one : maxc);
        const F4 divisor = equal ? one : cr;
        const F4 rc = (maxc - r) / divisor;
        const F4 gc = (maxc - g) / divisor;
        const F4 bc = (maxc - b) / divisor;
        const F4 h0 = maxc == r ? bc - gc : (maxc == g ? 2.0f + rc - bc : 4.0f + gc - rc);
        F4 h = h0 / 6.0f + 1.0f;
        h = h >= one ? h - 1.0f : h;
        h = h + shift;
        h = h < zero ? h + 1.0f : (h >= one ? h - 1.0f : h);
        const F4 h6 = h * 6.0f;
        const I4 whole = __builtin_convertvector(h6, I4); // h6 >= 0: truncation is floor
        const F4 f = h6 - __builtin_convertvector(whole, F4);
        const I4 sector = whole == 6 ? I4{} : whole;
        const F4 v = maxc;
        const F4 p = clamp(v * (1.0f - s));
        const F4 q = clamp(v * (1.0f - s * f));
        const F4 t = clamp(v * (1.0f - s * (1.0f - f)));
        // Sector 0..5: (v,t,p) (q,v,p) (p,v,t) (p,q,v) (t,p,v) (v,p,q).
        ro = sector == 0 || sector == 5 ? v : (sector == 1 ? q : (sector == 4 ? t : p));
        go = sector == 1 || sector == 2 ? v : (sector == 0 ? t : (sector == 3 ? q : p));
        bo = sector == 3 || sector == 4 ? v : (sector == 2 ? t : (sector == 5 ? q : p));
    };
    float* planes[3] = {image.plane(0), image.plane(1), image.plane(2)};
    auto group = [&](std::size_t i, std::size_t lanes) {
        F4 in[3] = {}, out[3];
        for (int c = 0; c < 3; ++c)
            std::memcpy(&in[c], planes[c] + i, lanes * sizeof(float));
        hsv(in[0], in[1], in[2], out[0], out[1], out[2]);
        for (int c = 0; c < 3; ++c)
            std::memcpy(planes[c] + i, &out[c], lanes * sizeof(float));
    };
    const std::size_t n = image.planeSize();
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4)
        group(i, 4); // a constant size: the copies become plain vector loads and stores
    if (i < n)
        group(i, n - i); // the last, partial group through a zero-padded copy
}

void applyColorJitter(RgbImage& image, const ColorJitterParams& params)
{
    if (!params.apply)
        return;
    for (int op : params.order) {
        switch (op) {
        case 0:
            adjustBrightness(image, params.brightness);
            break;
        case 1:
            adjustContrast(image, params.contrast);
            break;
        case 2:
            adjustSaturation(image, params.saturation);
            break;
        default:
            adjustHue(image, params.hue);
            break;
        }
    }
}

void toGrayscale(RgbImage& image)
{
    std::vector<float> gray;
    grayPlane(image, gray);
    for (int c = 0; c < 3; ++c)
        std::copy(gray.begin(), gray.end(), image.plane(c));
}

void flipHorizontal(RgbImage& image)
{
    for (int c = 0; c < 3; ++c)
        for (int y = 0; y < image.height; ++y) {
            float* row = image.plane(c) + std::size_t(y) * image.width;
            std::reverse(row, row + image.width);
        }
}

int blurKernelSize(int imageSize) noexcept
{
    return int(0.1 * imageSize) + 1;
}

void gaussianBlur(RgbImage& image, int kernelSize, double sigma)
{
    // The reference's GaussianBlur uses radius = kernel_size // 2 and 2·radius + 1 taps.
    const int radius = kernelSize / 2;
    kernelSize = 2 * radius + 1;
    if (radius < 0 || image.width <= radius || image.height <= radius)
        throw core::InvalidArgument("blur", "the kernel must be smaller than the image");
    std::vector<float> weights(static_cast<std::size_t>(kernelSize));
    double total = 0;
    for (int k = -radius; k <= radius; ++k) {
        const double w = std::exp(-double(k) * k / (2 * sigma * sigma));
        weights[std::size_t(k + radius)] = float(w);
        total += w;
    }
    for (float& w : weights)
        w = float(w / total);
    const int W = image.width, H = image.height;
    // Padded row buffer for the horizontal pass, then a column pass over whole rows.
    std::vector<float> padded(std::size_t(W + 2 * radius));
    std::vector<float> tmp(std::size_t(W) * H);
    std::vector<const float*> taps(static_cast<std::size_t>(kernelSize));
    for (int c = 0; c < 3; ++c) {
        float* p = image.plane(c);
        for (int y = 0; y < H; ++y) {
            const float* row = p + std::size_t(y) * W;
            for (int x = -radius; x < W + radius; ++x)
                padded[std::size_t(x + radius)] = row[reflect(x, W)];
            for (int k = 0; k < kernelSize; ++k)
                taps[std::size_t(k)] = padded.data() + k;
            weightedSum(taps.data(), weights.data(), kernelSize, W,
                        tmp.data() + std::size_t(y) * W);
        }
        for (int y = 0; y < H; ++y) {
            for (int k = -radius; k <= radius; ++k)
                taps[std::size_t(k + radius)] = tmp.data() + std::size_t(reflect(y + k, H)) * W;
            weightedSum(taps.data(), weights.data(), kernelSize, W, p + std::size_t(y) * W);
        }
    }
}

void normalizeImageNet(RgbImage& image)
{
    for (int c = 0; c < 3; ++c) {
        float* p = image.plane(c);
        const float mean = kMean[std::size_t(c)];
        const float inv = 1.0f / kStd[std::size_t(c)];
        for (std::size_t i = 0; i < image.planeSize(); ++i)
            p[i] = (p[i] - mean) * inv;
    }
}

void writeNormalized(const RgbImage& image, float* out)
{
    for (int c = 0; c < 3; ++c) {
        const float* p = image.plane(c);
        const float mean = kMean[std::size_t(c)];
        const float inv = 1.0f / kStd[std::size_t(c)];
        float* o = out + std::size_t(c) * image.planeSize();
        for (std::size_t i = 0; i < image.planeSize(); ++i)
            o[i] = (p[i] - mean) * inv;
    }
}

SimClrParams drawSimClrParams(int width, int height, SampleRng& rng, bool allowFlip)
{
    SimClrParams p;
    p.crop = drawResizedCrop(width, height, rng);
    p.flip = allowFlip && rng.chance(0.5);
    p.jitter = drawColorJitter(rng);
    p.grayscale = rng.chance(0.2);
    p.sigma = rng.uniform(0.1, 2.0);
    return p;
}

void simClrTransform(const cv::Mat& rgb8, const SimClrParams& p, int size, float* out)
{
    const cv::Mat region = rgb8(cv::Rect(p.crop.left, p.crop.top, p.crop.width, p.crop.height));
    RgbImage image =
        toRgbImage(core::pillowResize(region, cv::Size(size, size), core::PillowFilter::Bilinear));
    if (p.flip)
        flipHorizontal(image);
    applyColorJitter(image, p.jitter);
    if (p.grayscale)
        toGrayscale(image);
    gaussianBlur(image, blurKernelSize(size), p.sigma);
    writeNormalized(image, out);
}

TcnParams drawTcnParams(int width, int height, SampleRng& rng)
{
    TcnParams p;
    p.jitter = drawColorJitter(rng);
    p.crop = drawResizedCrop(width, height, rng);
    return p;
}

void tcnTransform(const cv::Mat& rgb8, const TcnParams& p, int size, float* out)
{
    RgbImage image = toRgbImage(rgb8);
    applyColorJitter(image, p.jitter);
    writeNormalized(resizeBicubic(image, p.crop, size), out);
}

void plainTransform(const cv::Mat& rgb8, int size, float* out)
{
    if (rgb8.cols == size && rgb8.rows == size)
        return writeNormalized(toRgbImage(rgb8), out);
    writeNormalized(
        toRgbImage(core::pillowResize(rgb8, cv::Size(size, size), core::PillowFilter::Bilinear)),
        out);
}

RgbImage resizeBicubic(const RgbImage& image, const CropBox& box, int size)
{
    // Separable: horizontal taps into a box.height x size buffer, then vertical taps.
    struct Taps {
        std::array<int, 4> index;
        std::array<float, 4> weight;
    };
    auto taps = [size](int inSize, int offset) {
        std::vector<Taps> out(static_cast<std::size_t>(size));
        const float scale = float(inSize) / float(size);
        for (int x = 0; x < size; ++x) {
            const float real = (x + 0.5f) * scale - 0.5f;
            const float base = std::floor(real);
            const auto w = cubicWeights(real - base);
            for (int k = 0; k < 4; ++k) {
                out[std::size_t(x)].index[std::size_t(k)] =
                    offset + std::clamp(int(base) - 1 + k, 0, inSize - 1);
                out[std::size_t(x)].weight[std::size_t(k)] = w[std::size_t(k)];
            }
        }
        return out;
    };
    const std::vector<Taps> tx = taps(box.width, box.left);
    const std::vector<Taps> ty = taps(box.height, box.top);
    RgbImage out(size, size);
    std::vector<float> rows(std::size_t(box.height) * size);
    for (int c = 0; c < 3; ++c) {
        const float* src = image.plane(c);
        for (int y = 0; y < box.height; ++y) {
            const float* row = src + std::size_t(box.top + y) * image.width;
            for (int x = 0; x < size; ++x) {
                const Taps& t = tx[std::size_t(x)];
                rows[std::size_t(y) * size + x] =
                    t.weight[0] * row[t.index[0]] + t.weight[1] * row[t.index[1]] +
                    t.weight[2] * row[t.index[2]] + t.weight[3] * row[t.index[3]];
            }
        }
        float* dst = out.plane(c);
        for (int y = 0; y < size; ++y) {
            const Taps& t = ty[std::size_t(y)];
            for (int x = 0; x < size; ++x) {
                float acc = 0;
                for (int k = 0; k < 4; ++k)
                    acc += t.weight[std::size_t(k)] *
                           rows[std::size_t(t.index[std::size_t(k)] - box.top) * size + x];
                dst[std::size_t(y) * size + x] = acc;
            }
        }
    }
    return out;
}

} // namespace hp::ml
