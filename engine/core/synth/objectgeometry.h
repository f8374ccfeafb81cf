// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/synth/sceneobject.h"
#include "core/synth/shape.h"

namespace hp::core {

/// Where on an object a hand takes hold.
enum class Grip : std::uint8_t {
    Main,   ///< the handle or knob of a fixture, the handle of a tool, the body of the rest
    Lid,    ///< the lid or cap of a jar or bottle
    Steady, ///< holding a jar or vegetable still while the other hand works on it
};

/// A hold: the point the fingers close on (world units), the direction the fingers point
/// (radians, y down) and how closed the hand is (0 flat .. 1 fist).
struct Anchor {
    Vec2 point;
    double angle = 0;
    double closure = 0.5;
};

/// Everything drawn for `object` in `pose`, in world units and back-to-front order. The same
/// shape gives the rendered pixels, the true box (objectBounds) and the ROI regions, so the
/// ground truth always matches the picture. Pure; safe to call from any thread.
Shape objectShape(const SceneObject& object, const ObjectPose& pose);

/// The hold a hand of `side` takes on `object` in `pose` (pure). Grips an object does not
/// have (a lid on a knife) fall back to Main.
Anchor objectAnchor(const SceneObject& object, const ObjectPose& pose, Grip grip, HandSide side);

/// A vegetable's k-th cut in cutting order (0 = first), as the world point in the middle of
/// the cut line; the knife's working point goes there.
Vec2 cutPoint(const SceneObject& vegetable, const ObjectPose& pose, int k);

/// The pose that puts a tool's working point (the middle of a knife's edge, a spoon's bowl)
/// at `point` with the tool turned by `angle`; other state values are copied from `pose`.
ObjectPose toolPoseAt(const SceneObject& tool, const ObjectPose& pose, Vec2 point, double angle);

} // namespace hp::core
