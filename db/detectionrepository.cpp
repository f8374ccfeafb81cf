// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/detectionrepository.h"

#include "core/base/text.h"
#include "core/io/hoa.h"
#include "db/connection.h"

namespace hp::db {
namespace {

core::FrameDetections decode(std::span<const std::byte> bytes, std::int64_t videoId,
                             std::int64_t frameIndex)
{
    try {
        return core::decodeDetections(bytes);
    } catch (const core::Error& e) {
        throw core::Error(core::str("stored detections of video ", videoId, " frame index ",
                                    frameIndex, ": ", e.what()));
    }
}

} // namespace

std::optional<DetectionSource> DetectionRepository::source(std::int64_t videoId)
{
    Statement st = m_connection.prepare(
        "SELECT format, path, frame_count, hand_count, object_count, imported_at "
        "FROM detection_sources WHERE video_id = ?");
    st.bind(1, videoId);
    if (!st.step())
        return std::nullopt;
    return DetectionSource{videoId,         st.columnText(0), st.columnText(1), st.columnInt(2),
                           st.columnInt(3), st.columnInt(4),  st.columnText(5)};
}

void DetectionRepository::addVideo(const DetectionSource& source,
                                   const std::vector<DetectionFrameRow>& frames)
{
    Statement insert = m_connection.prepare(
        "INSERT INTO detection_frames(video_id, frame_index, hand_count, object_count, data) "
        "VALUES (?, ?, ?, ?, ?)");
    for (const DetectionFrameRow& f : frames)
        insert
            .bindAll(source.videoId, f.frameIndex, f.handCount, f.objectCount,
                     Blob{std::as_bytes(std::span(f.data))})
            .run();
    m_connection
        .prepare("INSERT INTO detection_sources(video_id, format, path, frame_count, hand_count, "
                 "object_count) VALUES (?, ?, ?, ?, ?, ?)")
        .bindAll(source.videoId, source.format, source.path, source.frameCount, source.handCount,
                 source.objectCount)
        .run();
}

std::vector<DetectionFrameRow> DetectionRepository::rawFrames(std::int64_t videoId)
{
    Statement st = m_connection.prepare(
        "SELECT frame_index, hand_count, object_count, data FROM detection_frames "
        "WHERE video_id = ? ORDER BY frame_index");
    st.bind(1, videoId);
    std::vector<DetectionFrameRow> out;
    while (st.step()) {
        const auto blob = st.columnBlob(3);
        out.push_back({st.columnInt(0), int(st.columnInt(1)), int(st.columnInt(2)),
                       std::string(reinterpret_cast<const char*>(blob.data()), blob.size())});
    }
    return out;
}

std::optional<core::FrameDetections> DetectionRepository::frame(std::int64_t videoId,
                                                                std::int64_t frameIndex)
{
    Statement st = m_connection.prepare(
        "SELECT data FROM detection_frames WHERE video_id = ? AND frame_index = ?");
    st.bindAll(videoId, frameIndex);
    if (!st.step())
        return std::nullopt;
    return decode(st.columnBlob(0), videoId, frameIndex);
}

std::vector<core::FrameDetections> DetectionRepository::frames(std::int64_t videoId)
{
    Statement st = m_connection.prepare(
        "SELECT frame_index, data FROM detection_frames WHERE video_id = ? ORDER BY frame_index");
    st.bind(1, videoId);
    std::vector<core::FrameDetections> out;
    while (st.step())
        out.push_back(decode(st.columnBlob(1), videoId, st.columnInt(0)));
    return out;
}

} // namespace hp::db
