// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <span>

namespace hp::core {

/// The score given to a rejected detection: below every threshold the miners use (> 0.2,
/// >= 0.1, > 0.8, > 0), so it is never tracked, matched or reported.
inline constexpr float kRejectedScore = -1.0f;

/// What sanitizeDetections changed.
struct DetectionCleanup {
    long long clipped = 0;  ///< boxes or offsets moved into range
    long long rejected = 0; ///< detections neutralised

    DetectionCleanup& operator+=(const DetectionCleanup& o) noexcept
    {
        clipped += o.clipped;
        rejected += o.rejected;
        return *this;
    }
};

/// Makes detections from files safe to mine. Finite boxes outside [0,1] are clipped to it and
/// offsets outside [-1,1] to that (the ranges the HOA converter guarantees). A detection
/// with a non-finite or inverted box (left > right or top > bottom), a NaN score or a
/// non-finite offset is rejected: its box becomes (0,0,0,0) and its score kRejectedScore.
/// Rejected detections stay in place so object and hand indices keep their meaning.
DetectionCleanup sanitizeDetections(std::span<FrameDetections> frames) noexcept;

} // namespace hp::core
