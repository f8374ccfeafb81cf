// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/videowriter.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/video/detail/ffmpeg.h"

extern "C" {
#include <libavutil/opt.h>
}

#include <opencv2/core.hpp>

#include <algorithm>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::core {

using namespace detail;

namespace {

constexpr int kMaxFrameSide = 16384;

struct OutputContextDeleter {
    void operator()(AVFormatContext* context) const noexcept
    {
        if (context->pb)
            avio_closep(&context->pb);
        avformat_free_context(context);
    }
};
using OutputContextPtr = std::unique_ptr<AVFormatContext, OutputContextDeleter>;

fs::path tempPathFor(const fs::path& target)
{
    std::random_device rd;
    fs::path temp = target;
    temp += str(".tmp-", ::getpid(), "-", rd() % 1000000);
    return temp;
}

void validate(int width, int height, const VideoWriterOptions& options)
{
    if (width < 1 || height < 1 || width > kMaxFrameSide || height > kMaxFrameSide)
        throw InvalidArgument("video size",
                              str(width, "x", height, " is outside 1..", kMaxFrameSide));
    if (options.fpsNumerator < 1 || options.fpsDenominator < 1)
        throw InvalidArgument("fps", str(options.fpsNumerator, "/", options.fpsDenominator,
                                         " is not a positive fraction"));
    if (options.gopSize < 1)
        throw InvalidArgument("gop size", str(options.gopSize, " must be at least 1"));
    if (options.maxBFrames < 0 || options.maxBFrames > 16)
        throw InvalidArgument("B-frames", str(options.maxBFrames, " is outside 0..16"));
    if (options.threads < 0)
        throw InvalidArgument("threads", str(options.threads, " must not be negative"));
}

} // namespace

struct VideoWriter::State {
    fs::path target;
    fs::path temp;
    OutputContextPtr output;
    CodecContextPtr encoder;
    AVStream* stream = nullptr;
    SwsPtr sws;
    FramePtr frame;
    PacketPtr packet;
    int width = 0;
    int height = 0;
    std::int64_t nextPts = 0;
    std::int64_t written = 0;
    bool finished = false;

    ~State()
    {
        // Unfinished (failed or abandoned): close and remove the temp file.
        if (!finished && output && output->pb) {
            avio_closep(&output->pb);
            ::unlink(temp.c_str());
        }
    }

    [[noreturn]] void fail(const std::string& what, int code) const
    {
        throw FileError(target, str(what, ": ", avErrorText(code)));
    }

    /// Sends `input` (nullptr flushes) and writes every packet the encoder returns.
    void encode(AVFrame* input)
    {
        int rc = avcodec_send_frame(encoder.get(), input);
        if (rc < 0)
            fail("cannot encode frame", rc);
        for (;;) {
            rc = avcodec_receive_packet(encoder.get(), packet.get());
            if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF)
                return;
            if (rc < 0)
                fail("cannot encode frame", rc);
            av_packet_rescale_ts(packet.get(), encoder->time_base, stream->time_base);
            packet->stream_index = stream->index;
            rc = av_interleaved_write_frame(output.get(), packet.get());
            if (rc < 0)
                fail("cannot write packet", rc);
        }
    }
};

VideoWriter::VideoWriter(const fs::path& file, int width, int height,
                         const VideoWriterOptions& options)
    : m_state(std::make_unique<State>())
{
    validate(width, height, options);
    installFfmpegLogHandler();
    State& s = *m_state;
    s.target = file;
    s.width = width;
    s.height = height;

    AVFormatContext* output = nullptr;
    int rc = avformat_alloc_output_context2(&output, nullptr, nullptr, file.c_str());
    if (rc < 0 || !output)
        throw FileError(file, "no container format for this file name (use .mp4, .mkv or .avi)");
    s.output.reset(output);

    const bool h264 = options.codec == VideoCodec::H264;
    const AVCodec* codec =
        h264 ? avcodec_find_encoder_by_name("libx264") : avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    if (!codec)
        throw FileError(file, h264 ? "the libx264 encoder is not available in this FFmpeg"
                                   : "the MPEG-4 encoder is not available in this FFmpeg");
    s.encoder.reset(avcodec_alloc_context3(codec));
    if (!s.encoder)
        throw std::bad_alloc();
    AVCodecContext& enc = *s.encoder;
    const bool odd = (width % 2) != 0 || (height % 2) != 0;
    enc.width = width;
    enc.height = height;
    enc.pix_fmt = h264 && odd ? AV_PIX_FMT_YUV444P : AV_PIX_FMT_YUV420P;
    enc.time_base = AVRational{options.fpsDenominator, options.fpsNumerator};
    enc.framerate = AVRational{options.fpsNumerator, options.fpsDenominator};
    enc.gop_size = options.gopSize;
    enc.max_b_frames = options.maxBFrames;
    enc.thread_count = options.threads;
    enc.color_range = AVCOL_RANGE_MPEG;
    enc.colorspace = AVCOL_SPC_SMPTE170M;
    enc.color_primaries = AVCOL_PRI_SMPTE170M;
    enc.color_trc = AVCOL_TRC_SMPTE170M;
    if (s.output->oformat->flags & AVFMT_GLOBALHEADER)
        enc.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (h264) {
        av_opt_set(enc.priv_data, "preset", options.preset.c_str(), 0);
        av_opt_set(enc.priv_data, "crf", std::to_string(options.quality).c_str(), 0);
        std::string params = str("keyint=", options.gopSize);
        if (!options.sceneCut)
            params += ":scenecut=0";
        if (options.openGop)
            params += ":open-gop=1";
        av_opt_set(enc.priv_data, "x264-params", params.c_str(), 0);
    } else {
        enc.flags |= AV_CODEC_FLAG_QSCALE;
        enc.global_quality = FF_QP2LAMBDA * std::clamp(options.quality, 1, 31);
    }
    rc = avcodec_open2(s.encoder.get(), codec, nullptr);
    if (rc < 0)
        s.fail("cannot open the encoder", rc);

    s.stream = avformat_new_stream(s.output.get(), nullptr);
    if (!s.stream)
        throw std::bad_alloc();
    s.stream->time_base = enc.time_base;
    s.stream->avg_frame_rate = enc.framerate;
    rc = avcodec_parameters_from_context(s.stream->codecpar, s.encoder.get());
    if (rc < 0)
        s.fail("cannot set stream parameters", rc);

    s.temp = tempPathFor(file);
    rc = avio_open(&s.output->pb, s.temp.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0)
        s.fail("cannot create", rc);
    rc = avformat_write_header(s.output.get(), nullptr);
    if (rc < 0)
        s.fail("cannot write the header", rc);

    s.sws.reset(sws_getContext(width, height, AV_PIX_FMT_BGR24, width, height, enc.pix_fmt,
                               SWS_BILINEAR, nullptr, nullptr, nullptr));
    if (!s.sws)
        throw FileError(file, "cannot set up the colour conversion");
    s.frame = allocFrame();
    s.frame->format = enc.pix_fmt;
    s.frame->width = width;
    s.frame->height = height;
    rc = av_frame_get_buffer(s.frame.get(), 0);
    if (rc < 0)
        s.fail("cannot allocate a frame", rc);
    s.packet = allocPacket();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const cv::Mat& bgr)
{
    write(bgr, m_state->nextPts);
}

void VideoWriter::write(const cv::Mat& bgr, std::int64_t pts)
{
    State& s = *m_state;
    if (s.finished)
        throw InvalidArgument("video writer", "write() after finish()");
    if (bgr.type() != CV_8UC3 || bgr.cols != s.width || bgr.rows != s.height)
        throw InvalidArgument("frame",
                              str("expected a ", s.width, "x", s.height, " BGR CV_8UC3 image, got ",
                                  bgr.cols, "x", bgr.rows, " with ", bgr.channels(), " channels"));
    if (pts < s.nextPts)
        throw InvalidArgument("pts",
                              str(pts, " is not after the previous frame's ", s.nextPts - 1));
    const int rc = av_frame_make_writable(s.frame.get());
    if (rc < 0)
        s.fail("cannot allocate a frame", rc);
    const std::uint8_t* src[1] = {bgr.data};
    const int srcStride[1] = {int(bgr.step[0])};
    sws_scale(s.sws.get(), src, srcStride, 0, s.height, s.frame->data, s.frame->linesize);
    s.frame->pts = pts;
    s.encode(s.frame.get());
    s.nextPts = pts + 1;
    ++s.written;
}

void VideoWriter::finish()
{
    State& s = *m_state;
    if (s.finished)
        throw InvalidArgument("video writer", "finish() called twice");
    s.encode(nullptr);
    int rc = av_write_trailer(s.output.get());
    if (rc < 0)
        s.fail("cannot write the trailer", rc);
    rc = avio_closep(&s.output->pb);
    if (rc < 0)
        s.fail("cannot close", rc);
    std::error_code ec;
    fs::rename(s.temp, s.target, ec);
    if (ec) {
        ::unlink(s.temp.c_str());
        throw FileError(s.target, "cannot move the finished file into place: " + ec.message());
    }
    s.finished = true;
}

std::int64_t VideoWriter::framesWritten() const noexcept
{
    return m_state->written;
}

const fs::path& VideoWriter::file() const noexcept
{
    return m_state->target;
}

} // namespace hp::core
