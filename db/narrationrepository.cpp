// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/narrationrepository.h"

#include "db/connection.h"

namespace hp::db {
namespace {

constexpr const char* kSelectNarrations =
    "SELECT id, video_id, narration_id, start_frame, stop_frame, narration, verb, verb_class, "
    "noun, noun_class, all_nouns FROM narrations ";

NarrationRecord readNarration(const Statement& st)
{
    return {st.columnInt(0),  st.columnInt(1),         st.columnText(2), st.columnInt(3),
            st.columnInt(4),  st.columnText(5),        st.columnText(6), st.columnOptionalInt(7),
            st.columnText(8), st.columnOptionalInt(9), st.columnText(10)};
}

std::vector<NarrationRecord> readAll(Statement& st)
{
    std::vector<NarrationRecord> out;
    while (st.step())
        out.push_back(readNarration(st));
    return out;
}

} // namespace

bool NarrationRepository::exists(std::string_view narrationId)
{
    Statement st = m_connection.prepare("SELECT 1 FROM narrations WHERE narration_id = ?");
    st.bind(1, narrationId);
    return st.step();
}

std::int64_t NarrationRepository::add(const NarrationRecord& n)
{
    m_connection
        .prepare("INSERT INTO narrations(video_id, narration_id, start_frame, stop_frame, "
                 "narration, verb, verb_class, noun, noun_class, all_nouns) "
                 "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
        .bindAll(n.videoId, n.narrationId, n.startFrame, n.stopFrame, n.narration, n.verb,
                 n.verbClass, n.noun, n.nounClass, n.allNouns)
        .run();
    return m_connection.lastInsertId();
}

std::vector<NarrationRecord> NarrationRepository::forVideo(std::int64_t videoId)
{
    Statement st = m_connection.prepare(std::string(kSelectNarrations) +
                                        "WHERE video_id = ? ORDER BY start_frame, id");
    st.bind(1, videoId);
    return readAll(st);
}

std::vector<NarrationRecord> NarrationRepository::overlapping(std::int64_t videoId,
                                                              std::int64_t first, std::int64_t last)
{
    Statement st = m_connection.prepare(
        std::string(kSelectNarrations) +
        "WHERE video_id = ? AND start_frame <= ? AND stop_frame >= ? ORDER BY start_frame, id");
    st.bindAll(videoId, last, first);
    return readAll(st);
}

} // namespace hp::db
