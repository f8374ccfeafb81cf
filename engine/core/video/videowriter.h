// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace cv {
class Mat;
}

namespace hp::core {

/// Codec of a written video. H.264 (libx264) is the default and what `.mp4` files get;
/// MPEG-4 part 2 exists for `.avi` fixtures of the older kind.
enum class VideoCodec { H264, Mpeg4 };

/// How VideoWriter encodes. Frame rate is a fraction so NTSC rates are exact
/// (59.94 fps = 60000/1001).
struct VideoWriterOptions {
    int fpsNumerator = 30;
    int fpsDenominator = 1;
    /// Largest distance between keyframes in frames (x264 `keyint`).
    int gopSize = 250;
    /// Consecutive B-frames (0 disables them; H.264 uses a B-pyramid when >= 2).
    int maxBFrames = 2;
    /// H.264 only: open GOPs (non-IDR keyframes whose leading B-frames reference the
    /// previous GOP). Off gives closed GOPs, the x264 default.
    bool openGop = false;
    /// H.264 only: let x264 insert extra keyframes at scene cuts. Off keeps keyframes exactly
    /// every `gopSize` frames, which long-GOP test fixtures need.
    bool sceneCut = false;
    /// Quality: x264 CRF (0 lossless .. 51) for H.264, qscale (1 best .. 31) for MPEG-4.
    int quality = 18;
    /// x264 speed preset ("ultrafast" .. "veryslow").
    std::string preset = "veryfast";
    VideoCodec codec = VideoCodec::H264;
    /// Encoder threads; 0 lets the encoder choose.
    int threads = 0;
};

/// Encodes BGR frames into a video file (container from the extension: .mp4, .mkv, .avi).
/// Pixels are stored as YUV 4:2:0 (BT.601, limited range, tagged so); H.264 switches to
/// 4:4:4 when the width or height is odd, because 4:2:0 H.264 needs even sizes.
///
/// The file appears complete or not at all: frames go to a temp file beside the target,
/// finish() flushes the encoder, writes the trailer and renames it into place; destroying an
/// unfinished writer deletes the temp file. Not thread-safe; use one writer per thread.
class VideoWriter {
public:
    /// Opens the encoder for `width` x `height` frames (pixels, both >= 1, at most 16384).
    /// Throws InvalidArgument for bad sizes or options and FileError naming `file` when the
    /// container or encoder cannot be set up or the temp file cannot be created.
    VideoWriter(const std::filesystem::path& file, int width, int height,
                const VideoWriterOptions& options = {});
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;
    ~VideoWriter();

    /// Appends one frame (CV_8UC3 BGR, exactly width x height; any row stride) shown
    /// one frame period after the previous one. Throws InvalidArgument for a wrong frame and
    /// FileError when encoding or writing fails.
    void write(const cv::Mat& bgr);
    /// Appends one frame at presentation time `pts`, counted in frame periods
    /// (fpsDenominator / fpsNumerator seconds) and strictly increasing; gaps give a
    /// variable-frame-rate file.
    void write(const cv::Mat& bgr, std::int64_t pts);
    /// Flushes the encoder, writes the trailer and moves the file into place. Throws
    /// FileError; calling it twice or writing afterwards throws InvalidArgument.
    void finish();

    std::int64_t framesWritten() const noexcept;
    const std::filesystem::path& file() const noexcept;

private:
    struct State;
    std::unique_ptr<State> m_state;
};

} // namespace hp::core
