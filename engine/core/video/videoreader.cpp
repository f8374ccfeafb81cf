// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/videoreader.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/video/detail/filereader.h"
#include "core/video/detail/folderreader.h"

#include <opencv2/core.hpp>

namespace fs = std::filesystem;

namespace hp::core {

std::unique_ptr<VideoReader> VideoReader::open(const fs::path& fileOrFrameFolder,
                                               const VideoOpenOptions& options)
{
    if (options.decodedCacheFrames < 0)
        throw InvalidArgument("decoded cache frames",
                              str(options.decodedCacheFrames, " must not be negative"));
    for (const int threads : {options.decoderThreads, options.seekDecoderThreads})
        if (threads < 0 || threads > 64)
            throw InvalidArgument("decoder threads", str(threads, " is outside 0..64"));
    if (options.frameFolderFpsNumerator < 1 || options.frameFolderFpsDenominator < 1)
        throw InvalidArgument("frame folder fps", str(options.frameFolderFpsNumerator, "/",
                                                      options.frameFolderFpsDenominator,
                                                      " is not a positive fraction"));
    std::error_code ec;
    const fs::file_status status = fs::status(fileOrFrameFolder, ec);
    if (ec || !fs::exists(status))
        throw FileError(fileOrFrameFolder, "no such file or folder");
    if (fs::is_directory(status))
        return detail::FrameFolderReader::open(fileOrFrameFolder, options);
    if (!fs::is_regular_file(status))
        throw FileError(fileOrFrameFolder, "not a regular file");
    return detail::FileVideoReader::open(fileOrFrameFolder, options);
}

VideoReader::VideoReader(fs::path path, VideoInfo info)
    : m_path(std::move(path))
    , m_info(std::move(info))
{
}

VideoReader::~VideoReader() = default;

cv::Mat VideoReader::frame(std::int64_t index)
{
    cv::Mat out;
    frame(index, out);
    return out;
}

void VideoReader::frame(std::int64_t index, cv::Mat& out)
{
    checkIndex(index, m_info.frameCount);
    readFrame(index, out, Access::Random);
}

bool VideoReader::readNext(cv::Mat& out)
{
    if (m_position >= m_info.frameCount)
        return false;
    readFrame(m_position, out, Access::Sequential);
    ++m_position;
    return true;
}

bool VideoReader::skipNext()
{
    if (m_position >= m_info.frameCount)
        return false;
    skipFrame(m_position);
    ++m_position;
    return true;
}

void VideoReader::seek(std::int64_t index)
{
    checkIndex(index, m_info.frameCount + 1);
    m_position = index;
}

double VideoReader::frameTime(std::int64_t index) const
{
    checkIndex(index, m_info.frameCount);
    return timeOf(index);
}

std::int64_t VideoReader::decodeFrom(std::int64_t index) const
{
    checkIndex(index, m_info.frameCount);
    return firstDecodedFor(index);
}

void VideoReader::checkIndex(std::int64_t index, std::int64_t end) const
{
    if (index < 0 || index >= end)
        throw InvalidArgument("frame index",
                              str(index, " is outside 0..", end - 1, " of ", m_path.string()));
}

VideoInfo probeVideo(const fs::path& fileOrFrameFolder, const VideoOpenOptions& options)
{
    return VideoReader::open(fileOrFrameFolder, options)->info();
}

} // namespace hp::core
