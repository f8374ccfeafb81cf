// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hp::core {

namespace {

double smooth(double u) noexcept
{
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3 - 2 * u);
}

/// Index of the last element whose start (via `time`) is <= t, or -1.
template <typename T, typename TimeOf>
int lastAtOrBefore(const std::vector<T>& items, double t, TimeOf time)
{
    const auto it =
        std::upper_bound(items.begin(), items.end(), t,
                         [&](double value, const T& item) { return value < time(item); });
    return int(it - items.begin()) - 1;
}

double sines(const std::array<double, 3>& s, double t) noexcept
{
    return s[0] * std::sin(2 * std::numbers::pi * s[1] * t + s[2]);
}

Box normalised(const Box& world, Vec2 camera) noexcept
{
    return {(world.left - camera.x) / kViewWidth, (world.top - camera.y) / kViewHeight,
            (world.right - camera.x) / kViewWidth, (world.bottom - camera.y) / kViewHeight};
}

/// The clipped box and the fraction of the full box that is inside [0,1]^2.
Box clipToView(const Box& box, double& visible) noexcept
{
    const Box clipped = box.clamped(0, 1);
    const double full = box.area();
    visible = full > 0 ? std::clamp(clipped.area() / full, 0.0, 1.0) : 0.0;
    return clipped;
}

} // namespace

Scene::Scene(Kitchen kitchen, std::vector<SceneObject> objects, Script script, FrameRate fps,
             int frames)
    : m_kitchen(std::move(kitchen))
    , m_objects(std::move(objects))
    , m_script(std::move(script))
    , m_fps(fps)
    , m_frames(frames)
{
}

Rng videoStream(const SynthConfig& config, int participant, int video)
{
    return Rng(config.seed)
        .fork("video")
        .fork(std::uint64_t(participant) * 1000 + std::uint64_t(video));
}

Scene Scene::make(const SynthConfig& config, int participant, int video)
{
    // A participant's videos share the kitchen.
    Kitchen kitchen =
        makeKitchen(participant, Rng(config.seed).fork("kitchen").fork(std::uint64_t(participant)));
    const Rng videoRng = videoStream(config, participant, video);
    std::vector<SceneObject> objects = furnish(kitchen, videoRng.fork("objects"));
    const int frames = config.framesPerVideo();
    Script script =
        planScript(kitchen, objects, frames / config.fps.value(), videoRng.fork("script"));
    return Scene(std::move(kitchen), std::move(objects), std::move(script), config.fps, frames);
}

Vec2 Scene::cameraAt(double t) const
{
    const auto& keys = m_script.camera;
    Vec2 p = keys.front().position;
    const int i = lastAtOrBefore(keys, t, [](const CameraKey& k) { return k.time; });
    if (i >= 0 && i + 1 < int(keys.size())) {
        const CameraKey& a = keys[std::size_t(i)];
        const CameraKey& b = keys[std::size_t(i + 1)];
        const double s = smooth((t - a.time) / std::max(1e-9, b.time - a.time));
        p = {a.position.x + (b.position.x - a.position.x) * s,
             a.position.y + (b.position.y - a.position.y) * s};
    } else if (i >= 0) {
        p = keys.back().position;
    }
    const auto& j = m_script.jitter;
    p.x += sines(j[0], t) + sines(j[1], t) + sines(j[2], t);
    p.y += 0.6 * (sines(j[3], t) + sines(j[4], t) + sines(j[5], t));
    return {std::clamp(p.x, 0.0, m_kitchen.width - kViewWidth),
            std::clamp(p.y, 0.0, m_kitchen.height - kViewHeight)};
}

ObjectPose Scene::objectPoseAt(int id, double t) const
{
    const auto& keys = m_script.objectKeys[std::size_t(id)];
    if (keys.empty())
        return {m_objects[std::size_t(id)].home};
    const int i = lastAtOrBefore(keys, t, [](const PoseKey& k) { return k.time; });
    if (i < 0)
        return keys.front().pose;
    if (i + 1 >= int(keys.size()))
        return keys.back().pose;
    const PoseKey& a = keys[std::size_t(i)];
    const PoseKey& b = keys[std::size_t(i + 1)];
    return mixPoses(a.pose, b.pose, smooth((t - a.time) / std::max(1e-9, b.time - a.time)));
}

HandPose Scene::handPoseAt(HandSide side, double t, Vec2 camera, int& holding) const
{
    holding = -1;
    // Resting hands sway a little and move with the head.
    const double phase = side == HandSide::Left ? 0.0 : 2.1;
    const auto resolve = [&](const HandTarget& target) {
        HandPose p = target.pose;
        if (target.inView) {
            p.wrist.x += camera.x + 2.0 * std::sin(1.1 * t + phase);
            p.wrist.y += camera.y + 1.5 * std::sin(0.7 * t + 2 * phase);
        }
        return p;
    };
    const auto& segments = m_script.hands[std::size_t(side)];
    const int i = lastAtOrBefore(segments, t, [](const HandSegment& s) { return s.start; });
    if (i < 0)
        return resolve(m_script.initialRest[std::size_t(side)]);
    const HandSegment& seg = segments[std::size_t(i)];
    if (seg.kind == HandSegment::Kind::Hold) {
        const double at = std::min(t, seg.end);
        if (t <= seg.end)
            holding = seg.object;
        const SceneObject& o = m_objects[std::size_t(seg.object)];
        return poseForAnchor(objectAnchor(o, objectPoseAt(seg.object, at), seg.grip, side),
                             m_kitchen.hands);
    }
    if (t >= seg.end)
        return resolve(seg.to);
    const double s = smooth((t - seg.start) / std::max(1e-9, seg.end - seg.start));
    const HandPose from = resolve(seg.from);
    const HandPose to = resolve(seg.to);
    HandPose p = mixHandPoses(from, to, s);
    // A curved path, and the hand opens on the way before it closes on the object.
    const double dx = to.wrist.x - from.wrist.x;
    const double dy = to.wrist.y - from.wrist.y;
    const double d = std::max(1e-6, std::hypot(dx, dy));
    const double bulge = seg.arc * std::sin(std::numbers::pi * s);
    p.wrist.x += -dy / d * bulge;
    p.wrist.y += dx / d * bulge;
    p.closure = std::clamp(p.closure - 0.15 * std::sin(std::numbers::pi * s), 0.0, 1.0);
    return p;
}

SceneFrame Scene::frame(int index) const
{
    SceneFrame f;
    f.index = index;
    f.time = index / m_fps.value();
    f.camera = cameraAt(f.time);
    f.exposure = 1;
    for (const auto& drift : m_script.exposure)
        f.exposure += sines(drift, f.time);

    f.objects.resize(m_objects.size());
    for (const SceneObject& o : m_objects) {
        ObjectFrame& of = f.objects[std::size_t(o.id)];
        of.pose = objectPoseAt(o.id, f.time);
        of.shape = objectShape(o, of.pose);
        of.box = objectBounds(of.shape);
        for (const Episode& e : m_script.episodes) {
            if (f.time >= e.start && f.time <= e.end &&
                std::find(e.objects.begin(), e.objects.end(), o.id) != e.objects.end()) {
                of.episode = e.id;
                break;
            }
        }
    }
    for (const HandSide side : {HandSide::Left, HandSide::Right}) {
        HandFrame& h = f.hands[std::size_t(side)];
        h.side = side;
        h.pose = handPoseAt(side, f.time, f.camera, h.object);
        // Shoulders are below the view, either side of the chin.
        const Vec2 shoulder{f.camera.x + (side == HandSide::Left ? 80.0 : kViewWidth - 80),
                            f.camera.y + 420};
        h.shape = handShape(side, h.pose, shoulder, m_kitchen.hands);
        h.box = objectBounds(h.shape);
        if (h.object >= 0)
            f.objects[std::size_t(h.object)].inHand = true;
    }

    // Fixtures at the back, then objects on the counter from back to front, then held ones.
    for (const SceneObject& o : m_objects)
        f.drawOrder.push_back(o.id);
    std::stable_sort(f.drawOrder.begin(), f.drawOrder.end(), [&](int a, int b) {
        const auto rank = [&](int id) {
            const SceneObject& o = m_objects[std::size_t(id)];
            const ObjectFrame& of = f.objects[std::size_t(id)];
            if (isStationary(o.category))
                return 0.0;
            return (of.inHand ? 1000.0 : 1.0) + of.pose.center.y + o.size.y / 2;
        };
        return rank(a) < rank(b);
    });
    return f;
}

FrameTruth Scene::truth(const SceneFrame& f) const
{
    FrameTruth t;
    t.index = f.index;
    std::vector<Box> clippedById(m_objects.size());
    for (const SceneObject& o : m_objects) {
        const ObjectFrame& of = f.objects[std::size_t(o.id)];
        ObjectTruth ot;
        ot.id = o.id;
        ot.box = clipToView(normalised(of.box, f.camera), ot.visible);
        clippedById[std::size_t(o.id)] = ot.box;
        if (ot.visible <= 0)
            continue;
        ot.states = stateLabels(o, of.pose, of.inHand);
        ot.pose = of.pose;
        ot.inHand = of.inHand;
        ot.episode = of.episode;
        t.objects.push_back(std::move(ot));
    }
    for (const HandFrame& h : f.hands) {
        HandTruth ht;
        ht.side = h.side;
        ht.box = clipToView(normalised(h.box, f.camera), ht.visible);
        if (ht.visible <= 0)
            continue;
        ht.object = h.object;
        if (h.object >= 0) {
            ht.state = isStationary(m_objects[std::size_t(h.object)].category)
                           ? HandState::StationaryObject
                           : HandState::PortableObject;
            const Vec2 oc = clippedById[std::size_t(h.object)].center();
            const Vec2 hc = ht.box.center();
            ht.offset = {std::clamp(oc.x - hc.x, -1.0, 1.0), std::clamp(oc.y - hc.y, -1.0, 1.0)};
        }
        t.hands.push_back(ht);
    }
    return t;
}

} // namespace hp::core
