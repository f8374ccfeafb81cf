// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/quirks.h"

#include <span>
#include <vector>

namespace hp::core {

/// The flags of `hoa_tracks.py` (reference §2.2).
struct HandTrackOptions {
    double minScore = 0.8; ///< maxhandscore: a hand counts when its score is > this
    double dilation = 1.5; ///< smoothed width and height are multiplied by this
    int minRunLength = 20; ///< runs are kept when they have more than this many frames
    Quirks quirks;         ///< runEndDropsLastFrame applies here
};

/// One ACP hand track: a maximal run [start, end) of frames whose smoothed hand of `side` is
/// valid. Per-frame vectors have end - start values.
struct HandTrack {
    int index = 0; ///< per video: left tracks first, then right, in frame order
    HandSide side = HandSide::Left;
    int start = 0;              ///< 0-based HOA index, inclusive
    int end = 0;                ///< exclusive
    int sampleRate = 1;         ///< crops are taken every sampleRate frames of the run
    std::vector<Box> boxes;     ///< smoothed, dilated, clipped to [0,1] (normalised)
    std::vector<double> scores; ///< smoothed scores
    std::vector<int> hands;     ///< the raw hand picked in each frame, -1 where none
    std::vector<int> objects;   ///< that hand's object (matched in pixels), -1 where none

    int frameCount() const noexcept { return end - start; }
    /// Frames start, start + sampleRate, ... below end (`run[::sample_rate]`).
    std::vector<int> sampledFrames() const;
};

/// Mines the ACP hand tracks of one video (reference §2.2), for LEFT then RIGHT:
/// 1. per frame, the hand of that side with the highest score > 0.8 (first wins a tie): its
///    box and score, else NaN; its object by matchHandsToObjects(0, 0) in pixels
///    (`width` x `height`, the video resolution);
/// 2. widths, heights, x- and y-centres and scores each smoothed with
///    nanMedianFilter(window = 2 * handSampleRate(fps)); w and h times 1.5; ltrb rebuilt
///    from the smoothed centre and clipped to [0,1]; a NaN score marks the frame invalid;
/// 3. maximal runs of valid frames [start, end), kept when end - start > 20. With
///    Quirks::runEndDropsLastFrame a run reaching the last frame ends at n-1.
/// Pure; thread-safe. Throws InvalidArgument when width or height is not positive.
std::vector<HandTrack> mineHandTracks(std::span<const FrameDetections> frames, double fps,
                                      int width, int height, const HandTrackOptions& options = {});

} // namespace hp::core
