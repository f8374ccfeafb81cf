// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/videorepository.h"

#include "db/connection.h"

namespace hp::db {
namespace {

constexpr const char* kSelectVideos =
    "SELECT v.id, v.code, p.code, v.path, v.source_kind, v.fps, v.frame_count, v.width, v.height "
    "FROM videos v JOIN participants p ON p.id = v.participant_id ";

VideoRecord readVideo(const Statement& st)
{
    VideoRecord v;
    v.id = st.columnInt(0);
    v.code = st.columnText(1);
    v.participant = st.columnText(2);
    v.path = st.columnText(3);
    v.sourceKind = st.columnText(4);
    v.fps = st.columnDouble(5);
    v.frameCount = st.columnInt(6);
    v.width = int(st.columnInt(7));
    v.height = int(st.columnInt(8));
    return v;
}

} // namespace

std::int64_t VideoRepository::ensureParticipant(std::string_view code)
{
    m_connection.prepare("INSERT INTO participants(code) VALUES (?) ON CONFLICT(code) DO NOTHING")
        .bind(1, code)
        .run();
    Statement st = m_connection.prepare("SELECT id FROM participants WHERE code = ?");
    st.bind(1, code);
    st.step();
    return st.columnInt(0);
}

std::int64_t VideoRepository::add(const VideoRecord& video)
{
    const std::int64_t participant = ensureParticipant(video.participant);
    m_connection
        .prepare("INSERT INTO videos(participant_id, code, path, source_kind, fps, frame_count, "
                 "width, height) VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
        .bindAll(participant, video.code, video.path, video.sourceKind, video.fps, video.frameCount,
                 std::int64_t(video.width), std::int64_t(video.height))
        .run();
    return m_connection.lastInsertId();
}

std::optional<VideoRecord> VideoRepository::findByCode(std::string_view code)
{
    Statement st = m_connection.prepare(std::string(kSelectVideos) + "WHERE v.code = ?");
    st.bind(1, code);
    if (!st.step())
        return std::nullopt;
    return readVideo(st);
}

std::optional<VideoRecord> VideoRepository::findById(std::int64_t id)
{
    Statement st = m_connection.prepare(std::string(kSelectVideos) + "WHERE v.id = ?");
    st.bind(1, id);
    if (!st.step())
        return std::nullopt;
    return readVideo(st);
}

std::vector<VideoRecord> VideoRepository::list()
{
    Statement st = m_connection.prepare(std::string(kSelectVideos) + "ORDER BY p.code, v.code");
    std::vector<VideoRecord> out;
    while (st.step())
        out.push_back(readVideo(st));
    return out;
}

std::vector<std::string> VideoRepository::participants()
{
    Statement st = m_connection.prepare("SELECT code FROM participants ORDER BY code");
    std::vector<std::string> out;
    while (st.step())
        out.push_back(st.columnText(0));
    return out;
}

} // namespace hp::db
