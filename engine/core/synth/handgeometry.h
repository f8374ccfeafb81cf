// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/synth/objectgeometry.h"
#include "core/synth/shape.h"

namespace hp::core {

/// An articulated hand: the wrist (world units), the direction the fingers point (radians,
/// y down) and how closed it is (0 flat .. 1 fist; every finger joint and the thumb follow).
struct HandPose {
    Vec2 wrist;
    double angle = -1.5707963267948966;
    double closure = 0.2;
};

/// A participant's hands: skin tone, sleeve colour and size.
struct HandLook {
    Color skin{120, 160, 205};
    Color sleeve{90, 60, 40};
    double scale = 1.0;
};

/// The hand (palm, four three-segment fingers, two-segment thumb) and its arm (forearm and
/// upper arm bent at an elbow placed by two-link inverse kinematics from `shoulder`), in
/// world units. Hand parts are Part::Hand, arm parts Part::Arm. Pure.
Shape handShape(HandSide side, const HandPose& pose, Vec2 shoulder, const HandLook& look);

/// The pose whose fingers close on `anchor` (wrist placed back along the anchor direction by
/// the reach of the fingers at the anchor's closure). Pure.
HandPose poseForAnchor(const Anchor& anchor, const HandLook& look);

/// Blend of two hand poses (angle along the shorter way round).
HandPose mixHandPoses(const HandPose& a, const HandPose& b, double t) noexcept;

} // namespace hp::core
