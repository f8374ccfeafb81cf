// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/tracks/acpframes.h"
#include "core/tracks/handtracks.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/videominer.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

/// One strip segment of a stored track (table track_segments).
struct TrackSegmentRecord {
    std::int64_t id = 0;
    std::int64_t trackId = 0;
    int segmentIndex = 0;
    std::string name;        ///< 'P01_01_01_0_0'
    core::SampleRange range; ///< over the track's samples
    int handCount = 0;
    std::string objectStrip; ///< relative to the project's data folder; empty when none
    std::string handStrip;
};

/// A stored object track with everything mined for it.
struct ObjectTrackRecord {
    std::int64_t id = 0;
    std::int64_t videoId = 0;
    core::MinedObjectTrack track; ///< entries, misses, last box, samples, segment ranges
    std::vector<TrackSegmentRecord> segments;
};

/// A stored ACP hand track.
struct HandTrackRecord {
    std::int64_t id = 0;
    std::int64_t videoId = 0;
    core::HandTrack track;
    std::vector<TrackSegmentRecord> segments;
};

/// What `mine` recorded for one video and kind (table mining_runs).
struct MiningRunRecord {
    std::int64_t videoId = 0;
    std::string kind;       ///< 'objects', 'hands' or 'acp-frames'
    std::string settings;   ///< JSON
    std::string summary;    ///< JSON
    std::string stripDir;   ///< relative to the data folder; empty without strips
    std::string finishedAt; ///< ISO-8601 UTC, set by the database
};

/// Mined tracks, their strip segments, ACP frames and mining runs (migration 0003). Writes
/// run in the caller's transaction (use db::writeTransaction so a replace is atomic); one
/// Connection per thread. Reads throw core::Error naming the table row when a stored blob
/// does not decode.
class TrackRepository {
public:
    explicit TrackRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    std::optional<MiningRunRecord> run(std::int64_t videoId, std::string_view kind);

    /// Replaces the object tracks of `videoId` (with their segments) and its 'objects' run.
    /// `segments[k]` belongs to `tracks[k]`; strip paths are stored as `stripPrefix` + the
    /// path the miner gave (empty paths stay NULL).
    void replaceObjectTracks(std::int64_t videoId, std::span<const core::MinedObjectTrack> tracks,
                             std::span<const std::vector<core::SegmentStrips>> segments,
                             std::string_view stripPrefix, const MiningRunRecord& run);
    /// Replaces the hand tracks of `videoId` and its 'hands' run (the same way).
    void replaceHandTracks(std::int64_t videoId, std::span<const core::HandTrack> tracks,
                           std::span<const std::vector<core::SegmentStrips>> segments,
                           std::string_view stripPrefix, const MiningRunRecord& run);
    /// Replaces the ACP frames of `videoId` and its 'acp-frames' run.
    void replaceAcpFrames(std::int64_t videoId, std::span<const core::AcpFrame> frames,
                          const MiningRunRecord& run);

    /// Calls `visit` for each object track of `videoId` in track_index (completion) order,
    /// one at a time, so exporting a long video needs the memory of one track.
    void forEachObjectTrack(std::int64_t videoId,
                            const std::function<void(const ObjectTrackRecord&)>& visit);
    std::vector<HandTrackRecord> handTracks(std::int64_t videoId);
    std::vector<core::AcpFrame> acpFrames(std::int64_t videoId);

    /// The segment called `name` ('P01_01_01_0_0'), or nullopt.
    std::optional<TrackSegmentRecord> segment(std::string_view name);
    /// Every segment of one kind ('object' or 'hand') in the project, ordered by name (the
    /// order the reference's track lists use).
    std::vector<TrackSegmentRecord> segments(std::string_view trackKind);

private:
    void replaceTracks(std::int64_t videoId, std::string_view trackKind);
    void insertSegments(std::int64_t trackId, std::span<const core::SegmentStrips> segments,
                        std::string_view stripPrefix);
    std::vector<TrackSegmentRecord> segmentsOf(std::int64_t trackId);
    void saveRun(const MiningRunRecord& run);

    Connection& m_connection;
};

} // namespace hp::db
