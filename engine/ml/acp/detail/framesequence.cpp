// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/detail/framesequence.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/video/videoreader.h"

#include <opencv2/imgproc.hpp>

namespace hp::ml::detail {

core::VideoInfo readFrames(const std::filesystem::path& media,
                           std::span<const std::int64_t> indices, cv::Size size,
                           core::Feedback& feedback,
                           const std::function<void(std::int64_t, const cv::Mat&)>& onFrame)
{
    const std::unique_ptr<core::VideoReader> reader = core::VideoReader::open(media);
    const core::VideoInfo info = reader->info();
    constexpr std::int64_t kForwardLimit = 64;
    cv::Mat bgr, rgb, resized;
    for (const std::int64_t index : indices) {
        feedback.throwIfCanceled();
        if (index < 0 || index >= info.frameCount)
            throw core::FileError(media, core::str("frame index ", index, " is beyond the ",
                                                   info.frameCount, " frames of the video"));
        if (index < reader->position() || index - reader->position() > kForwardLimit)
            reader->seek(index);
        while (reader->position() <= index)
            if (!reader->readNext(bgr))
                throw core::FileError(media, core::str("video ends before frame ", index));
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        if (!size.empty() && rgb.size() != size) {
            cv::resize(rgb, resized, size, 0, 0, cv::INTER_AREA);
            onFrame(index, resized);
        } else {
            onFrame(index, rgb);
        }
    }
    return info;
}

} // namespace hp::ml::detail
