// SPDX-License-Identifier: GPL-3.0-or-later
// Reading a sorted set of frames of one video, sequentially where they are close together.
// Torch-free.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>

namespace hp::core {
class Feedback;
struct VideoInfo;
} // namespace hp::core

namespace hp::ml::detail {

/// Calls `onFrame(index, rgb)` for each of `indices` (ascending, 0-based) of the video file or
/// frame folder `media`, the frame converted to RGB and resized to `size` (INTER_AREA; no
/// resize when it already has that size or `size` is empty). Frames less than 64 apart are
/// decoded forward, farther ones reached by a seek. Polls `feedback` per frame (progress is
/// the caller's). Returns the video's info. Throws core::FileError naming the file for an
/// unreadable video or an index beyond its end, CanceledError.
core::VideoInfo readFrames(const std::filesystem::path& media,
                           std::span<const std::int64_t> indices, cv::Size size,
                           core::Feedback& feedback,
                           const std::function<void(std::int64_t, const cv::Mat&)>& onFrame);

} // namespace hp::ml::detail
