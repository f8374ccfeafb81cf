// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/synth/handgeometry.h"
#include "core/synth/kitchen.h"
#include "core/synth/objectgeometry.h"
#include "core/synth/rng.h"
#include "core/synth/sceneobject.h"

#include <array>
#include <string_view>
#include <vector>

namespace hp::core {

/// What the hands do in one episode.
enum class Action : std::uint8_t {
    Open,      ///< open a drawer, cupboard, fridge or microwave (one hand)
    Close,     ///< close it again
    PickPlace, ///< lift a portable object, carry it, put it down elsewhere
    RemoveLid, ///< one hand holds a jar or bottle, the other unscrews the lid and sets it aside
    PutLid,    ///< the reverse
    Cut,       ///< one hand holds a vegetable, the other cuts it into pieces with a knife
    Peel,      ///< the same with peeling strokes
};

std::string_view actionName(Action action) noexcept; ///< "open", "pick-place", "cut", ...

/// One interaction: from the first reach to the moment the last hand is back at rest.
/// `objects[0]` is the object acted on; a knife used as a tool follows. Times in seconds.
struct Episode {
    int id = 0;
    Action action = Action::Open;
    std::vector<int> objects;
    std::vector<HandSide> hands;
    double start = 0;   ///< first hand starts reaching
    double contact = 0; ///< first hand touches
    double release = 0; ///< last hand lets go
    double end = 0;     ///< last hand back at rest
};

/// An object's pose at `time`; poses between keys are eased (smoothstep).
struct PoseKey {
    double time = 0;
    ObjectPose pose;
};

/// A hand pose either in the world or relative to the camera (`inView`, for resting hands,
/// which move with the head).
struct HandTarget {
    HandPose pose;
    bool inView = false;
};

/// A stretch of a hand's timeline: moving from one target to another, or holding an object
/// (the hand follows the object's anchor).
struct HandSegment {
    enum class Kind : std::uint8_t { Move, Hold };
    Kind kind = Kind::Move;
    double start = 0;
    double end = 0;
    HandTarget from; ///< Move
    HandTarget to;   ///< Move
    double arc = 0;  ///< Move: sideways bulge of the path (world units)
    int object = -1; ///< Hold
    Grip grip = Grip::Main;
};

struct CameraKey {
    double time = 0;
    Vec2 position; ///< world position of the view's top-left corner
};

/// Everything that happens in one video, planned ahead: object keyframes, each hand's
/// segments, camera keys and the episodes. Plain data; evaluated frame by frame by Scene.
struct Script {
    double duration = 0;
    std::vector<std::vector<PoseKey>> objectKeys;  ///< per object id, by time
    std::array<std::vector<HandSegment>, 2> hands; ///< by HandSide value, by time
    std::array<HandTarget, 2> initialRest;
    std::vector<CameraKey> camera;
    std::vector<Episode> episodes;
    /// Head jitter (3 sines per axis) and auto-exposure drift (2 sines): amplitude, Hz, phase.
    std::array<std::array<double, 3>, 6> jitter{};
    std::array<std::array<double, 3>, 2> exposure{};
};

/// Plans `duration` seconds of interactions in `kitchen` with `objects` from `rng` (pure:
/// same inputs, same script). Episodes follow one another with short pauses; each picks an
/// object whose state can change (a closed drawer opens, an open one closes, a whole
/// vegetable gets cut) and the hand on its side. The first episode is compressed to fit a
/// short video.
Script planScript(const Kitchen& kitchen, const std::vector<SceneObject>& objects, double duration,
                  const Rng& rng);

} // namespace hp::core
