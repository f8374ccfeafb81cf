// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/synth/rng.h"
#include "core/synth/scene.h"

#include <string>
#include <vector>

namespace hp::core {

/// Imitates the HOA hand-object detector of Shan et al. as released for EPIC-KITCHENS
/// (reference 1a) on a Scene's ground truth: boxes normalised to [0,1] of the 456x256 frame
/// with per-edge noise and a slow per-object bias, missed frames (single and in bursts, so a
/// tracker's miss buffer matters), confident scores for the objects being interacted with and
/// low, flickering ones for the rest, false positives and low-score clutter, hand side and
/// contact state with occasional errors (more of them right at a contact change), and object
/// offsets from the detected hand centre to the held object's centre plus noise. Hands below
/// score 0.1 and objects below 0.01 are not reported (the detector's thresholds). Coordinates
/// are rounded to float32, as the pickles store them. With `contactDetector`, an object a hand
/// is in contact with (ground truth: the hand holds it and is not in NoContact, or the object
/// is in hand) gets a score level U(0.85, 0.98) per contact, as the hand-object detector the
/// reference uses scores the object in contact; without it the draws are exactly the default
/// world's.
///
/// Stateful (bursts, biases): call next() once per frame, in order. Not thread-safe.
class DetectionSimulator {
public:
    /// Keeps a reference to `scene` (must outlive the simulator); `rng` is copied.
    /// `contactDetector` is SynthConfig::contactDetector (see above).
    DetectionSimulator(const Scene& scene, std::string videoId, const Rng& rng,
                       bool contactDetector = false);

    /// The detections of `frame` (whose ground truth is `truth`), as list entry
    /// `frame.index` of the video's HOA pickle (frame number index + 1). Hands and objects are
    /// sorted by score, highest first.
    FrameDetections next(const SceneFrame& frame, const FrameTruth& truth);

private:
    struct Track {
        double base = 0;         ///< score level while nobody interacts with it
        double level = 0;        ///< score level in the current episode
        int episode = -1;        ///< the episode `level` was drawn for
        bool contact = false;    ///< a hand touched it in the last frame (contactDetector only)
        double contactLevel = 0; ///< score level of the current contact (contactDetector only)
        int burst = 0;           ///< frames left of a run of misses
        double bias[4]{};        ///< slow drift of each edge (fraction of the box size)
    };

    bool missed(int& burst, double burstChance, int longest, double missChance);
    Box noisy(const Box& box, double sd, const double* bias);
    /// True when a hand of `side` starts or stops holding something within 4 frames of `t`.
    bool nearContactChange(HandSide side, double t) const;

    const Scene& m_scene;
    std::string m_videoId;
    Rng m_rng;
    std::vector<Track> m_objects;
    std::vector<double> m_decorBase;
    int m_handBurst[2]{};
    bool m_contactDetector = false;
};

} // namespace hp::core
