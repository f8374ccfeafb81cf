// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>

namespace hp::core {

/// Encodes an 8-bit single-channel image as a PNG of colour type 0 (greyscale, bit depth 8,
/// not interlaced, no ancillary chunks), the form of the released EPIC-ROI masks. Each row
/// is filtered with None or Up, whichever is smaller by the usual sum-of-magnitudes rule, and
/// the data is deflated with libdeflate at `level` (1..12). Throws InvalidArgument for another
/// image type or an empty image. Thread-safe.
std::string encodeGreyPng(const cv::Mat& image, int level = 6);

} // namespace hp::core
