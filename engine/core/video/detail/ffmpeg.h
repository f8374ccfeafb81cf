// SPDX-License-Identifier: GPL-3.0-or-later
// Private to engine/core/video: RAII owners for the FFmpeg C objects and error text.
#pragma once

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <string>

namespace hp::core::detail {

struct FormatInputDeleter {
    void operator()(AVFormatContext* context) const noexcept { avformat_close_input(&context); }
};
struct CodecContextDeleter {
    void operator()(AVCodecContext* context) const noexcept { avcodec_free_context(&context); }
};
struct FrameDeleter {
    void operator()(AVFrame* frame) const noexcept { av_frame_free(&frame); }
};
struct PacketDeleter {
    void operator()(AVPacket* packet) const noexcept { av_packet_free(&packet); }
};
struct SwsDeleter {
    void operator()(SwsContext* context) const noexcept { sws_freeContext(context); }
};

using FormatInputPtr = std::unique_ptr<AVFormatContext, FormatInputDeleter>;
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

/// A new empty frame or packet; throws std::bad_alloc when FFmpeg cannot allocate.
FramePtr allocFrame();
PacketPtr allocPacket();

/// av_strerror as a std::string ("Invalid data found when processing input").
std::string avErrorText(int code);

/// Routes FFmpeg's own log lines to the engine log at Debug level (once per process), so
/// corrupt inputs do not spray the terminal; our errors carry the message that matters.
void installFfmpegLogHandler();

} // namespace hp::core::detail
