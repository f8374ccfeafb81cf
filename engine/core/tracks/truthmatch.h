// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/objecttracker.h"

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

namespace hp::core {

/// A true object track of a synthetic video (`handprobe synth`, ground_truth/<VID>.json):
/// frames [start, end] (inclusive) and the object's true box in each (nullopt where it is out
/// of view).
struct TruthTrack {
    int id = 0;
    int object = 0;
    int start = 0;
    int end = 0;
    std::vector<std::optional<Box>> boxes; ///< end - start + 1 values

    int length() const noexcept { return end - start + 1; }
};

/// Reads `object_tracks` and the per-frame object boxes of a synth ground-truth file.
/// Throws FileError naming the file when it is missing or not such a document.
std::vector<TruthTrack> readTruthTracks(const std::filesystem::path& file);

/// One mined track paired with one true track.
struct TrackMatch {
    int mined = 0;          ///< index into the mined tracks
    int truth = 0;          ///< index into the true tracks
    double iou = 0;         ///< spatio-temporal IoU
    double lengthRatio = 0; ///< mined entries / true length
};

/// The result of matching mined tracks to true tracks. Counts add up over videos (operator+=).
struct TruthMatching {
    long long minedTracks = 0;
    long long truthTracks = 0;
    std::vector<TrackMatch> matches;

    double precision() const noexcept;       ///< matched / mined (1 when nothing was mined)
    double recall() const noexcept;          ///< matched / true (1 when nothing is true)
    double meanLengthRatio() const noexcept; ///< over the matches (0 without any)
    TruthMatching& operator+=(const TruthMatching& other);
};

/// Spatio-temporal IoU of a mined track and a true track: the sum over the frames of both of
/// the box IoU (the mined track's matched detection against the true box; 0 on frames one of
/// them lacks) divided by the frames of the union of their spans ([first entry, last entry]
/// and [start, end]).
double trackIou(const ObjectTrack& mined, std::span<const FrameDetections> frames,
                const TruthTrack& truth);

/// One-to-one matching (AssignmentSolver on -IoU) of `mined` (tracks of `frames`) to `truth`;
/// pairs with trackIou >= `threshold` count as matches. A true track broken into pieces
/// matches at most one piece, so fragmentation lowers recall and precision.
TruthMatching matchTracksToTruth(std::span<const ObjectTrack> mined,
                                 std::span<const FrameDetections> frames,
                                 std::span<const TruthTrack> truth, double threshold = 0.5);

} // namespace hp::core
