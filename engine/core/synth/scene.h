// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/synth/kitchen.h"
#include "core/synth/script.h"
#include "core/synth/synthconfig.h"

#include <array>
#include <vector>

namespace hp::core {

/// One object at one instant: pose, what is drawn, and its full (unclipped) box, in world units.
struct ObjectFrame {
    ObjectPose pose;
    Shape shape;
    Box box;
    bool inHand = false;
    int episode = -1; ///< the episode acting on it now, or -1
};

/// One hand at one instant (world units). `object` is the object it holds, or -1.
struct HandFrame {
    HandSide side = HandSide::Left;
    HandPose pose;
    Shape shape;
    Box box;
    int object = -1;
};

/// The whole world at one frame, ready to render: camera, exposure, objects (by id), hands
/// (by HandSide value) and the back-to-front drawing order of the objects.
struct SceneFrame {
    int index = 0;
    double time = 0;
    Vec2 camera;         ///< world position of the view's top-left corner
    double exposure = 1; ///< brightness factor (auto-exposure drift)
    std::vector<ObjectFrame> objects;
    std::array<HandFrame, 2> hands;
    std::vector<int> drawOrder;
};

/// Ground truth of an object in one frame, in the HOA's normalised coordinates ([0,1] of
/// the view, clipped); `visible` is the fraction of the full box inside the view.
struct ObjectTruth {
    int id = 0;
    Box box;
    double visible = 0;
    StateLabels states;
    ObjectPose pose;
    bool inHand = false;
    int episode = -1;
};

/// Ground truth of a hand in one frame (normalised, clipped). `offset` is the normalised
/// vector from the hand box centre to the held object's box centre, clipped to [-1,1]
/// (reference 1a), zero when the hand holds nothing.
struct HandTruth {
    HandSide side = HandSide::Left;
    Box box;
    double visible = 0;
    HandState state = HandState::NoContact;
    int object = -1;
    Vec2 offset;
};

/// What is true in one frame: the objects and hands that are at least partly in view.
struct FrameTruth {
    int index = 0;
    std::vector<ObjectTruth> objects;
    std::vector<HandTruth> hands;
};

/// The random stream of video `video` of participant `participant`: keyed by the two
/// indices only, so a video is the same whatever the number of videos or the frame size.
Rng videoStream(const SynthConfig& config, int participant, int video);

/// One video's world: the kitchen, its objects and the planned script. Immutable once built;
/// frame() and truth() are pure and may run on several threads at once.
class Scene {
public:
    Scene(Kitchen kitchen, std::vector<SceneObject> objects, Script script, FrameRate fps,
          int frames);

    /// The scene of video `video` of participant `participant` under `config` (its seed,
    /// duration and frame rate); independent of the video size.
    static Scene make(const SynthConfig& config, int participant, int video);

    /// Evaluates frame `index` (0-based; time index / fps).
    SceneFrame frame(int index) const;
    /// Normalised ground truth of an evaluated frame.
    FrameTruth truth(const SceneFrame& frame) const;

    const Kitchen& kitchen() const noexcept { return m_kitchen; }
    const std::vector<SceneObject>& objects() const noexcept { return m_objects; }
    const Script& script() const noexcept { return m_script; }
    FrameRate fps() const noexcept { return m_fps; }
    int frameCount() const noexcept { return m_frames; }

private:
    Vec2 cameraAt(double t) const;
    ObjectPose objectPoseAt(int id, double t) const;
    HandPose handPoseAt(HandSide side, double t, Vec2 camera, int& holding) const;

    Kitchen m_kitchen;
    std::vector<SceneObject> m_objects;
    Script m_script;
    FrameRate m_fps;
    int m_frames = 0;
};

} // namespace hp::core
