// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

namespace hp::core {

/// Pillow's `ImageFilter.GaussianBlur(radius)` on an 8-bit L (CV_8UC1) or RGB (CV_8UC3) image,
/// bit for bit. Pillow approximates a Gaussian of standard deviation `radius` by three passes of
/// an extended box blur (Gwosdek et al. 2011) whose fractional radius is
/// pillowGaussianBoxRadius(radius, 3); see pillowBoxBlur() for one pass. Edges repeat the border
/// pixel. Throws InvalidArgument for another type or a negative or non-finite radius.
/// Thread-safe.
cv::Mat pillowGaussianBlur(const cv::Mat& src, float radius);

/// Pillow's ImagingBoxBlur: `passes` horizontal passes, then `passes` vertical ones, each
/// rounding to 8 bits. One pass at fractional radius r = l + a (l = floor(r)) replaces each
/// pixel by (Σ_{|i|<=l} p[x+i]·w + (p[x-l-1] + p[x+l+1])·f + 2^23) >> 24 with
/// w = floor(2^24 / (2r + 1)) (computed in float32) and f = (2^24 - (2l + 1)·w) / 2, indices
/// clamped to the image. `ImageFilter.BoxBlur(r)` is one pass. Throws like pillowGaussianBlur().
cv::Mat pillowBoxBlur(const cv::Mat& src, float radius, int passes = 1);

/// The extended-box radius Pillow uses for a Gaussian of standard deviation `sigma` made of
/// `passes` box passes, in Pillow's float32 arithmetic (σ = 5 -> 4.45, σ = 25 -> 24.49).
float pillowGaussianBoxRadius(float sigma, int passes);

} // namespace hp::core
