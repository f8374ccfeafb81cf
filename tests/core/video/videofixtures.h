// SPDX-License-Identifier: GPL-3.0-or-later
// Small generated videos for the video tests: TestPattern frames, so every decoded picture
// carries the number it should have.
#pragma once

#include "core/video/testpattern.h"
#include "core/video/videowriter.h"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace hp::test {

/// Writes `frames` pattern frames to `file`; `ptsOf(k)` gives frame k's time in frame
/// periods (identity for constant rate).
template <typename PtsOf>
void writePatternVideo(const std::filesystem::path& file, int width, int height, int frames,
                       const core::VideoWriterOptions& options, PtsOf ptsOf)
{
    const core::TestPattern pattern(width, height);
    core::VideoWriter writer(file, width, height, options);
    for (int k = 0; k < frames; ++k)
        writer.write(pattern.frame(k), ptsOf(k));
    writer.finish();
}

inline void writePatternVideo(const std::filesystem::path& file, int width, int height, int frames,
                              const core::VideoWriterOptions& options)
{
    writePatternVideo(file, width, height, frames, options, [](int k) { return k; });
}

/// An EPIC frame folder frame_0000000001.<ext> ... of `frames` pattern frames.
inline void writePatternFolder(const std::filesystem::path& folder, int width, int height,
                               int frames, const std::string& extension = ".png")
{
    std::filesystem::create_directories(folder);
    const core::TestPattern pattern(width, height);
    for (int k = 0; k < frames; ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "frame_%010d%s", k + 1, extension.c_str());
        cv::imwrite((folder / name).string(), pattern.frame(k));
    }
}

inline std::string readBytes(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void writeBytes(const std::filesystem::path& file, const std::string& bytes)
{
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

} // namespace hp::test
