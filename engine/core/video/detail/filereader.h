// SPDX-License-Identifier: GPL-3.0-or-later
// Private to engine/core/video: VideoReader over a file FFmpeg can demux.
#pragma once

#include "core/video/detail/ffmpeg.h"
#include "core/video/detail/packetindex.h"
#include "core/video/lrucache.h"
#include "core/video/videoreader.h"

#include <memory>

namespace hp::core::detail {

/// Decodes frames by presentation index: serves the decoded-frame cache, decodes forward when
/// the target is near ahead, otherwise seeks to the target's keyframe and decodes forward.
class FileVideoReader final : public VideoReader {
public:
    /// Opens `file`, loading or building its packet index. Throws FileError or CanceledError.
    static std::unique_ptr<FileVideoReader> open(const std::filesystem::path& file,
                                                 const VideoOpenOptions& options);

    VideoReaderStats stats() const override { return m_stats; }

protected:
    void readFrame(std::int64_t index, cv::Mat& out, Access access) override;
    void skipFrame(std::int64_t index) override;
    double timeOf(std::int64_t index) const override;
    std::int64_t firstDecodedFor(std::int64_t index) const override;

private:
    /// A decoded frame shared with the cache (the pixel buffers are reference-counted).
    using SharedFrame = std::shared_ptr<AVFrame>;

    FileVideoReader(std::filesystem::path file, VideoInfo info, FormatInputPtr format,
                    const AVCodec* codec, CodecContextPtr sequentialDecoder, int stream,
                    PacketIndex index, const VideoOpenOptions& options, bool indexFromCache);

    /// The decoder for `access`, opened on first use.
    AVCodecContext* decoderFor(Access access);

    /// Frame `index` as decoded (from the cache or the decoder for `access`); valid until the
    /// next decode. Throws FileError when it cannot be decoded.
    const AVFrame& decodeFrame(std::int64_t index, Access access);
    bool shouldSeek(std::int64_t target) const;
    /// Seeks to `target`'s keyframe and starts a run on the decoder for `access`.
    void seekTo(std::int64_t target, Access access);
    /// Feeds packets until the decoder returns a frame of the current run; nullptr at end.
    AVFrame* decodeNext();
    /// Next packet of our stream into m_packet; false at end of file or on a read error.
    bool readPacket();
    /// Feeds one packet, letting the decoder skip it when it is a non-reference frame shown
    /// before m_skipBefore.
    void sendPacket();
    void convert(const AVFrame& frame, cv::Mat& out);
    /// Makes `out` a continuous BGR image of the frame size followed by kOutputSlack bytes,
    /// reusing its buffer only when this reader allocated it.
    void prepareOutput(cv::Mat& out) const;
    [[noreturn]] void missing(std::int64_t index, std::string_view why) const;

    FormatInputPtr m_format;
    const AVCodec* m_codec;
    /// Decoders by access, sharing the demuxer: [0] streams (readNext; frame threads),
    /// [1] seeks (frame(); one thread by default, since frame threads refill their pipeline
    /// after every seek). [1] stays empty when both thread counts are equal.
    CodecContextPtr m_decoders[2];
    int m_threads[2];                    ///< requested thread counts (0: FFmpeg's choice)
    AVCodecContext* m_decoder = nullptr; ///< the current run's decoder
    int m_stream;
    PacketIndex m_index;
    double m_timeBase;
    PacketPtr m_packet;
    FramePtr m_frame;
    SwsPtr m_sws;
    int m_swsWidth = 0;
    int m_swsHeight = 0;
    int m_swsFormat = -1;
    int m_swsColorspace = -1;
    int m_swsRange = -1;
    LruCache<SharedFrame> m_cache; ///< capacity and cost in frames
    VideoReaderStats m_stats;

    // The current decode run: frames from m_runStart on are valid output.
    bool m_runValid = false;
    std::int64_t m_runStart = 0;
    std::int64_t m_lastOutput = -1;
    /// Non-reference frames shown before this one are not decoded (nothing needs them).
    std::int64_t m_skipBefore = 0;
    bool m_havePending = false; ///< m_packet holds the first packet after a seek
    bool m_draining = false;    ///< end of input sent to the decoder
    bool m_ended = false;       ///< decoder fully drained
};

} // namespace hp::core::detail
