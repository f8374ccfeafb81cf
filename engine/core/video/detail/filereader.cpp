// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/detail/filereader.h"

#include "core/base/error.h"
#include "core/base/log.h"
#include "core/base/text.h"

extern "C" {
#include <libavutil/pixdesc.h>
}

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>

namespace fs = std::filesystem;

namespace hp::core::detail {
namespace {

/// Decoding this many frames costs about as much as one seek (demuxer seek, decoder flush,
/// frame-thread pipeline refill); forward decoding wins up to that margin.
constexpr std::int64_t kSeekCostFrames = 8;
/// Packets skipped after a seek while looking for a keyframe before trying an earlier one.
constexpr int kMaxPacketsToKeyframe = 512;
/// Consecutive decoder errors after which the rest of the stream counts as undecodable.
constexpr int kMaxDecodeErrors = 256;
constexpr int kMaxSide = 16384;
/// Random access fully decodes (and caches) this many frames before the target, so stepping
/// back from it is instant; non-reference frames further back are skipped.
constexpr std::int64_t kScrubWindow = 32;
/// Bytes allocated after the last pixel of an output image: swscale's SIMD stores run past the
/// end of a row (24 bytes at 456 pixels wide, measured), harmless only when memory follows.
constexpr std::size_t kOutputSlack = 256;

bool positive(AVRational r)
{
    return r.num > 0 && r.den > 0;
}

/// Median of the frame-to-frame timestamp steps (0 for fewer than two frames).
std::int64_t medianStep(const std::vector<std::int64_t>& pts)
{
    if (pts.size() < 2)
        return 0;
    std::vector<std::int64_t> steps(pts.size() - 1);
    for (std::size_t i = 1; i < pts.size(); ++i)
        steps[i - 1] = pts[i] - pts[i - 1];
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    return steps[steps.size() / 2];
}

/// Steps that differ from the median by more than one tick of rounding mean VFR.
bool variableRate(const std::vector<std::int64_t>& pts, std::int64_t median)
{
    for (std::size_t i = 1; i < pts.size(); ++i)
        if (std::abs(pts[i] - pts[i - 1] - median) > 1)
            return true;
    return false;
}

int swsColorspace(AVColorSpace space)
{
    switch (space) {
    case AVCOL_SPC_BT709:
        return SWS_CS_ITU709;
    case AVCOL_SPC_FCC:
        return SWS_CS_FCC;
    case AVCOL_SPC_SMPTE240M:
        return SWS_CS_SMPTE240M;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL:
        return SWS_CS_BT2020;
    default:
        return SWS_CS_DEFAULT; // BT.601, also for untagged streams
    }
}

bool isFullRangeFormat(AVPixelFormat format)
{
    switch (format) {
    case AV_PIX_FMT_YUVJ420P:
    case AV_PIX_FMT_YUVJ422P:
    case AV_PIX_FMT_YUVJ444P:
    case AV_PIX_FMT_YUVJ440P:
    case AV_PIX_FMT_YUVJ411P:
        return true;
    default:
        return false;
    }
}

CodecContextPtr openDecoder(const fs::path& file, const AVCodec& codec, const AVStream& stream,
                            int threads)
{
    CodecContextPtr decoder(avcodec_alloc_context3(&codec));
    if (!decoder)
        throw std::bad_alloc();
    int rc = avcodec_parameters_to_context(decoder.get(), stream.codecpar);
    if (rc < 0)
        throw FileError(file, "cannot set up the decoder: " + avErrorText(rc));
    decoder->thread_count = threads;
    decoder->thread_type = FF_THREAD_FRAME | FF_THREAD_SLICE;
    decoder->pkt_timebase = stream.time_base;
    rc = avcodec_open2(decoder.get(), &codec, nullptr);
    if (rc < 0)
        throw FileError(file, str("cannot open the ", codec.name, " decoder: ", avErrorText(rc)));
    return decoder;
}

VideoInfo describe(const AVStream& stream, const PacketIndex& index)
{
    VideoInfo info;
    info.width = stream.codecpar->width;
    info.height = stream.codecpar->height;
    info.codec = avcodec_get_name(stream.codecpar->codec_id);
    info.frameCount = std::int64_t(index.framePts.size());
    const double timeBase = av_q2d(stream.time_base);
    const std::int64_t step = medianStep(index.framePts);
    info.variableFrameRate = variableRate(index.framePts, step);

    AVRational rate = stream.avg_frame_rate;
    if (!positive(rate))
        rate = stream.r_frame_rate;
    if (!positive(rate) && step > 0)
        rate = av_d2q(1.0 / (double(step) * timeBase), 1 << 20);
    if (!positive(rate))
        rate = AVRational{25, 1}; // a single frame and no rate in the container
    av_reduce(&info.fpsNumerator, &info.fpsDenominator, rate.num, rate.den, INT32_MAX);
    info.fps = av_q2d(rate);

    if (info.frameCount >= 2) {
        const double span = double(index.framePts.back() - index.framePts.front()) * timeBase;
        info.durationSeconds = span + span / double(info.frameCount - 1);
    } else {
        info.durationSeconds = double(info.frameCount) / info.fps;
    }
    return info;
}

} // namespace

std::unique_ptr<FileVideoReader> FileVideoReader::open(const fs::path& file,
                                                       const VideoOpenOptions& options)
{
    installFfmpegLogHandler();
    AVFormatContext* rawFormat = nullptr;
    int rc = avformat_open_input(&rawFormat, file.c_str(), nullptr, nullptr);
    if (rc < 0)
        throw FileError(file, "not a readable video: " + avErrorText(rc));
    FormatInputPtr format(rawFormat);
    // Containers without presentation times (AVI) leave reordered frames without a pts;
    // libavformat can derive them from the parser, which makes display order exact.
    format->flags |= AVFMT_FLAG_GENPTS;
    rc = avformat_find_stream_info(format.get(), nullptr);
    if (rc < 0)
        throw FileError(file, "cannot read the stream information: " + avErrorText(rc));

    const AVCodec* codec = nullptr;
    const int stream = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (stream == AVERROR_DECODER_NOT_FOUND)
        throw FileError(file, "no decoder for its video codec in this FFmpeg");
    if (stream < 0 || !codec ||
        (format->streams[stream]->disposition & AV_DISPOSITION_ATTACHED_PIC))
        throw FileError(file, "contains no video stream");
    AVStream& st = *format->streams[stream];
    if (st.codecpar->width < 1 || st.codecpar->height < 1 || st.codecpar->width > kMaxSide ||
        st.codecpar->height > kMaxSide)
        throw FileError(
            file, str("unsupported frame size ", st.codecpar->width, "x", st.codecpar->height));
    if (!positive(st.time_base))
        throw FileError(file, "the video stream has no time base");
    for (unsigned i = 0; i < format->nb_streams; ++i)
        if (int(i) != stream)
            format->streams[i]->discard = AVDISCARD_ALL;

    // Opened now so that an unusable codec is an error of open(), not of the first frame.
    CodecContextPtr decoder = openDecoder(file, *codec, st, options.decoderThreads);

    std::error_code ec;
    FileStamp stamp;
    stamp.size = fs::file_size(file, ec);
    stamp.mtimeNs = modificationNs(file);
    stamp.streamIndex = stream;
    stamp.timeBaseNum = st.time_base.num;
    stamp.timeBaseDen = st.time_base.den;
    const fs::path cacheFile =
        options.indexCacheDir.empty() ? fs::path() : indexCachePath(options.indexCacheDir, file);
    std::optional<PacketIndex> index;
    if (!cacheFile.empty())
        index = loadPacketIndex(cacheFile, stamp);
    const bool fromCache = index.has_value();
    if (!index) {
        index = scanPackets(*format, stream, options.feedback);
        if (!cacheFile.empty() && !index->framePts.empty()) {
            try {
                savePacketIndex(cacheFile, stamp, *index);
            } catch (const FileError& e) {
                logMessage(LogLevel::Warning, "video", e.what()); // the cache is only a speed-up
            }
        }
    }
    if (index->framePts.empty())
        throw FileError(file, index->droppedPackets > 0
                                  ? "its video packets carry no timestamps (a raw elementary "
                                    "stream? remux it into .mp4 or .mkv) or are all damaged"
                                  : "contains no video frames (truncated or damaged?)");
    if (index->droppedPackets > 0)
        logMessage(LogLevel::Debug, "video",
                   str(file.string(), ": ", index->droppedPackets,
                       " video packets are not frames (no timestamp, duplicate, damaged or "
                       "before the first keyframe)"));

    VideoInfo info = describe(st, *index);
    return std::unique_ptr<FileVideoReader>(
        new FileVideoReader(file, std::move(info), std::move(format), codec, std::move(decoder),
                            stream, std::move(*index), options, fromCache));
}

FileVideoReader::FileVideoReader(fs::path file, VideoInfo info, FormatInputPtr format,
                                 const AVCodec* codec, CodecContextPtr sequentialDecoder,
                                 int stream, PacketIndex index, const VideoOpenOptions& options,
                                 bool indexFromCache)
    : VideoReader(std::move(file), std::move(info))
    , m_format(std::move(format))
    , m_codec(codec)
    , m_decoders{std::move(sequentialDecoder), nullptr}
    , m_threads{options.decoderThreads, options.seekDecoderThreads}
    , m_stream(stream)
    , m_index(std::move(index))
    , m_timeBase(av_q2d(m_format->streams[stream]->time_base))
    , m_packet(allocPacket())
    , m_frame(allocFrame())
    , m_cache(std::size_t(options.decodedCacheFrames))
{
    m_stats.indexFromCache = indexFromCache;
}

AVCodecContext* FileVideoReader::decoderFor(Access access)
{
    if (access == Access::Sequential || m_threads[1] == m_threads[0])
        return m_decoders[0].get();
    if (!m_decoders[1])
        m_decoders[1] = openDecoder(path(), *m_codec, *m_format->streams[m_stream], m_threads[1]);
    return m_decoders[1].get();
}

double FileVideoReader::timeOf(std::int64_t index) const
{
    return double(m_index.framePts[std::size_t(index)] - m_index.framePts.front()) * m_timeBase;
}

void FileVideoReader::readFrame(std::int64_t index, cv::Mat& out, Access access)
{
    convert(decodeFrame(index, access), out);
}

void FileVideoReader::skipFrame(std::int64_t index)
{
    decodeFrame(index, Access::Sequential);
}

const AVFrame& FileVideoReader::decodeFrame(std::int64_t index, Access access)
{
    if (SharedFrame* cached = m_cache.find(index)) {
        ++m_stats.cacheHits;
        return **cached;
    }
    if (shouldSeek(index))
        seekTo(index, access);
    const bool keep = access == Access::Random && m_cache.capacity() > 0;
    m_skipBefore = keep ? index - kScrubWindow : index;
    for (;;) {
        AVFrame* frame = decodeNext();
        if (!frame)
            missing(index, "the stream ends before it");
        if (keep) {
            AVFrame* copy = av_frame_clone(frame);
            if (!copy)
                throw std::bad_alloc();
            m_cache.insert(m_lastOutput,
                           SharedFrame(copy, [](AVFrame* f) noexcept { av_frame_free(&f); }), 1);
        }
        if (m_lastOutput == index)
            return *frame;
        if (m_lastOutput > index)
            missing(index, "the decoder produced no picture for it");
    }
}

std::int64_t FileVideoReader::firstDecodedFor(std::int64_t index) const
{
    if (m_cache.contains(index))
        return index;
    if (!shouldSeek(index))
        return m_lastOutput + 1;
    return m_index.seekPoints[m_index.seekPointFor(index)].firstFrame;
}

bool FileVideoReader::shouldSeek(std::int64_t target) const
{
    if (!m_runValid || m_ended || target <= m_lastOutput)
        return true;
    const std::int64_t forward = target - m_lastOutput;
    const std::int64_t fromKeyframe =
        target - m_index.seekPoints[m_index.seekPointFor(target)].firstFrame;
    return forward > fromKeyframe + kSeekCostFrames;
}

void FileVideoReader::seekTo(std::int64_t target, Access access)
{
    ++m_stats.seeks;
    AVCodecContext* decoder = decoderFor(access);
    if (m_decoder && m_decoder != decoder)
        avcodec_flush_buffers(m_decoder); // its run ends here; drop what it holds
    m_decoder = decoder;
    AVFormatContext* format = m_format.get();
    // Tries one demuxer seek; succeeds when it lands on a keyframe from which `wanted`
    // decodes, that is at or before it.
    const auto land = [&](std::int64_t ts, std::int64_t wanted) {
        m_runValid = false;
        m_havePending = false;
        m_draining = false;
        m_ended = false;
        if (av_seek_frame(format, m_stream, ts, AVSEEK_FLAG_BACKWARD) < 0)
            return false;
        avcodec_flush_buffers(m_decoder);
        for (int skipped = 0;; ++skipped) {
            if (skipped == kMaxPacketsToKeyframe || !readPacket())
                return false;
            if (m_packet->flags & AV_PKT_FLAG_KEY)
                break;
        }
        const std::int64_t at = m_packet->pts != AV_NOPTS_VALUE ? m_packet->pts : m_packet->dts;
        const std::int64_t landing = at == AV_NOPTS_VALUE ? -1 : m_index.firstFrameFrom(at);
        if (landing < 0 || landing > wanted)
            return false;
        m_runStart = landing;
        m_lastOutput = landing - 1;
        m_havePending = true;
        m_runValid = true;
        return true;
    };

    // The keyframe for `target`, then earlier ones at growing distances: some demuxers index
    // by decode time, some by presentation time, and a damaged index may land late.
    std::size_t candidate = m_index.seekPointFor(target);
    for (std::size_t step = 1;; step *= 2) {
        const SeekPoint& point = m_index.seekPoints[candidate];
        if (land(point.pts, point.firstFrame) ||
            (point.dts != point.pts && land(point.dts, point.firstFrame)))
            return;
        if (candidate == 0)
            break;
        candidate = candidate > step ? candidate - step : 0;
    }
    throw FileError(path(), str("cannot seek to frame ", target, " (the file does not seek)"));
}

bool FileVideoReader::readPacket()
{
    for (;;) {
        av_packet_unref(m_packet.get());
        if (av_read_frame(m_format.get(), m_packet.get()) < 0)
            return false;
        if (m_packet->stream_index == m_stream)
            return true;
    }
}

AVFrame* FileVideoReader::decodeNext()
{
    int errors = 0;
    for (;;) {
        int rc = avcodec_receive_frame(m_decoder, m_frame.get());
        if (rc == 0) {
            ++m_stats.decodedFrames;
            const std::int64_t ts = m_frame->best_effort_timestamp != AV_NOPTS_VALUE
                                        ? m_frame->best_effort_timestamp
                                        : m_frame->pts;
            const std::int64_t k = ts == AV_NOPTS_VALUE ? -1 : m_index.frameOf(ts);
            if (k < m_runStart)
                continue; // leading pictures of an open GOP, discarded or unindexed frames
            m_lastOutput = k;
            return m_frame.get();
        }
        if (rc == AVERROR_EOF || m_draining || ++errors > kMaxDecodeErrors) {
            m_ended = true;
            return nullptr;
        }
        if (rc != AVERROR(EAGAIN))
            continue; // a damaged frame; the decoder goes on with the next one
        if (!m_havePending && !readPacket()) {
            avcodec_send_packet(m_decoder, nullptr);
            m_draining = true;
            continue;
        }
        m_havePending = false;
        sendPacket();
    }
}

void FileVideoReader::sendPacket()
{
    const std::int64_t ts = m_packet->pts != AV_NOPTS_VALUE ? m_packet->pts : m_packet->dts;
    const std::int64_t shown = ts == AV_NOPTS_VALUE ? -1 : m_index.frameOf(ts);
    const AVDiscard skip =
        shown >= 0 && shown < m_skipBefore ? AVDISCARD_NONREF : AVDISCARD_DEFAULT;
    if (m_decoder->skip_frame != skip)
        m_decoder->skip_frame = skip;
    const int rc = avcodec_send_packet(m_decoder, m_packet.get());
    av_packet_unref(m_packet.get());
    if (rc < 0 && rc != AVERROR(EAGAIN))
        logMessage(LogLevel::Debug, "video",
                   str(path().string(), ": skipped a damaged packet: ", avErrorText(rc)));
}

void FileVideoReader::prepareOutput(cv::Mat& out) const
{
    const int width = info().width;
    const int height = info().height;
    const std::size_t bytes = std::size_t(width) * std::size_t(height) * 3;
    // Reuse only a buffer of our own making: the slack of any other buffer (a view into a
    // larger image) belongs to the caller.
    if (out.type() == CV_8UC3 && out.cols == width && out.rows == height &&
        out.data == out.datastart && out.datalimit > out.datastart &&
        std::size_t(out.datalimit - out.datastart) == bytes + kOutputSlack)
        return;
    const cv::Mat buffer(1, int(bytes + kOutputSlack), CV_8UC1);
    out = buffer.colRange(0, int(bytes)).reshape(3, height);
}

void FileVideoReader::convert(const AVFrame& frame, cv::Mat& out)
{
    const int width = info().width;
    const int height = info().height;
    prepareOutput(out);
    const auto format = AVPixelFormat(frame.format);
    // sws_getCachedContext replaces the context when the source changes; its colour details
    // must then be set again.
    const bool newSource =
        frame.width != m_swsWidth || frame.height != m_swsHeight || frame.format != m_swsFormat;
    m_sws.reset(sws_getCachedContext(m_sws.release(), frame.width, frame.height, format, width,
                                     height, AV_PIX_FMT_BGR24, SWS_BILINEAR, nullptr, nullptr,
                                     nullptr));
    if (!m_sws) {
        m_swsFormat = -1;
        throw FileError(path(), str("cannot convert ", av_get_pix_fmt_name(format), " ",
                                    frame.width, "x", frame.height, " frames to BGR"));
    }
    m_swsWidth = frame.width;
    m_swsHeight = frame.height;
    m_swsFormat = frame.format;
    const AVPixFmtDescriptor* descriptor = av_pix_fmt_desc_get(format);
    if (descriptor && !(descriptor->flags & AV_PIX_FMT_FLAG_RGB)) {
        const int colorspace = swsColorspace(frame.colorspace);
        const int range = frame.color_range == AVCOL_RANGE_JPEG || isFullRangeFormat(format);
        if (newSource || colorspace != m_swsColorspace || range != m_swsRange) {
            sws_setColorspaceDetails(m_sws.get(), sws_getCoefficients(colorspace), range,
                                     sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
            m_swsColorspace = colorspace;
            m_swsRange = range;
        }
    }
    std::uint8_t* dst[4] = {out.data, nullptr, nullptr, nullptr};
    int dstStride[4] = {int(out.step[0]), 0, 0, 0};
    sws_scale(m_sws.get(), frame.data, frame.linesize, 0, frame.height, dst, dstStride);
}

void FileVideoReader::missing(std::int64_t index, std::string_view why) const
{
    throw FileError(path(),
                    str("frame ", index, " cannot be decoded (", why, "; the data is damaged)"));
}

} // namespace hp::core::detail
