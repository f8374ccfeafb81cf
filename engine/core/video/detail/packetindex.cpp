// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/detail/packetindex.h"

#include "core/base/bytes.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/log.h"
#include "core/base/text.h"
#include "core/video/detail/ffmpeg.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace fs = std::filesystem;

namespace hp::core::detail {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'V', 'I', 'D', 'X', '\r', '\n'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 72;
constexpr std::size_t kSeekPointBytes = 24;
/// Largest cache file we read back (about 40 million frames).
constexpr std::uint64_t kMaxCacheBytes = std::uint64_t(1) << 30;

/// Reads fixed-size values from a validated buffer.
class Cursor {
public:
    explicit Cursor(std::string_view data)
        : m_data(data)
    {
    }
    template <typename T>
    T get()
    {
        const T value = readBytes<T>(m_data.data() + m_offset);
        m_offset += sizeof(T);
        return value;
    }

private:
    std::string_view m_data;
    std::size_t m_offset = 0;
};

struct RawPacket {
    std::int64_t ts;
    std::int64_t dts;
    bool key;
    bool discard;
};

void reportScan(Feedback* feedback, AVFormatContext& format)
{
    if (!feedback)
        return;
    feedback->throwIfCanceled();
    if (format.pb) {
        const std::int64_t total = avio_size(format.pb);
        feedback->setProgress(double(avio_tell(format.pb)), total > 0 ? double(total) : 0.0,
                              "bytes");
    }
}

} // namespace

std::int64_t PacketIndex::frameOf(std::int64_t pts) const
{
    const auto it = std::lower_bound(framePts.begin(), framePts.end(), pts);
    return it != framePts.end() && *it == pts ? std::int64_t(it - framePts.begin()) : -1;
}

std::int64_t PacketIndex::firstFrameFrom(std::int64_t pts) const
{
    return std::lower_bound(framePts.begin(), framePts.end(), pts) - framePts.begin();
}

std::size_t PacketIndex::seekPointFor(std::int64_t frame) const
{
    const auto it = std::upper_bound(
        seekPoints.begin(), seekPoints.end(), frame,
        [](std::int64_t f, const SeekPoint& point) { return f < point.firstFrame; });
    return it == seekPoints.begin() ? 0 : std::size_t(it - seekPoints.begin()) - 1;
}

PacketIndex scanPackets(AVFormatContext& format, int streamIndex, Feedback* feedback)
{
    const AVStream& stream = *format.streams[streamIndex];
    std::vector<RawPacket> raw;
    if (stream.nb_frames > 0 && stream.nb_frames < (std::int64_t(1) << 26))
        raw.reserve(std::size_t(stream.nb_frames));
    PacketIndex index;
    PacketPtr packet = allocPacket();
    for (std::int64_t count = 0;; ++count) {
        if (count % 1024 == 0)
            reportScan(feedback, format);
        const int rc = av_read_frame(&format, packet.get());
        if (rc < 0) {
            if (rc != AVERROR_EOF)
                logMessage(LogLevel::Debug, "video",
                           str("packet scan stopped early: ", avErrorText(rc)));
            break;
        }
        const AVPacket& p = *packet;
        if (p.stream_index == streamIndex) {
            const std::int64_t ts = p.pts != AV_NOPTS_VALUE ? p.pts : p.dts;
            if (ts == AV_NOPTS_VALUE || (p.flags & AV_PKT_FLAG_CORRUPT))
                ++index.droppedPackets;
            else
                raw.push_back({ts, p.dts != AV_NOPTS_VALUE ? p.dts : ts,
                               (p.flags & AV_PKT_FLAG_KEY) != 0,
                               (p.flags & AV_PKT_FLAG_DISCARD) != 0});
        }
        av_packet_unref(packet.get());
    }
    reportScan(feedback, format);

    for (const RawPacket& p : raw)
        if (!p.discard)
            index.framePts.push_back(p.ts);
    std::sort(index.framePts.begin(), index.framePts.end());
    const auto unique = std::unique(index.framePts.begin(), index.framePts.end());
    index.droppedPackets += index.framePts.end() - unique;
    index.framePts.erase(unique, index.framePts.end());
    if (index.framePts.empty())
        return index;

    const auto frames = std::int64_t(index.framePts.size());
    for (const RawPacket& p : raw) {
        if (!p.key)
            continue;
        const SeekPoint point{index.firstFrameFrom(p.ts), p.ts, p.dts};
        if (point.firstFrame >= frames)
            continue;
        if (!index.seekPoints.empty() && point.firstFrame <= index.seekPoints.back().firstFrame) {
            // The same frames, reached by a later packet: decoding from it is shorter.
            if (point.firstFrame == index.seekPoints.back().firstFrame)
                index.seekPoints.back() = point;
            continue;
        }
        index.seekPoints.push_back(point);
    }
    if (index.seekPoints.empty()) {
        // No keyframe flags at all: the only way in is from the first packet.
        index.seekPoints.push_back({0, raw.front().ts, raw.front().dts});
    } else if (const std::int64_t lead = index.seekPoints.front().firstFrame; lead > 0) {
        // Frames before the first keyframe cannot be decoded reliably; they are not frames.
        index.framePts.erase(index.framePts.begin(), index.framePts.begin() + lead);
        for (SeekPoint& point : index.seekPoints)
            point.firstFrame -= lead;
        index.droppedPackets += lead;
    }
    return index;
}

std::int64_t modificationNs(const fs::path& file) noexcept
{
    std::error_code ec;
    const auto time = fs::last_write_time(file, ec);
    if (ec)
        return 0;
    return std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
}

fs::path videoCachePath(const fs::path& cacheDir, const fs::path& video, std::string_view extension)
{
    std::error_code ec;
    fs::path absolute = fs::absolute(video, ec);
    if (ec)
        absolute = video;
    std::ostringstream name;
    name << video.filename().string() << '-' << std::hex << std::setw(16) << std::setfill('0')
         << fnv1a(absolute.lexically_normal().string()) << extension;
    return cacheDir / name.str();
}

fs::path indexCachePath(const fs::path& cacheDir, const fs::path& video)
{
    return videoCachePath(cacheDir, video, ".hpvidx");
}

std::optional<PacketIndex> loadPacketIndex(const fs::path& cacheFile, const FileStamp& stamp)
{
    std::error_code ec;
    if (!fs::is_regular_file(cacheFile, ec))
        return std::nullopt;
    std::string data;
    try {
        data = readFile(cacheFile, kMaxCacheBytes);
    } catch (const FileError& e) {
        logMessage(LogLevel::Warning, "video", e.what());
        return std::nullopt;
    }
    const auto reject = [&](std::string_view why) -> std::optional<PacketIndex> {
        logMessage(LogLevel::Info, "video",
                   str(cacheFile.string(), ": rebuilding the video index (", why, ")"));
        return std::nullopt;
    };
    if (data.size() < kHeaderBytes + 8 || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
        return reject("not an index file");
    const std::string_view body(data.data(), data.size() - 8);
    Cursor tail(std::string_view(data).substr(body.size()));
    if (tail.get<std::uint64_t>() != fnv1a(body))
        return reject("checksum mismatch");

    Cursor in(std::string_view(data).substr(sizeof kMagic));
    if (in.get<std::uint32_t>() != kVersion)
        return reject("other version");
    in.get<std::uint32_t>();
    FileStamp stored;
    stored.size = in.get<std::uint64_t>();
    stored.mtimeNs = in.get<std::int64_t>();
    stored.streamIndex = in.get<std::int32_t>();
    stored.timeBaseNum = in.get<std::int32_t>();
    stored.timeBaseDen = in.get<std::int32_t>();
    in.get<std::int32_t>();
    if (stored.size != stamp.size || stored.mtimeNs != stamp.mtimeNs ||
        stored.streamIndex != stamp.streamIndex || stored.timeBaseNum != stamp.timeBaseNum ||
        stored.timeBaseDen != stamp.timeBaseDen)
        return reject("the video changed");
    PacketIndex index;
    index.droppedPackets = in.get<std::int64_t>();
    const auto frames = in.get<std::uint64_t>();
    const auto points = in.get<std::uint64_t>();
    if (frames > kMaxCacheBytes / 8 || points > frames ||
        kHeaderBytes + frames * 8 + points * kSeekPointBytes != body.size())
        return reject("inconsistent sizes");
    index.framePts.resize(frames);
    for (auto& pts : index.framePts)
        pts = in.get<std::int64_t>();
    index.seekPoints.resize(points);
    for (SeekPoint& point : index.seekPoints) {
        point.firstFrame = in.get<std::int64_t>();
        point.pts = in.get<std::int64_t>();
        point.dts = in.get<std::int64_t>();
    }
    if (!std::is_sorted(index.framePts.begin(), index.framePts.end(),
                        std::less_equal<std::int64_t>()) ||
        (frames > 0 && (points == 0 || index.seekPoints.front().firstFrame != 0)))
        return reject("inconsistent frames");
    for (std::size_t i = 1; i < points; ++i)
        if (index.seekPoints[i].firstFrame <= index.seekPoints[i - 1].firstFrame ||
            index.seekPoints[i].firstFrame >= std::int64_t(frames))
            return reject("inconsistent keyframes");
    return index;
}

void savePacketIndex(const fs::path& cacheFile, const FileStamp& stamp, const PacketIndex& index)
{
    std::string out(kMagic, sizeof kMagic);
    out.reserve(kHeaderBytes + index.framePts.size() * 8 +
                index.seekPoints.size() * kSeekPointBytes + 8);
    appendBytes(out, kVersion);
    appendBytes(out, std::uint32_t(0));
    appendBytes(out, stamp.size);
    appendBytes(out, stamp.mtimeNs);
    appendBytes(out, stamp.streamIndex);
    appendBytes(out, stamp.timeBaseNum);
    appendBytes(out, stamp.timeBaseDen);
    appendBytes(out, std::int32_t(0));
    appendBytes(out, index.droppedPackets);
    appendBytes(out, std::uint64_t(index.framePts.size()));
    appendBytes(out, std::uint64_t(index.seekPoints.size()));
    for (const std::int64_t pts : index.framePts)
        appendBytes(out, pts);
    for (const SeekPoint& point : index.seekPoints) {
        appendBytes(out, point.firstFrame);
        appendBytes(out, point.pts);
        appendBytes(out, point.dts);
    }
    appendBytes(out, fnv1a(out));
    std::error_code ec;
    fs::create_directories(cacheFile.parent_path(), ec);
    if (ec)
        throw FileError(cacheFile.parent_path(), "cannot create folder: " + ec.message());
    writeFileAtomic(cacheFile, out);
}

} // namespace hp::core::detail
