// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/assignmentsolver.h"
#include "core/tracks/quirks.h"
#include "core/tracks/sparseassignment.h"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace hp::core {

/// One matched frame of a track: `frame` is the 0-based index into the video's HOA list,
/// `object` the object's position in that frame's detections (the reference's own
/// `[frame_index, object_index]` representation).
struct TrackEntry {
    std::int32_t frame = 0;
    std::int32_t object = 0;

    friend bool operator==(const TrackEntry&, const TrackEntry&) = default;
};

/// A raw (unsplit) object-of-interaction track (reference §2.1 `get_tracks`).
struct ObjectTrack {
    int index = 0;                   ///< completion order within the video, 0..K-1
    std::vector<TrackEntry> entries; ///< every matched frame, in frame order
    int missCount = 0;               ///< missed frames over the track's life (`buffer`)
    ObjectDetection last;            ///< the last matched detection (`bbox`)
};

/// The constants of `tracking.py`; every comparison is strict, as in the reference.
struct ObjectTrackerOptions {
    double scoreThreshold = 0.2; ///< CONF_THRESH: objects with score > this are confident
    double iouThreshold = 0.4;   ///< IOU_THRESH: a pair is kept when IoU > this
    int frameBuffer = 8;         ///< FRAME_BUFFER: a track closes when its buffer > this
    int minLength = 32;          ///< MIN_TRACK_LENGTH: a track is kept when len > this
    Quirks quirks;               ///< cumulativeMissBuffer applies here
};

/// Links object detections into tracks, one frame at a time (reference §2.1):
///
/// - Cost C[t][j] = -IoU(track t's last box, object j) when object j is confident, else 0,
///   over all objects of the frame; Hungarian assignment (AssignmentSolver); a pair is kept
///   when IoU > 0.4. A match appends [frame, j], replaces the box and increments `len`.
///   Overlaps are sparse, so the pairs are first taken from SparseAssignment (the same pairs
///   whenever it answers) and the dense matrix is solved only when it cannot.
/// - An unmatched track's buffer grows by one; above 8 the track closes and is kept only
///   when len > 32. With Quirks::cumulativeMissBuffer (the reference) the buffer is never
///   reset, so 9 misses in total close a track even if never two in a row; fixed, a match
///   resets it.
/// - Each unmatched confident object starts a track.
///
/// Frame 0 needs no special case: with no active tracks every confident object starts one,
/// as the reference's initialisation does. Memory holds only the active and kept tracks (and
/// the entry buffers of dropped tracks, reused by new ones: a frame allocates nothing once
/// the buffers have grown). Not thread-safe; one tracker per video (or reused, video after
/// video).
class ObjectTracker {
public:
    explicit ObjectTracker(ObjectTrackerOptions options = {});

    /// Adds the objects of the next frame; its frame index is the number of frames added so
    /// far. Object boxes must be valid (see sanitizeDetections).
    void addFrame(std::span<const ObjectDetection> objects);
    /// Ends the video: keeps the active tracks with len > minLength and returns every kept
    /// track, numbered in completion order (closed tracks first, then the survivors in list
    /// order). Resets the tracker for the next video (its buffers are kept).
    std::vector<ObjectTrack> finish();

    int framesAdded() const noexcept { return m_frame; }
    int activeCount() const noexcept { return int(m_active.size()); }

private:
    struct Active {
        ObjectTrack track;
        int buffer = 0;
    };
    /// Keeps a closed track when it is long enough, else recycles its entry buffer.
    void close(ObjectTrack&& track);
    void assign(int rows, int cols);

    ObjectTrackerOptions m_options;
    std::vector<Active> m_active;
    std::vector<ObjectTrack> m_kept;
    std::vector<std::vector<TrackEntry>> m_spareEntries; ///< cleared buffers of dropped tracks
    std::vector<CostEdge> m_edges;                       ///< this frame's non-zero costs, by track
    std::vector<int> m_assigned;                         ///< per active track: its object or -1
    std::vector<double> m_pairCost; ///< per active track: the cost of its pair (0: none)
    std::vector<double> m_cost;     ///< the dense matrix, when SparseAssignment cannot answer
    std::vector<char> m_objectTaken;
    std::vector<int> m_confident; ///< this frame's objects with score > scoreThreshold
    std::vector<double> m_left;   ///< per confident object: its box, one array per side
    std::vector<double> m_top;
    std::vector<double> m_right;
    std::vector<double> m_bottom;
    std::vector<std::pair<int, int>> m_pairs; ///< the overlapping (track, object) pairs
    SparseAssignment m_sparse;
    AssignmentSolver m_solver;
    int m_frame = 0;
};

/// Runs an ObjectTracker over a whole video's frames.
std::vector<ObjectTrack> linkObjectTracks(std::span<const FrameDetections> frames,
                                          const ObjectTrackerOptions& options = {});

} // namespace hp::core
