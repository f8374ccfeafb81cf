// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <optional>
#include <span>
#include <vector>

namespace hp::core {

/// One element of the ACP per-frame metadata (reference §2.3 and the 4-tuple of §1b), with
/// normalised ltrb boxes. `objects`/`objectScores` are every object of the frame when a hand
/// was kept, else empty.
struct AcpFrame {
    int frame = 0; ///< 0-based HOA index; the reference names it frame_{frame+1:010d}.jpg
    std::optional<Box> leftHand;
    std::optional<Box> rightHand;
    std::vector<Box> objects;
    std::vector<float> objectScores;

    friend bool operator==(const AcpFrame&, const AcpFrame&) = default;
};

/// `generate_metadata.py` for one video: one AcpFrame for every frame with at least one hand.
/// Per side, the highest-scoring hand with score > 0 (first wins a tie), among the hands in
/// contact (state PortableObject or StationaryObject) when `contactOnly` (the `--contact`
/// configuration the reference uses), else among all hands. Objects are copied only when at
/// least one side has a hand. Detections with a negative score (rejected by
/// sanitizeDetections) are left out. Pure; thread-safe.
std::vector<AcpFrame> acpFrames(std::span<const FrameDetections> frames, bool contactOnly = true);

} // namespace hp::core
