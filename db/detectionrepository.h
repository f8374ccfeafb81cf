// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hp::db {

class Connection;

/// Where a video's detections came from, with its totals (table detection_sources).
struct DetectionSource {
    std::int64_t videoId = 0;
    std::string format; ///< "epic-hoa"
    std::string path;   ///< as stored (relative to the project folder when inside it)
    std::int64_t frameCount = 0;
    std::int64_t handCount = 0;
    std::int64_t objectCount = 0;
    std::string importedAt; ///< ISO-8601 UTC, set by the database
};

/// One frame's serialized protobuf `Detections` message, stored verbatim.
struct DetectionFrameRow {
    std::int64_t frameIndex = 0; ///< 0-based HOA list index (EPIC frame number - 1)
    int handCount = 0;
    int objectCount = 0;
    std::string data;
};

/// The imported hand-object detections of each video (tables detection_frames and
/// detection_sources, migration 0002). Writes run in the caller's transaction; one
/// Connection per thread.
class DetectionRepository {
public:
    explicit DetectionRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    /// The source row of `videoId`, or nullopt when its detections were never imported.
    std::optional<DetectionSource> source(std::int64_t videoId);
    /// Inserts the frames and then the source row (the marker that the video is complete).
    /// Throws db::Error, for example when the video already has detections.
    void addVideo(const DetectionSource& source, const std::vector<DetectionFrameRow>& frames);
    /// The stored message bytes of every frame of `videoId`, by frame index (empty when none).
    std::vector<DetectionFrameRow> rawFrames(std::int64_t videoId);
    /// Frame `frameIndex` decoded, or nullopt when it is not stored. Throws core::Error when the
    /// stored bytes do not decode.
    std::optional<core::FrameDetections> frame(std::int64_t videoId, std::int64_t frameIndex);
    /// Every stored frame of `videoId` decoded, in frame order.
    std::vector<core::FrameDetections> frames(std::int64_t videoId);

private:
    Connection& m_connection;
};

} // namespace hp::db
