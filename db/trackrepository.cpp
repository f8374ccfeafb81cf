// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/trackrepository.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/tracks/trackcodec.h"
#include "db/connection.h"

namespace hp::db {
namespace {

Blob blob(const std::string& bytes)
{
    return Blob{std::as_bytes(std::span(bytes.data(), bytes.size()))};
}

std::optional<std::string> stripPath(std::string_view prefix, const std::string& relative)
{
    if (relative.empty())
        return std::nullopt;
    return std::string(prefix) + relative;
}

// Selected from `track_segments s`.
constexpr const char* kSegmentColumns =
    "s.id, s.track_id, s.segment_index, s.name, s.first_sample, s.sample_count, s.hand_count, "
    "COALESCE(s.object_strip, ''), COALESCE(s.hand_strip, '')";

TrackSegmentRecord readSegment(const Statement& st)
{
    TrackSegmentRecord s;
    s.id = st.columnInt(0);
    s.trackId = st.columnInt(1);
    s.segmentIndex = int(st.columnInt(2));
    s.name = st.columnText(3);
    s.range = {int(st.columnInt(4)), int(st.columnInt(5))};
    s.handCount = int(st.columnInt(6));
    s.objectStrip = st.columnText(7);
    s.handStrip = st.columnText(8);
    return s;
}

/// Runs `decode`, adding the table row to the error.
template <typename F>
void decodeRow(std::string_view what, std::int64_t id, F&& decode)
{
    try {
        decode();
    } catch (const core::Error& e) {
        throw core::Error(core::str(what, " ", id, ": ", e.what()));
    }
}

} // namespace

std::optional<MiningRunRecord> TrackRepository::run(std::int64_t videoId, std::string_view kind)
{
    Statement st = m_connection.prepare(
        "SELECT settings, summary, COALESCE(strip_dir, ''), finished_at FROM mining_runs "
        "WHERE video_id = ? AND kind = ?");
    st.bindAll(videoId, kind);
    if (!st.step())
        return std::nullopt;
    return MiningRunRecord{videoId,          std::string(kind), st.columnText(0),
                           st.columnText(1), st.columnText(2),  st.columnText(3)};
}

void TrackRepository::saveRun(const MiningRunRecord& run)
{
    m_connection
        .prepare("INSERT OR REPLACE INTO mining_runs(video_id, kind, settings, summary, strip_dir) "
                 "VALUES (?, ?, ?, ?, ?)")
        .bindAll(run.videoId, run.kind, run.settings, run.summary,
                 run.stripDir.empty() ? std::optional<std::string>() : run.stripDir)
        .run();
}

void TrackRepository::replaceTracks(std::int64_t videoId, std::string_view trackKind)
{
    m_connection.prepare("DELETE FROM tracks WHERE video_id = ? AND kind = ?")
        .bindAll(videoId, trackKind)
        .run();
}

void TrackRepository::insertSegments(std::int64_t trackId,
                                     std::span<const core::SegmentStrips> segments,
                                     std::string_view stripPrefix)
{
    Statement st = m_connection.prepare(
        "INSERT INTO track_segments(track_id, segment_index, name, first_sample, sample_count, "
        "hand_count, object_strip, hand_strip) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const core::SegmentStrips& seg = segments[s];
        st.bindAll(trackId, std::int64_t(s), seg.name, std::int64_t(seg.range.first),
                   std::int64_t(seg.range.count), std::int64_t(seg.handCount),
                   stripPath(stripPrefix, seg.objectStrip), stripPath(stripPrefix, seg.handStrip));
        st.run();
    }
}

void TrackRepository::replaceObjectTracks(
    std::int64_t videoId, std::span<const core::MinedObjectTrack> tracks,
    std::span<const std::vector<core::SegmentStrips>> segments, std::string_view stripPrefix,
    const MiningRunRecord& run)
{
    if (segments.size() != tracks.size())
        throw core::InvalidArgument("segments", "need one list per track");
    replaceTracks(videoId, "object");
    Statement st = m_connection.prepare(
        "INSERT INTO tracks(video_id, kind, track_index, start_frame, end_frame, entry_count, "
        "miss_count, sample_rate, sample_count, hand_sample_count, mean_score, entries, samples) "
        "VALUES (?, 'object', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t k = 0; k < tracks.size(); ++k) {
        const core::MinedObjectTrack& t = tracks[k];
        const std::string entries = core::encodeTrackEntries(t.track);
        const std::string samples = core::encodeTrackSamples(t.samples);
        const std::int64_t first = t.track.entries.empty() ? 0 : t.track.entries.front().frame;
        const std::int64_t last = t.track.entries.empty() ? 0 : t.track.entries.back().frame;
        st.bindAll(videoId, std::int64_t(t.track.index), first, last,
                   std::int64_t(t.track.entries.size()), std::int64_t(t.track.missCount),
                   std::int64_t(t.sampleRate), std::int64_t(t.samples.size()),
                   std::int64_t(t.handSamples().size()), t.meanScore, blob(entries), blob(samples));
        st.run();
        insertSegments(m_connection.lastInsertId(), segments[k], stripPrefix);
    }
    saveRun(run);
}

void TrackRepository::replaceHandTracks(std::int64_t videoId,
                                        std::span<const core::HandTrack> tracks,
                                        std::span<const std::vector<core::SegmentStrips>> segments,
                                        std::string_view stripPrefix, const MiningRunRecord& run)
{
    if (segments.size() != tracks.size())
        throw core::InvalidArgument("segments", "need one list per track");
    replaceTracks(videoId, "hand");
    Statement st = m_connection.prepare(
        "INSERT INTO tracks(video_id, kind, track_index, side, start_frame, end_frame, "
        "entry_count, sample_rate, sample_count, mean_score, entries, samples) "
        "VALUES (?, 'hand', ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    const std::string noSamples = core::encodeTrackSamples({});
    for (std::size_t k = 0; k < tracks.size(); ++k) {
        const core::HandTrack& t = tracks[k];
        double sum = 0;
        for (const double s : t.scores)
            sum += s;
        const std::string frames = core::encodeHandTrackFrames(t);
        st.bindAll(videoId, std::int64_t(t.index), t.side == core::HandSide::Left ? "l" : "r",
                   std::int64_t(t.start), std::int64_t(t.end - 1), std::int64_t(t.frameCount()),
                   std::int64_t(t.sampleRate), std::int64_t(t.sampledFrames().size()),
                   t.scores.empty() ? 0.0 : sum / double(t.scores.size()), blob(frames),
                   blob(noSamples));
        st.run();
        insertSegments(m_connection.lastInsertId(), segments[k], stripPrefix);
    }
    saveRun(run);
}

void TrackRepository::replaceAcpFrames(std::int64_t videoId, std::span<const core::AcpFrame> frames,
                                       const MiningRunRecord& run)
{
    m_connection.prepare("DELETE FROM acp_frames WHERE video_id = ?").bind(1, videoId).run();
    Statement st = m_connection.prepare(
        "INSERT INTO acp_frames(video_id, frame_index, data) VALUES (?, ?, ?)");
    for (const core::AcpFrame& f : frames) {
        const std::string data = core::encodeAcpFrame(f);
        st.bindAll(videoId, std::int64_t(f.frame), blob(data));
        st.run();
    }
    saveRun(run);
}

std::vector<TrackSegmentRecord> TrackRepository::segmentsOf(std::int64_t trackId)
{
    Statement st = m_connection.prepare(core::str("SELECT ", kSegmentColumns,
                                                  " FROM track_segments s WHERE s.track_id = ? "
                                                  "ORDER BY s.segment_index"));
    st.bind(1, trackId);
    std::vector<TrackSegmentRecord> out;
    while (st.step())
        out.push_back(readSegment(st));
    return out;
}

void TrackRepository::forEachObjectTrack(std::int64_t videoId,
                                         const std::function<void(const ObjectTrackRecord&)>& visit)
{
    Statement st = m_connection.prepare(
        "SELECT id, track_index, miss_count, sample_rate, mean_score, entries, samples "
        "FROM tracks WHERE video_id = ? AND kind = 'object' ORDER BY track_index");
    st.bind(1, videoId);
    while (st.step()) {
        ObjectTrackRecord r;
        r.id = st.columnInt(0);
        r.videoId = videoId;
        r.track.track.index = int(st.columnInt(1));
        r.track.track.missCount = int(st.columnInt(2));
        r.track.sampleRate = int(st.columnInt(3));
        r.track.meanScore = st.columnDouble(4);
        decodeRow("track", r.id, [&] {
            core::decodeTrackEntries(st.columnBlob(5), r.track.track);
            r.track.samples = core::decodeTrackSamples(st.columnBlob(6));
        });
        r.segments = segmentsOf(r.id);
        for (const TrackSegmentRecord& s : r.segments)
            r.track.segments.push_back(s.range);
        visit(r);
    }
}

std::vector<HandTrackRecord> TrackRepository::handTracks(std::int64_t videoId)
{
    Statement st = m_connection.prepare(
        "SELECT id, track_index, side, start_frame, end_frame, sample_rate, entries "
        "FROM tracks WHERE video_id = ? AND kind = 'hand' ORDER BY track_index");
    st.bind(1, videoId);
    std::vector<HandTrackRecord> out;
    while (st.step()) {
        HandTrackRecord r;
        r.id = st.columnInt(0);
        r.videoId = videoId;
        r.track.index = int(st.columnInt(1));
        r.track.side = st.columnText(2) == "l" ? core::HandSide::Left : core::HandSide::Right;
        r.track.start = int(st.columnInt(3));
        r.track.end = int(st.columnInt(4)) + 1;
        r.track.sampleRate = int(st.columnInt(5));
        decodeRow("track", r.id, [&] { core::decodeHandTrackFrames(st.columnBlob(6), r.track); });
        r.segments = segmentsOf(r.id);
        out.push_back(std::move(r));
    }
    return out;
}

std::vector<core::AcpFrame> TrackRepository::acpFrames(std::int64_t videoId)
{
    Statement st = m_connection.prepare(
        "SELECT frame_index, data FROM acp_frames WHERE video_id = ? ORDER BY frame_index");
    st.bind(1, videoId);
    std::vector<core::AcpFrame> out;
    while (st.step()) {
        const int frame = int(st.columnInt(0));
        decodeRow(core::str("ACP frame of video ", videoId, ", frame"), frame,
                  [&] { out.push_back(core::decodeAcpFrame(st.columnBlob(1), frame)); });
    }
    return out;
}

std::optional<TrackSegmentRecord> TrackRepository::segment(std::string_view name)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kSegmentColumns, " FROM track_segments s WHERE s.name = ?"));
    st.bind(1, name);
    if (!st.step())
        return std::nullopt;
    return readSegment(st);
}

std::vector<TrackSegmentRecord> TrackRepository::segments(std::string_view trackKind)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kSegmentColumns,
                  " FROM track_segments s JOIN tracks t ON t.id = s.track_id WHERE t.kind = ? "
                  "ORDER BY s.name"));
    st.bind(1, trackKind);
    std::vector<TrackSegmentRecord> out;
    while (st.step())
        out.push_back(readSegment(st));
    return out;
}

} // namespace hp::db
