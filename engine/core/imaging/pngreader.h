// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

namespace hp::core {

/// Decodes an 8-bit, non-interlaced PNG: greyscale (CV_8UC1), grey + alpha (CV_8UC2), RGB
/// (CV_8UC3) or RGBA (CV_8UC4), with the channels in file order (RGB, not OpenCV's BGR) and the
/// stored sample values as they are (no gamma or colour conversion, as Pillow loads them).
///
/// Fast on purpose (the evaluation suite reads thousands of 1920x1080 masks): one whole-buffer
/// inflate (libdeflate) instead of zlib's streaming one, about 20x faster on mask PNGs.
/// Memory: the file plus the decoded image; a header claiming more than `maxBytes` decoded
/// bytes is refused before anything is allocated.
///
/// Throws FileError naming `path` and the problem (not a PNG, truncated at byte N, CRC error in
/// chunk X, unsupported bit depth/colour type/interlacing, corrupt or short image data, bad row
/// filter). Thread-safe (no shared state).
cv::Mat readPng(const std::filesystem::path& path, std::uint64_t maxBytes = std::uint64_t(1) << 30);

/// readPng() into `image`, reusing its buffer when the size and type match (a loop over
/// same-sized files then allocates nothing). Same failures; `image` is unspecified after one.
void readPng(const std::filesystem::path& path, cv::Mat& image,
             std::uint64_t maxBytes = std::uint64_t(1) << 30);

/// readPng() on bytes already in memory; `path` only names the data in error messages.
cv::Mat decodePng(std::span<const std::byte> bytes, const std::filesystem::path& path,
                  std::uint64_t maxBytes = std::uint64_t(1) << 30);
void decodePng(std::span<const std::byte> bytes, const std::filesystem::path& path, cv::Mat& image,
               std::uint64_t maxBytes = std::uint64_t(1) << 30);

} // namespace hp::core
