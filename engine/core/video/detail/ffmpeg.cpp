// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/detail/ffmpeg.h"

#include "core/base/log.h"

#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <new>

namespace hp::core::detail {
namespace {

void ffmpegLog(void* avcl, int level, const char* format, va_list args)
{
    if (level > AV_LOG_WARNING)
        return;
    char line[1024];
    int prefix = 1;
    va_list copy;
    va_copy(copy, args);
    av_log_format_line(avcl, level, format, copy, line, sizeof line, &prefix);
    va_end(copy);
    std::string_view text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
        text.remove_suffix(1);
    if (!text.empty())
        logMessage(LogLevel::Debug, "ffmpeg", text);
}

} // namespace

FramePtr allocFrame()
{
    FramePtr frame(av_frame_alloc());
    if (!frame)
        throw std::bad_alloc();
    return frame;
}

PacketPtr allocPacket()
{
    PacketPtr packet(av_packet_alloc());
    if (!packet)
        throw std::bad_alloc();
    return packet;
}

std::string avErrorText(int code)
{
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    if (av_strerror(code, text, sizeof text) < 0)
        std::snprintf(text, sizeof text, "FFmpeg error %d", code);
    return text;
}

void installFfmpegLogHandler()
{
    static std::once_flag once;
    std::call_once(once, [] { av_log_set_callback(ffmpegLog); });
}

} // namespace hp::core::detail
