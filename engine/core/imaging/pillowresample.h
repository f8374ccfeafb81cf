// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace hp::core {

/// Pillow's resampling filters (PIL.Image.Resampling). `Lanczos` is also Pillow's `ANTIALIAS`
/// (the same constant in every Pillow since 2.7).
enum class PillowFilter { Nearest, Box, Bilinear, Hamming, Bicubic, Lanczos };

/// Pillow's `Image.resize(size, filter)` on an 8-bit L (CV_8UC1) or RGB (CV_8UC3) image, bit for
/// bit (reference.md §0 "Resampling matters"; docs/evaluation.md has the derivation):
/// * convolution filters (ImagingResample): per output pixel the filter is centred at
///   (x + 0.5)·scale, its support is the filter's support times max(scale, 1) (so a downscale
///   antialiases), the weights are normalised to sum 1 and quantised to 22-bit fixed point;
///   a horizontal pass into an 8-bit intermediate comes first, then the vertical pass; each pass
///   rounds and clips to 0..255;
/// * `Nearest` (ImagingScaleAffine): source index (int)((x + 0.5)·scale) with the position
///   accumulated in double as Pillow does.
/// A same-size resize returns a copy. Channels of an RGB image are resampled independently.
///
/// Throws InvalidArgument for another type or a size below 1x1. Thread-safe.
cv::Mat pillowResize(const cv::Mat& src, cv::Size size, PillowFilter filter);

/// pillowResize for many images in a row (the crops of a video), bit for bit the same: the
/// filter coefficients of the most recently used axes (input size, output size, filter) are
/// kept, so a crop of a size seen before computes no coefficients (Lanczos: two `sin` per tap),
/// and the working buffers are reused, so it allocates nothing once warm. The output is
/// written in place, e.g. straight into a slot of a strip image. Memory: the kept coefficients
/// (output size x taps x 4 bytes per axis, 9 KiB for 181 -> 128 Lanczos) plus buffers of the
/// largest image seen. Not thread-safe: use one per thread.
class PillowResizer {
public:
    /// Keeps the kernels of up to `cachedAxes` axes (at least 2), dropping the least recently
    /// used.
    explicit PillowResizer(std::size_t cachedAxes = 64);
    PillowResizer(const PillowResizer&) = delete;
    PillowResizer& operator=(const PillowResizer&) = delete;
    ~PillowResizer();

    /// pillowResize(src, dst.size(), filter) written into `dst`, which must already have its
    /// size and src's type and may be a view into a larger image (src may be a view too; the
    /// two must not overlap). Throws InvalidArgument like pillowResize, or when the types
    /// differ.
    void resize(const cv::Mat& src, cv::Mat& dst, PillowFilter filter);

private:
    struct State;
    std::unique_ptr<State> m_state;
};

/// The source index Pillow's NEAREST resize reads for each destination index along one axis of
/// `inSize` -> `outSize` (e.g. 1920 -> 384 reads 2, 7, 12, ...). Throws InvalidArgument when a
/// size is below 1.
std::vector<int> pillowNearestIndices(int inSize, int outSize);

/// The source index torch's `F.interpolate(mode='nearest')` reads for each destination index:
/// min(floor(x·scale), inSize-1) with scale = inSize/outSize in float32 and no half-pixel
/// offset (e.g. 640 -> 256 reads 0, 2, 5, 7, ...). Throws InvalidArgument when a size is below 1.
std::vector<int> torchNearestIndices(int inSize, int outSize);

/// Pillow's `Image.crop((left, top, right, bottom))`: the box is rounded with Python's round()
/// (half to even) and the parts outside the image are filled with 0. Any 8-bit type. A box
/// with right < left (or bottom < top) gives an empty dimension, as in Pillow.
cv::Mat pillowCrop(const cv::Mat& src, double left, double top, double right, double bottom);

/// The pixels pillowCrop cuts for a box: its corners rounded half to even, an inverted side
/// giving an empty dimension; it may reach outside the image. Throws InvalidArgument when a
/// value is not finite (or beyond 1e9).
cv::Rect pillowCropRect(double left, double top, double right, double bottom);

/// pillowCrop of `rect` into `out`, reusing its buffer when it already has the size and type.
void pillowCrop(const cv::Mat& src, const cv::Rect& rect, cv::Mat& out);

} // namespace hp::core
