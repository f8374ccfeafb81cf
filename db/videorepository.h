// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

struct VideoRecord {
    std::int64_t id = 0;
    std::string code;        ///< 'P01_11'
    std::string participant; ///< 'P01'
    std::string path;        ///< as stored (relative to the project folder when inside it)
    std::string sourceKind;  ///< 'file' or 'frames'
    double fps = 0;
    std::int64_t frameCount = 0;
    int width = 0;
    int height = 0;
};

/// Participants and videos. Writes run in the caller's transaction.
class VideoRepository {
public:
    explicit VideoRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    /// The id of participant `code`, inserting it when new.
    std::int64_t ensureParticipant(std::string_view code);
    /// Inserts a video (its participant is created when needed); returns its id.
    std::int64_t add(const VideoRecord& video);
    std::optional<VideoRecord> findByCode(std::string_view code);
    std::optional<VideoRecord> findById(std::int64_t id);
    /// All videos ordered by participant then code.
    std::vector<VideoRecord> list();
    std::vector<std::string> participants();

private:
    Connection& m_connection;
};

} // namespace hp::db
