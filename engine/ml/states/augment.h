// SPDX-License-Identifier: GPL-3.0-or-later
// The augmentations of the state-feature methods (reference.md §3.3, §3.7), parameter by
// parameter: each is split into drawing its random parameters (testable as statistics) and
// applying them (testable on known images). Torch-free; images are small float RGB planes.
#pragma once

#include "ml/states/samplerng.h"

#include <opencv2/core/mat.hpp>

#include <array>
#include <vector>

namespace hp::ml {

/// RGB in [0, 1], three planes (R, G, B) of height x width, like a torch CHW tensor.
struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<float> pixels; ///< 3 * height * width

    RgbImage() = default;
    RgbImage(int w, int h)
        : width(w)
        , height(h)
        , pixels(std::size_t(3) * std::size_t(w) * std::size_t(h))
    {
    }
    float* plane(int c) noexcept { return pixels.data() + std::size_t(c) * width * height; }
    const float* plane(int c) const noexcept
    {
        return pixels.data() + std::size_t(c) * width * height;
    }
    std::size_t planeSize() const noexcept { return std::size_t(width) * height; }
};

/// 8-bit RGB (CV_8UC3, R first) to RgbImage / back (for tests and previews).
RgbImage toRgbImage(const cv::Mat& rgb8);
cv::Mat toMat8(const RgbImage& image);

/// A crop inside an image, torchvision's (i, j, h, w) = (top, left, height, width).
struct CropBox {
    int top = 0;
    int left = 0;
    int height = 0;
    int width = 0;
};

/// torchvision `RandomResizedCrop.get_params(img, scale, ratio)`: up to 10 tries of area
/// fraction ~ U(scale) and aspect ~ exp(U(log ratio)), w = round(sqrt(a·r)), h =
/// round(sqrt(a/r)), accepted when it fits, placed uniformly; else the central crop of the
/// clamped aspect. Reference §3.3: scale (0.5, 1), ratio (3/4, 4/3).
CropBox drawResizedCrop(int width, int height, SampleRng& rng, double scaleLo = 0.5,
                        double scaleHi = 1.0, double ratioLo = 3.0 / 4.0,
                        double ratioHi = 4.0 / 3.0);

/// One `RandomApply([ColorJitter(b, c, s, h)], p)` draw (torchvision ColorJitter.get_params):
/// brightness, contrast and saturation factors ~ U(max(0, 1-x), 1+x), hue ~ U(-h, h), and a
/// random order of the four operations (a permutation of 0 brightness, 1 contrast,
/// 2 saturation, 3 hue).
struct ColorJitterParams {
    bool apply = false;
    std::array<int, 4> order{0, 1, 2, 3};
    double brightness = 1;
    double contrast = 1;
    double saturation = 1;
    double hue = 0;
};

struct ColorJitterStrength {
    double brightness = 0.8;
    double contrast = 0.8;
    double saturation = 0.8;
    double hue = 0.2;
    double probability = 0.8;
};

ColorJitterParams drawColorJitter(SampleRng& rng, const ColorJitterStrength& strength = {});

/// torchvision tensor semantics, each result clamped to [0, 1]:
/// brightness blends with black, contrast with the mean of the grayscale image, saturation
/// with the grayscale image (gray = 0.2989 R + 0.587 G + 0.114 B); hue rotates H in HSV by
/// `factor` (mod 1). In place.
void adjustBrightness(RgbImage& image, double factor);
void adjustContrast(RgbImage& image, double factor);
void adjustSaturation(RgbImage& image, double factor);
void adjustHue(RgbImage& image, double factor);
/// Applies the four operations in `params.order` when `params.apply`.
void applyColorJitter(RgbImage& image, const ColorJitterParams& params);
/// RandomGrayscale's output: the gray value in all three channels.
void toGrayscale(RgbImage& image);
void flipHorizontal(RgbImage& image);

/// Kernel size of the SimCLR blur for output size S: int(0.1·S) + 1 (13 at 128, §3.3).
int blurKernelSize(int imageSize) noexcept;
/// Separable Gaussian blur of radius r = kernelSize // 2 (2r + 1 taps, weights exp(-x²/2σ²)
/// normalised to 1) with reflection padding (d c b | a b c d | c b a), as the reference's
/// GaussianBlur does with ReflectionPad2d. In place; needs width, height > r.
void gaussianBlur(RgbImage& image, int kernelSize, double sigma);

/// ImageNet normalisation, in place: (x - mean) / std per channel (reference §0).
void normalizeImageNet(RgbImage& image);
/// Copies the normalised planes of `image` to `out` (3 * height * width floats).
void writeNormalized(const RgbImage& image, float* out);

/// All random parameters of one `get_simclr_transform(s=1)` (§3.3), in application order:
/// RandomResizedCrop(S, scale (0.5,1), ratio (3/4,4/3), bilinear) -> RandomHorizontalFlip(0.5)
/// -> RandomApply(ColorJitter(0.8,0.8,0.8,0.2), 0.8) -> RandomGrayscale(0.2) ->
/// GaussianBlur(kernel int(0.1·S)+1, σ ~ U(0.1, 2.0), always) -> normalise.
struct SimClrParams {
    CropBox crop;
    bool flip = false;
    ColorJitterParams jitter;
    bool grayscale = false;
    double sigma = 1;
};

/// Draws every parameter for a crop of width x height; `allowFlip` false for OHC (§3.3).
SimClrParams drawSimClrParams(int width, int height, SampleRng& rng, bool allowFlip = true);

/// The SimCLR transform of an 8-bit RGB crop with `params`: the crop box is resized to
/// `size` x `size` with Pillow's bilinear filter (the reference transforms PIL images), then
/// the float operations follow. Writes 3 * size * size normalised floats to `out`.
void simClrTransform(const cv::Mat& rgb8, const SimClrParams& params, int size, float* out);

/// TCN's per-frame train transform (§3.7): ToTensor -> RandomApply(ColorJitter(0.8,0.8,0.8,
/// 0.2), 0.8) -> RandomResizedCrop(S, scale (0.5,1), bicubic, on the tensor) -> normalise.
struct TcnParams {
    ColorJitterParams jitter;
    CropBox crop;
};
TcnParams drawTcnParams(int width, int height, SampleRng& rng);
void tcnTransform(const cv::Mat& rgb8, const TcnParams& params, int size, float* out);

/// Evaluation input (§4.2, §8): Pillow-bilinear resize to size x size (none when the crop
/// already has that size), to [0,1], ImageNet normalisation. Writes 3 * size * size floats.
void plainTransform(const cv::Mat& rgb8, int size, float* out);

/// torch `F.interpolate(mode='bicubic', align_corners=False)` of the `box` of `image` to
/// size x size (A = -0.75, clamped borders, no antialias, values not clamped).
RgbImage resizeBicubic(const RgbImage& image, const CropBox& box, int size);

} // namespace hp::ml
