// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>

#include <vector>

namespace hp::ui {

class VideoAnnotations;

/// One coloured interval of a timeline lane, in 0-based frames [start, end).
struct LaneSpan {
    int start = 0;
    int end = 0; ///< exclusive; end > start
    /// Lane-specific value: the core::HandState of a contact span; unused elsewhere.
    int value = 0;
    /// Row in the source list (VideoAnnotations::tracks, narrations or marks), -1 for none.
    int ref = -1;
};

/// A lane of the timeline: rows of spans, each row sorted by start and free of overlaps, so
/// the spans visible in a frame range are found by binary search and only those are drawn.
struct TimelineLane {
    enum class Kind { LeftHand, RightHand, Tracks, Narrations, Marks };
    Kind kind = Kind::LeftHand;
    QString title;
    std::vector<std::vector<LaneSpan>> rows;

    /// The index of the first span of `row` that ends after `frame` (rows are sorted and
    /// overlap-free, so ends increase too).
    std::size_t firstEndingAfter(std::size_t row, double frame) const;
    /// The span of `row` containing `frame`, or nullptr.
    const LaneSpan* spanAt(std::size_t row, double frame) const;
};

/// The timeline lanes of a video, built once per video (and per contact-score threshold):
/// left- and right-hand contact state, object tracks, narrations, annotated frames.
struct TimelineLanes {
    std::vector<TimelineLane> lanes;
    int frameCount = 0;
};

/// Runs of equal contact state of the `side` hand (0 left, 1 right): per frame the
/// highest-scoring hand of that side with score >= minScore (the first wins a tie); frames
/// without one are gaps. O(frames + hands).
std::vector<LaneSpan> contactSpans(const VideoAnnotations& annotations, int side, double minScore);

/// Packs intervals into rows greedily (each into the first row where it fits after the last
/// span, in start order), at most `maxRows` rows: what does not fit goes to the row that
/// frees up first, where it is clipped to start after the previous span. Spans must be
/// sorted by start.
std::vector<std::vector<LaneSpan>> packRows(const std::vector<LaneSpan>& sorted, int maxRows);

/// All lanes of `annotations` for a video of `frameCount` frames.
TimelineLanes buildLanes(const VideoAnnotations& annotations, int frameCount, double minScore);

} // namespace hp::ui
