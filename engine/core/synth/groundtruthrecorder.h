// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/synth/scene.h"

#include <string>
#include <vector>

namespace hp::core {

/// A true object track: the frames (0-based, inclusive) of one episode during which its
/// object is at least half in view, as one unbroken run longer than 32 frames, the
/// reference tracker's minimum (reference 2.1). These are the tracks a miner should find.
struct TrueObjectTrack {
    int id = 0;
    int object = 0;
    int episode = 0;
    int start = 0;
    int end = 0;
    int length() const noexcept { return end - start + 1; }
};

/// A true hand track: a run of frames in which one hand is at least 30 % in view (what the
/// simulated detector needs to see it), longer than 20 frames (ACP's rule, reference 2.2).
struct TrueHandTrack {
    HandSide side = HandSide::Left;
    int start = 0;
    int end = 0;
    int length() const noexcept { return end - start + 1; }
};

/// One true region of an ROI-annotated frame (not core::RoiRegion, an annotator's outline): the
/// object, which of its parts are regions, the mask file (relative to the ground_truth folder), its
/// positive pixel count and box.
struct TrueRoiRegion {
    int object = 0;
    std::vector<std::string> parts;
    std::string mask;
    long long pixels = 0;
    Box box; ///< normalised, of the positive pixels
};

/// An ROI-annotated frame: the mask of all regions (EPIC-ROI values 0/255, 128 for hands)
/// and one mask per object with a visible region.
struct RoiFrame {
    int frame = 0;
    std::string mask;
    std::string image; ///< the still (relative to the ground_truth folder); empty: none
    long long positive = 0;
    long long hands = 0;
    std::vector<TrueRoiRegion> regions;
};

/// An EPIC-STATES-style label: an object crop (its true box) in one frame with its states.
struct StateLabel {
    int frame = 0;
    int object = 0;
    std::vector<std::string> states;
    Box box;
};

/// Collects one video's ground truth frame by frame and writes it as JSON. Not thread-safe.
class GroundTruthRecorder {
public:
    /// `roiExtent` says what each object's "regions" list names (see RoiExtent).
    GroundTruthRecorder(const Scene& scene, std::string videoId, std::string participantId,
                        int width, int height, RoiExtent roiExtent);

    /// Adds the truth of the next frame (frames in order from 0). Every `labelStride`-th
    /// frame also yields state labels for objects at least 80 % in view and not half-way.
    void add(const FrameTruth& truth);
    void addRoiFrame(RoiFrame frame);

    std::vector<TrueObjectTrack> objectTracks() const;
    std::vector<TrueHandTrack> handTracks() const;
    const std::vector<FrameTruth>& frames() const noexcept { return m_frames; }
    const std::vector<RoiFrame>& roiFrames() const noexcept { return m_roi; }
    const std::vector<StateLabel>& stateLabels() const noexcept { return m_labels; }
    long long handBoxes() const noexcept { return m_handBoxes; }
    long long objectBoxes() const noexcept { return m_objectBoxes; }

    /// The whole document (see docs/synth.md): video facts, objects, episodes, true tracks,
    /// per-frame boxes and states, ROI frames. Deterministic: same input, same bytes.
    std::string json() const;

private:
    const Scene& m_scene;
    std::string m_videoId;
    std::string m_participantId;
    int m_width;
    int m_height;
    RoiExtent m_roiExtent;
    int m_labelStride;
    std::vector<FrameTruth> m_frames;
    std::vector<RoiFrame> m_roi;
    std::vector<StateLabel> m_labels;
    long long m_handBoxes = 0;
    long long m_objectBoxes = 0;
};

/// Rounds to 6 decimals (sub-pixel at 1920 px) so the JSON stays small and stable.
double roundGt(double value) noexcept;

} // namespace hp::core
