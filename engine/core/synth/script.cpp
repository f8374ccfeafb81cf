// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/script.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace hp::core {

std::string_view actionName(Action action) noexcept
{
    switch (action) {
    case Action::Open:
        return "open";
    case Action::Close:
        return "close";
    case Action::PickPlace:
        return "pick-place";
    case Action::RemoveLid:
        return "remove-lid";
    case Action::PutLid:
        return "put-lid";
    case Action::Cut:
        return "cut";
    case Action::Peel:
        return "peel";
    }
    return "unknown";
}

namespace {

HandSide other(HandSide side) noexcept
{
    return side == HandSide::Left ? HandSide::Right : HandSide::Left;
}

std::size_t idx(HandSide side) noexcept
{
    return std::size_t(side);
}

/// One candidate episode with its selection weight.
struct Choice {
    Action action;
    int object;
    int tool = -1;
    double weight;
};

/// Plans episodes one after another, keeping the current pose of every object, where each
/// hand rests and where the camera looks.
class Planner {
public:
    Planner(const Kitchen& kitchen, const std::vector<SceneObject>& objects, double duration,
            const Rng& rng)
        : m_kitchen(&kitchen)
        , m_objects(&objects)
        , m_rng(rng)
    {
        m_script.duration = duration;
        m_script.objectKeys.resize(objects.size());
        for (const SceneObject& o : objects)
            m_current.push_back({o.home});
        for (auto& axis : m_script.jitter)
            axis = {m_rng.uniform(0.4, 1.6), m_rng.uniform(0.3, 2.5),
                    m_rng.uniform(0, 2 * std::numbers::pi)};
        for (auto& drift : m_script.exposure)
            drift = {m_rng.uniform(0.01, 0.025), m_rng.uniform(0.03, 0.15),
                     m_rng.uniform(0, 2 * std::numbers::pi)};
        for (const HandSide side : {HandSide::Left, HandSide::Right}) {
            m_rest[idx(side)] = restTarget(side);
            m_script.initialRest[idx(side)] = m_rest[idx(side)];
        }
        m_camera = {m_rng.uniform(0, kitchen.width - kViewWidth),
                    m_rng.uniform(30, kitchen.height - kViewHeight)};
        m_script.camera.push_back({0, m_camera});
    }

    Script run()
    {
        const double duration = m_script.duration;
        m_time = m_rng.uniform(0.2, 0.5);
        while (true) {
            const std::optional<Choice> choice = choose();
            if (!choice)
                break;
            // Plan on a copy; keep it if it fits, else compress the first episode or stop.
            Planner attempt = *this;
            attempt.plan(*choice, 1.0);
            if (attempt.m_time <= duration - 0.15) {
                *this = std::move(attempt);
            } else if (m_script.episodes.empty()) {
                const double length = attempt.m_time - m_time;
                const double pace = std::max(0.2, (duration - 0.2 - m_time) / length);
                Planner squeezed = *this;
                squeezed.plan(*choice, pace);
                *this = std::move(squeezed);
                break;
            } else {
                break;
            }
            const double gap = m_rng.uniform(0.15, 0.8);
            if (m_rng.chance(0.3) && gap > 0.5)
                look(m_time, m_time + gap,
                     {m_rng.uniform(kViewWidth / 2, m_kitchen->width - kViewWidth / 2),
                      m_rng.uniform(120, 230)});
            m_time += gap;
        }
        return m_script;
    }

private:
    // ------------------------------------------------------------------ choosing

    std::optional<Choice> choose()
    {
        std::vector<Choice> choices;
        int knife = -1;
        for (const SceneObject& o : *m_objects)
            if (o.category == ObjectCategory::Knife)
                knife = o.id;
        for (const SceneObject& o : *m_objects) {
            const ObjectPose& p = m_current[std::size_t(o.id)];
            const double repeat = o.id == m_lastObject ? 0.25 : 1.0;
            if (isStationary(o.category)) {
                if (p.openness < 0.5)
                    choices.push_back({Action::Open, o.id, -1, 2.5 * repeat});
                else
                    choices.push_back({Action::Close, o.id, -1, 5.0});
            } else if (hasLid(o.category)) {
                if (p.openness < 0.5) {
                    choices.push_back({Action::RemoveLid, o.id, -1, 2.5 * repeat});
                    choices.push_back({Action::PickPlace, o.id, -1, 1.2 * repeat});
                } else {
                    choices.push_back({Action::PutLid, o.id, -1, 4.0});
                }
            } else if (isVegetable(o.category)) {
                if (completedCuts(o, p.cut) > 0)
                    continue; // pieces stay where they are
                if (knife >= 0) {
                    choices.push_back({Action::Cut, o.id, knife, 3.0 * repeat});
                    if (o.category != ObjectCategory::Carrot && p.peel < 0.5)
                        choices.push_back({Action::Peel, o.id, knife, 2.0 * repeat});
                }
                choices.push_back({Action::PickPlace, o.id, -1, 1.0 * repeat});
            } else {
                choices.push_back({Action::PickPlace, o.id, -1, 1.5 * repeat});
            }
        }
        double total = 0;
        for (const Choice& c : choices)
            total += c.weight;
        if (choices.empty() || total <= 0)
            return std::nullopt;
        double pick = m_rng.uniform(0, total);
        for (const Choice& c : choices) {
            pick -= c.weight;
            if (pick < 0)
                return c;
        }
        return choices.back();
    }

    void plan(const Choice& choice, double pace)
    {
        switch (choice.action) {
        case Action::Open:
        case Action::Close:
            planDoor(choice, pace);
            break;
        case Action::PickPlace:
            planPickPlace(choice, pace);
            break;
        case Action::RemoveLid:
        case Action::PutLid:
            planLid(choice, pace);
            break;
        case Action::Cut:
        case Action::Peel:
            planTool(choice, pace);
            break;
        }
        m_lastObject = choice.object;
    }

    // ------------------------------------------------------------------ building blocks

    const SceneObject& object(int id) const { return (*m_objects)[std::size_t(id)]; }

    void key(int id, double time, const ObjectPose& pose)
    {
        auto& keys = m_script.objectKeys[std::size_t(id)];
        if (!keys.empty() && time <= keys.back().time + 1e-9)
            time = keys.back().time + 1e-3;
        keys.push_back({time, pose});
        m_current[std::size_t(id)] = pose;
    }

    HandTarget restTarget(HandSide side)
    {
        const double sign = side == HandSide::Left ? -1 : 1;
        HandTarget t;
        t.inView = true;
        // Mostly low in the view or just below it; now and then resting on the counter.
        const double y = m_rng.chance(0.25) ? m_rng.uniform(215, 245) : m_rng.uniform(258, 305);
        t.pose.wrist = {kViewWidth / 2 + sign * m_rng.uniform(70, 150), y};
        t.pose.angle = -std::numbers::pi / 2 - sign * m_rng.uniform(0.25, 0.6);
        t.pose.closure = m_rng.uniform(0.15, 0.45);
        return t;
    }

    HandTarget anchorTarget(int id, Grip grip, HandSide side, const ObjectPose& pose) const
    {
        return {poseForAnchor(objectAnchor(object(id), pose, grip, side), m_kitchen->hands), false};
    }

    /// Reach from rest to the object, hold it over [contact, release], go back to a new rest.
    void handUse(HandSide side, double start, double contact, double release, double end, int id,
                 Grip grip, const ObjectPose& atContact, const ObjectPose& atRelease)
    {
        auto& segments = m_script.hands[idx(side)];
        const double arc = m_rng.uniform(-14, 14);
        HandSegment reach;
        reach.kind = HandSegment::Kind::Move;
        reach.start = start;
        reach.end = contact;
        reach.from = m_rest[idx(side)];
        reach.to = anchorTarget(id, grip, side, atContact);
        reach.arc = arc;
        segments.push_back(reach);
        HandSegment hold;
        hold.kind = HandSegment::Kind::Hold;
        hold.start = contact;
        hold.end = release;
        hold.object = id;
        hold.grip = grip;
        segments.push_back(hold);
        m_rest[idx(side)] = restTarget(side);
        HandSegment back;
        back.kind = HandSegment::Kind::Move;
        back.start = release;
        back.end = end;
        back.from = anchorTarget(id, grip, side, atRelease);
        back.to = m_rest[idx(side)];
        back.arc = -arc * 0.7;
        segments.push_back(back);
    }

    /// Pans the camera over [t0, t1] so that `point` (world) is in the middle of the view,
    /// a little below the centre (an egocentric camera looks at the hands' work).
    void look(double t0, double t1, Vec2 point)
    {
        const Vec2 target{
            std::clamp(point.x - kViewWidth / 2 + m_rng.uniform(-40, 40), 0.0,
                       m_kitchen->width - kViewWidth),
            std::clamp(point.y - m_rng.uniform(115, 150), 0.0, m_kitchen->height - kViewHeight)};
        auto& keys = m_script.camera;
        if (t0 > keys.back().time + 1e-3)
            keys.push_back({t0, m_camera});
        keys.push_back({std::max(t1, keys.back().time + 1e-3), target});
        m_camera = target;
    }

    /// The hand on the object's side of the view, sometimes the other one.
    HandSide handFor(int id)
    {
        const double x = m_current[std::size_t(id)].center.x - (m_camera.x + kViewWidth / 2);
        const HandSide side = x < 0 ? HandSide::Left : HandSide::Right;
        return m_rng.chance(0.2) ? other(side) : side;
    }

    void addEpisode(Action action, std::vector<int> objects, std::vector<HandSide> hands,
                    double start, double contact, double release, double end)
    {
        m_script.episodes.push_back({int(m_script.episodes.size()), action, std::move(objects),
                                     std::move(hands), start, contact, release, end});
        m_time = end;
    }

    // ------------------------------------------------------------------ episodes

    void planDoor(const Choice& c, double pace)
    {
        const HandSide side = handFor(c.object);
        const double r = m_rng.uniform(0.45, 0.8) * pace;
        const double a = m_rng.uniform(0.9, 1.5) * pace;
        const double b = m_rng.uniform(0.4, 0.7) * pace;
        const double t0 = m_time;
        const double tc = t0 + r;
        const double tr = tc + a;
        look(t0, t0 + std::max(r, 0.3), m_current[std::size_t(c.object)].center);
        const ObjectPose from = m_current[std::size_t(c.object)];
        ObjectPose to = from;
        to.openness = c.action == Action::Open ? m_rng.uniform(0.85, 1.0) : 0.0;
        key(c.object, tc + 0.08 * pace, from);
        key(c.object, tr - 0.1 * pace, to);
        handUse(side, t0, tc, tr, tr + b, c.object, Grip::Main, from, to);
        addEpisode(c.action, {c.object}, {side}, t0, tc, tr, tr + b);
    }

    /// A free counter spot for `id` within reach of where it is; nullopt when none.
    std::optional<Vec2> counterSpot(int id)
    {
        const SceneObject& o = object(id);
        const ObjectPose& p = m_current[std::size_t(id)];
        const double lidRoom = hasLid(o.category) ? o.size.x + 14 : 0;
        for (int attempt = 0; attempt < 30; ++attempt) {
            const double dx = m_rng.uniform(50, 160) * (m_rng.chance(0.5) ? 1 : -1);
            const double x = p.center.x + dx;
            const double bottom =
                m_rng.uniform(m_kitchen->counterBack + 36, m_kitchen->counterFront - 6);
            const Vec2 c{x, bottom - o.size.y / 2};
            Box b{c.x - o.size.x / 2 - (o.side < 0 ? lidRoom : 0), c.y - o.size.y / 2 - 12,
                  c.x + o.size.x / 2 + (o.side > 0 ? lidRoom : 0), c.y + o.size.y / 2};
            if (b.left < 10 || b.right > m_kitchen->counterRight - 10)
                continue;
            const auto clash = [&](const Box& other) {
                return b.left - 6 < other.right && other.left - 6 < b.right &&
                       b.top - 6 < other.bottom && other.top - 6 < b.bottom;
            };
            bool free =
                std::none_of(m_kitchen->keepClear.begin(), m_kitchen->keepClear.end(), clash);
            for (const SceneObject& q : *m_objects) {
                if (!free || q.id == id || isStationary(q.category))
                    continue;
                const ObjectPose& qp = m_current[std::size_t(q.id)];
                const double room = hasLid(q.category) ? q.size.x + 14 : 0;
                free = !clash({qp.center.x - q.size.x / 2 - room, qp.center.y - q.size.y / 2 - 12,
                               qp.center.x + q.size.x / 2 + room, qp.center.y + q.size.y / 2});
            }
            if (free)
                return c;
        }
        return std::nullopt;
    }

    void planPickPlace(const Choice& c, double pace)
    {
        const SceneObject& o = object(c.object);
        const ObjectPose from = m_current[std::size_t(c.object)];
        ObjectPose dest = from;
        if (const auto spot = counterSpot(c.object))
            dest.center = *spot;
        else // no room: lift it, look at it, put it back
            dest.center.x += m_rng.uniform(-4, 4);
        if (o.category == ObjectCategory::Knife || o.category == ObjectCategory::Spoon)
            dest.angle = m_rng.uniform(-0.25, 0.25);
        const HandSide side = handFor(c.object);
        const double r = m_rng.uniform(0.45, 0.8) * pace;
        const double a = m_rng.uniform(1.1, 2.0) * pace;
        const double b = m_rng.uniform(0.4, 0.7) * pace;
        const double t0 = m_time;
        const double tc = t0 + r;
        const double tr = tc + a;
        look(t0, t0 + std::max(r, 0.3), from.center);
        ObjectPose lifted = from;
        lifted.center.y -= m_rng.uniform(18, 30);
        lifted.angle += m_rng.uniform(-0.25, 0.25);
        ObjectPose carried = dest;
        carried.center.y -= m_rng.uniform(14, 26);
        carried.angle += m_rng.uniform(-0.25, 0.25);
        key(c.object, tc + 0.1 * pace, from);
        key(c.object, tc + 0.3 * a, lifted);
        key(c.object, tc + 0.75 * a, carried);
        key(c.object, tr - 0.08 * pace, dest);
        handUse(side, t0, tc, tr, tr + b, c.object, Grip::Main, from, dest);
        addEpisode(c.action, {c.object}, {side}, t0, tc, tr, tr + b);
    }

    void planLid(const Choice& c, double pace)
    {
        const SceneObject& o = object(c.object);
        // The hand on the side where the lid goes takes it; the other holds the jar.
        const HandSide lidHand = o.side > 0 ? HandSide::Right : HandSide::Left;
        const HandSide steady = other(lidHand);
        const double r = m_rng.uniform(0.45, 0.8) * pace;
        const double a = m_rng.uniform(1.4, 2.2) * pace;
        const double b = m_rng.uniform(0.4, 0.7) * pace;
        const double t0 = m_time;
        const double tcS = t0 + r;
        const double tcL = tcS + 0.2 * pace;
        const double trL = tcL + a;
        const double trS = trL + 0.12 * pace;
        look(t0, t0 + std::max(r, 0.3), m_current[std::size_t(c.object)].center);
        const ObjectPose from = m_current[std::size_t(c.object)];
        ObjectPose to = from;
        to.openness = c.action == Action::RemoveLid ? 1.0 : 0.0;
        key(c.object, tcL + 0.08 * pace, from);
        key(c.object, trL - 0.08 * pace, to);
        handUse(steady, t0, tcS, trS, trS + b, c.object, Grip::Steady, from, to);
        handUse(lidHand, t0 + 0.2 * pace, tcL, trL, trL + b, c.object, Grip::Lid, from, to);
        addEpisode(c.action, {c.object}, {steady, lidHand}, t0, tcS, trS, std::max(trS, trL) + b);
    }

    void planTool(const Choice& c, double pace)
    {
        const SceneObject& veg = object(c.object);
        const SceneObject& knife = object(c.tool);
        const bool cutting = c.action == Action::Cut;
        const int strokes = cutting ? std::max(1, veg.pieces - 1) : 4;
        const double r = m_rng.uniform(0.45, 0.8) * pace;
        const double b = m_rng.uniform(0.4, 0.7) * pace;
        const double fetch = 0.7 * pace;
        const double stroke = 0.44 * pace;
        const double t0 = m_time;
        const double tcV = t0 + r;
        const double tcK = t0 + r + 0.15 * pace;
        look(t0, t0 + std::max(r, 0.3), m_current[std::size_t(c.object)].center);

        const ObjectPose vegFrom = m_current[std::size_t(c.object)];
        const ObjectPose knifeFrom = m_current[std::size_t(c.tool)];
        const double angle = vegFrom.angle - std::numbers::pi / 2; // blade across the vegetable
        const Vec2 axis{std::cos(angle), std::sin(angle)};
        const auto strokePoint = [&](int k, double along) {
            Vec2 p = cutPoint(veg, vegFrom, std::min(k, strokes - 1));
            if (!cutting) // peeling strokes skim the top of the vegetable
                p = {p.x, p.y - 0.22 * veg.size.y};
            return Vec2{p.x + axis.x * along, p.y + axis.y * along};
        };
        const auto knifeAt = [&](Vec2 point) { return toolPoseAt(knife, knifeFrom, point, angle); };

        key(c.tool, tcK + 0.05 * pace, knifeFrom);
        const double ready = tcK + fetch;
        key(c.tool, ready, knifeAt(strokePoint(0, 7)));
        ObjectPose vegPose = vegFrom;
        key(c.object, ready, vegPose);
        for (int k = 0; k < strokes; ++k) {
            const double tk = ready + k * stroke;
            // Pull through: the cut (or peel) is done at the end of the pull.
            key(c.tool, tk + 0.5 * stroke, knifeAt(strokePoint(k, -5)));
            ObjectPose done = vegPose;
            if (cutting)
                done.cut = double(k + 1) / strokes;
            else
                done.peel = double(k + 1) / strokes;
            key(c.object, tk + 0.5 * stroke, done);
            vegPose = done;
            const bool last = k + 1 == strokes;
            key(c.tool, tk + stroke, knifeAt(strokePoint(last ? k : k + 1, last ? 14 : 7)));
        }
        const double strokesEnd = ready + strokes * stroke;
        const double putDown = strokesEnd + fetch;
        key(c.tool, putDown, knifeFrom);
        handUse(HandSide::Left, t0, tcV, strokesEnd + 0.15 * pace, strokesEnd + 0.15 * pace + b,
                c.object, Grip::Steady, vegFrom, vegPose);
        handUse(HandSide::Right, t0 + 0.15 * pace, tcK, putDown + 0.05 * pace,
                putDown + 0.05 * pace + b, c.tool, Grip::Main, knifeFrom, knifeFrom);
        addEpisode(c.action, {c.object, c.tool}, {HandSide::Left, HandSide::Right}, t0, tcV,
                   putDown + 0.05 * pace,
                   std::max(putDown + 0.05 * pace, strokesEnd + 0.15 * pace) + b);
    }

    // Pointers, not references: a planner is copied to try an episode before keeping it.
    const Kitchen* m_kitchen;
    const std::vector<SceneObject>* m_objects;
    Rng m_rng;
    Script m_script;
    std::vector<ObjectPose> m_current;
    std::array<HandTarget, 2> m_rest;
    Vec2 m_camera;
    double m_time = 0;
    int m_lastObject = -1;
};

} // namespace

Script planScript(const Kitchen& kitchen, const std::vector<SceneObject>& objects, double duration,
                  const Rng& rng)
{
    return Planner(kitchen, objects, duration, rng).run();
}

} // namespace hp::core
