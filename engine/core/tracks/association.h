// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <cstddef>
#include <span>
#include <vector>

namespace hp::core {

/// The hand-object matcher of reference §1a (`get_hand_object_interactions`).
///
/// Candidate objects are those with `score >= objectThreshold`; a hand with
/// `score <= handThreshold` is skipped (hands of every contact state are matched, as in the
/// vendored copy). Each remaining hand is matched to the candidate whose box centre is nearest
/// (squared Euclidean distance; the first candidate wins a tie) to `hand centre + offset`.
///
/// The match is computed after multiplying x by `scaleX` and y by `scaleY` (boxes and offsets),
/// i.e. in the caller's coordinate space: 1, 1 for normalised coordinates, the frame width and
/// height for pixels. The nearest object depends on the aspect, so callers keep the reference
/// caller's space (object tracks: normalised; ACP hand tracks: pixels).
///
/// Returns one value per hand of `frame`: the index into `frame.objects` of its object, or -1
/// when the hand is skipped or no object is a candidate (the reference crashes there).
/// Pure; thread-safe.
std::vector<int> matchHandsToObjects(const FrameDetections& frame, double objectThreshold,
                                     double handThreshold, double scaleX = 1.0,
                                     double scaleY = 1.0);

/// The same into `matches` (resized to the hand count), for loops that reuse one buffer.
void matchHandsToObjects(const FrameDetections& frame, double objectThreshold, double handThreshold,
                         double scaleX, double scaleY, std::vector<int>& matches);

/// matchHandsToObjects (normalised coordinates) of every frame of a video, computed once: the
/// object tracks of a video share their frames (about 2.5 entries per frame), and a frame's
/// matches do not depend on the track. Memory: one int per hand and one offset per frame.
/// Immutable after construction; thread-safe to read.
class VideoHandMatches {
public:
    VideoHandMatches(std::span<const FrameDetections> frames, double objectThreshold,
                     double handThreshold);

    /// The matches of frame `f` (one per hand of it); `f` must be < the frame count.
    std::span<const int> of(std::size_t f) const noexcept
    {
        return std::span<const int>(m_matches).subspan(m_begin[f], m_begin[f + 1] - m_begin[f]);
    }
    double objectThreshold() const noexcept { return m_objectThreshold; }
    double handThreshold() const noexcept { return m_handThreshold; }

private:
    std::vector<int> m_matches;
    std::vector<std::size_t> m_begin; ///< frames + 1 offsets into m_matches
    double m_objectThreshold;
    double m_handThreshold;
};

} // namespace hp::core
