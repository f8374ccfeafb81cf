// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

/// An EPIC-KITCHENS action segment of a project video (table narrations).
struct NarrationRecord {
    std::int64_t id = 0;
    std::int64_t videoId = 0;
    std::string narrationId;     ///< "P01_11_0"
    std::int64_t startFrame = 0; ///< 1-based EPIC frame numbers, inclusive
    std::int64_t stopFrame = 0;
    std::string narration;
    std::string verb;
    std::optional<std::int64_t> verbClass;
    std::string noun;
    std::optional<std::int64_t> nounClass;
    std::string allNouns;
};

/// Narrations (action segments shown on the timeline). Writes run in the caller's transaction.
class NarrationRepository {
public:
    explicit NarrationRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    bool exists(std::string_view narrationId);
    /// Inserts `n` and returns its id; throws db::Error for a duplicate narration id.
    std::int64_t add(const NarrationRecord& n);
    /// The narrations of `videoId` by start frame.
    std::vector<NarrationRecord> forVideo(std::int64_t videoId);
    /// Narrations of `videoId` overlapping frames [first, last] (1-based), by start frame.
    std::vector<NarrationRecord> overlapping(std::int64_t videoId, std::int64_t first,
                                             std::int64_t last);

private:
    Connection& m_connection;
};

} // namespace hp::db
