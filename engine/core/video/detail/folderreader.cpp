// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/detail/folderreader.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace fs = std::filesystem;

namespace hp::core::detail {
namespace {

constexpr std::string_view kPrefix = "frame_";
constexpr std::size_t kDigits = 10;
/// A frame image larger than this is refused rather than read into memory.
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(256) << 20;

std::string frameName(std::int64_t number, std::string_view extension)
{
    char digits[32];
    std::snprintf(digits, sizeof digits, "%010lld", static_cast<long long>(number));
    return str(kPrefix, digits, extension);
}

/// The frame number of an EPIC frame file name and its extension, or 0 for other names.
std::int64_t frameNumber(std::string_view name, std::string& extension)
{
    if (!startsWith(name, kPrefix) || name.size() < kPrefix.size() + kDigits + 4)
        return 0;
    const std::string_view digits = name.substr(kPrefix.size(), kDigits);
    const std::string_view rest = name.substr(kPrefix.size() + kDigits);
    if (rest != ".jpg" && rest != ".png")
        return 0;
    std::int64_t number = 0;
    for (const char c : digits) {
        if (c < '0' || c > '9')
            return 0;
        number = number * 10 + (c - '0');
    }
    extension = std::string(rest);
    return number;
}

void decodeInto(const fs::path& file, std::string& bytes, cv::Mat& out)
{
    bytes = readFile(file, kMaxImageBytes);
    const cv::Mat encoded(1, int(bytes.size()), CV_8UC1, bytes.data());
    // imdecode leaves its output as it was when it cannot read the header (garbage, a wrong
    // signature), so decoding into a reused buffer would hide the damage behind the previous
    // frame.
    out.release();
    cv::imdecode(encoded, cv::IMREAD_COLOR, &out);
    if (out.empty())
        throw FileError(file, "cannot decode the image (damaged, or not a JPEG/PNG)");
}

} // namespace

std::unique_ptr<FrameFolderReader> FrameFolderReader::open(const fs::path& folder,
                                                           const VideoOpenOptions& options)
{
    std::vector<std::int64_t> numbers;
    std::string extension;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        if (options.feedback && numbers.size() % 4096 == 0)
            options.feedback->throwIfCanceled();
        std::string fileExtension;
        const std::int64_t number = frameNumber(it->path().filename().native(), fileExtension);
        if (number == 0)
            continue;
        if (!extension.empty() && fileExtension != extension)
            throw FileError(folder, str("mixes ", extension, " and ", fileExtension,
                                        " frames; use one image format"));
        extension = fileExtension;
        numbers.push_back(number);
    }
    if (ec)
        throw FileError(folder, "cannot list the folder: " + ec.message());
    if (numbers.empty())
        throw FileError(folder, "no video frames in it (expected frame_0000000001.jpg, ...)");
    std::sort(numbers.begin(), numbers.end());
    for (std::size_t i = 0; i < numbers.size(); ++i) {
        const auto expected = std::int64_t(i) + 1;
        if (numbers[i] != expected)
            throw FileError(folder,
                            str("frame folder has a gap: ", frameName(expected, extension),
                                " is missing (", numbers.size(), " frames up to ",
                                frameName(numbers.back(), extension), "; numbering starts at 1)"));
    }

    VideoInfo info;
    info.isFrameFolder = true;
    info.codec = extension == ".png" ? "png" : "jpeg";
    info.frameCount = std::int64_t(numbers.size());
    info.fpsNumerator = options.frameFolderFpsNumerator;
    info.fpsDenominator = options.frameFolderFpsDenominator;
    info.fps = double(info.fpsNumerator) / info.fpsDenominator;
    info.durationSeconds = double(info.frameCount) / info.fps;
    cv::Mat first;
    std::string bytes;
    decodeInto(folder / frameName(1, extension), bytes, first);
    info.width = first.cols;
    info.height = first.rows;
    return std::unique_ptr<FrameFolderReader>(
        new FrameFolderReader(folder, std::move(info), std::move(extension)));
}

FrameFolderReader::FrameFolderReader(fs::path folder, VideoInfo info, std::string extension)
    : VideoReader(std::move(folder), std::move(info))
    , m_extension(std::move(extension))
{
}

fs::path FrameFolderReader::framePath(std::int64_t index) const
{
    return path() / frameName(index + 1, m_extension);
}

void FrameFolderReader::readFrame(std::int64_t index, cv::Mat& out, Access)
{
    const fs::path file = framePath(index);
    decodeInto(file, m_bytes, out);
    if (out.cols != info().width || out.rows != info().height)
        throw FileError(file, str("is ", out.cols, "x", out.rows, ", the folder's frames are ",
                                  info().width, "x", info().height));
}

double FrameFolderReader::timeOf(std::int64_t index) const
{
    return double(index) / info().fps;
}

} // namespace hp::core::detail
