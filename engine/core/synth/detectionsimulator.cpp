// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/detectionsimulator.h"

#include <algorithm>
#include <cmath>

namespace hp::core {

namespace {

constexpr float kHandThreshold = 0.1f;
constexpr float kObjectThreshold = 0.01f;

/// float32, as the protobuf stores it, so the in-memory detections equal the decoded file.
double f32(double v) noexcept
{
    return double(float(v));
}

Box f32(const Box& b) noexcept
{
    return {f32(b.left), f32(b.top), f32(b.right), f32(b.bottom)};
}

float score(double v) noexcept
{
    return float(std::clamp(v, 0.0, 0.999));
}

Box toView(const Box& world, Vec2 camera) noexcept
{
    return {(world.left - camera.x) / kViewWidth, (world.top - camera.y) / kViewHeight,
            (world.right - camera.x) / kViewWidth, (world.bottom - camera.y) / kViewHeight};
}

double visibleFraction(const Box& box) noexcept
{
    const double full = box.area();
    return full > 0 ? box.clamped(0, 1).area() / full : 0.0;
}

double distance(Vec2 a, Vec2 b) noexcept
{
    return std::hypot(a.x - b.x, a.y - b.y);
}

/// True when the ground truth has a hand in contact with `object` in this frame.
bool inContact(const ObjectTruth& object, const FrameTruth& truth) noexcept
{
    if (object.inHand)
        return true;
    for (const HandTruth& h : truth.hands)
        if (h.object == object.id && h.state != HandState::NoContact)
            return true;
    return false;
}

} // namespace

DetectionSimulator::DetectionSimulator(const Scene& scene, std::string videoId, const Rng& rng,
                                       bool contactDetector)
    : m_scene(scene)
    , m_videoId(std::move(videoId))
    , m_rng(rng)
    , m_contactDetector(contactDetector)
{
    for (std::size_t i = 0; i < scene.objects().size(); ++i) {
        Track t;
        // Objects nobody touches mostly stay under the tracker's 0.2 confidence.
        t.base = m_rng.uniform(0.02, 0.15);
        m_objects.push_back(t);
    }
    for (std::size_t i = 0; i < scene.kitchen().decorBoxes.size(); ++i)
        m_decorBase.push_back(m_rng.uniform(0.02, 0.15));
}

bool DetectionSimulator::missed(int& burst, double burstChance, int longest, double missChance)
{
    if (burst > 0) {
        --burst;
        return true;
    }
    if (m_rng.chance(burstChance)) {
        burst = m_rng.integer(1, longest - 1);
        return true;
    }
    return m_rng.chance(missChance);
}

Box DetectionSimulator::noisy(const Box& box, double sd, const double* bias)
{
    const double w = std::max(box.width(), 0.005);
    const double h = std::max(box.height(), 0.005);
    Box b{box.left + w * (m_rng.normal(0, sd) + bias[0]),
          box.top + h * (m_rng.normal(0, sd) + bias[1]),
          box.right + w * (m_rng.normal(0, sd) + bias[2]),
          box.bottom + h * (m_rng.normal(0, sd) + bias[3])};
    if (b.left > b.right)
        std::swap(b.left, b.right);
    if (b.top > b.bottom)
        std::swap(b.top, b.bottom);
    return f32(b.clamped(0, 1));
}

bool DetectionSimulator::nearContactChange(HandSide side, double t) const
{
    const double window = 4 / m_scene.fps().value();
    for (const HandSegment& s : m_scene.script().hands[std::size_t(side)]) {
        if (s.kind == HandSegment::Kind::Hold &&
            (std::abs(t - s.start) < window || std::abs(t - s.end) < window))
            return true;
    }
    return false;
}

FrameDetections DetectionSimulator::next(const SceneFrame& frame, const FrameTruth& truth)
{
    FrameDetections out;
    out.videoId = m_videoId;
    out.frameNumber = frame.index + 1;

    // Objects: confident while an episode involves them, faint otherwise.
    for (const ObjectTruth& o : truth.objects) {
        Track& t = m_objects[std::size_t(o.id)];
        for (double& b : t.bias)
            b = 0.85 * b + m_rng.normal(0, 0.006);
        if (o.visible < 0.4 || o.box.area() < 4e-4)
            continue;
        // A contact detector scores what a hand touches high; off, no draw is added or moved.
        const bool touched = m_contactDetector && inContact(o, truth);
        if (touched && !t.contact)
            t.contactLevel = m_rng.uniform(0.85, 0.98);
        t.contact = touched;
        const bool salient = o.episode >= 0 || o.inHand || touched;
        double s;
        if (salient) {
            if (t.episode != o.episode) {
                t.episode = o.episode;
                t.level = m_rng.uniform(0.6, 0.92);
            }
            if (missed(t.burst, 0.004, 7, 0.015))
                continue;
            const double level = touched ? t.contactLevel : t.level;
            s = m_rng.chance(0.012) ? m_rng.uniform(0.05, 0.2) : m_rng.normal(level, 0.05);
        } else {
            if (m_rng.chance(0.15))
                continue;
            s = t.base + m_rng.normal(0, 0.04);
            for (const HandTruth& h : truth.hands)
                if (distance(h.box.center(), o.box.center()) < 0.15)
                    s += 0.1; // a hand nearby draws the detector's attention
        }
        s *= 0.6 + 0.4 * o.visible;
        if (s < kObjectThreshold)
            continue;
        out.objects.push_back({noisy(o.box, 0.018, t.bias), score(s)});
        // Now and then a second, looser box on the same object survives suppression.
        if (salient && m_rng.chance(0.04)) {
            const Box loose = o.box.scaledAboutCenter(m_rng.uniform(1.15, 1.4));
            const double zero[4]{};
            out.objects.push_back({noisy(loose, 0.03, zero), score(m_rng.uniform(0.03, 0.25))});
        }
    }
    // Decor the detector half-sees: plates, boards, the sink.
    const auto& decor = m_scene.kitchen().decorBoxes;
    for (std::size_t i = 0; i < decor.size(); ++i) {
        const Box b = toView(decor[i], frame.camera);
        if (visibleFraction(b) < 0.5 || !m_rng.chance(0.5))
            continue;
        const double s = m_decorBase[i] + m_rng.normal(0, 0.03);
        if (s >= kObjectThreshold) {
            const double zero[4]{};
            out.objects.push_back({noisy(b.clamped(0, 1), 0.03, zero), score(s)});
        }
    }
    // Low-score clutter anywhere.
    const int clutter = m_rng.poisson(2.0);
    for (int i = 0; i < clutter; ++i) {
        const double w = m_rng.uniform(0.03, 0.3);
        const double h = m_rng.uniform(0.04, 0.35);
        const double x = m_rng.uniform(-w / 4, 1 - w * 0.75);
        const double y = m_rng.uniform(-h / 4, 1 - h * 0.75);
        const double u = m_rng.uniform();
        out.objects.push_back(
            {f32(Box{x, y, x + w, y + h}.clamped(0, 1)), score(0.01 + 0.11 * u * u)});
    }

    // Hands.
    for (const HandTruth& h : truth.hands) {
        int& burst = m_handBurst[std::size_t(h.side)];
        if (h.visible < 0.3 || missed(burst, 0.003, 5, 0.02))
            continue;
        const double s = h.visible >= 0.7 ? m_rng.normal(0.95, 0.025)
                                          : m_rng.uniform(0.15, 0.8) * (0.4 + h.visible);
        if (s < kHandThreshold)
            continue;
        HandDetection d;
        const double zero[4]{};
        d.box = noisy(h.box, 0.02, zero);
        d.score = score(s);
        d.side = m_rng.chance(0.985)
                     ? h.side
                     : (h.side == HandSide::Left ? HandSide::Right : HandSide::Left);
        // Contact state: right at a change the detector is unsure; elsewhere rarely wrong.
        const bool contact = h.state != HandState::NoContact;
        HandState state = h.state;
        if (nearContactChange(h.side, frame.time)) {
            if (m_rng.chance(0.35))
                state = contact ? HandState::NoContact : HandState::PortableObject;
        } else if (m_rng.chance(0.04)) {
            state = contact ? HandState::NoContact : HandState::PortableObject;
        } else if (contact && m_rng.chance(0.03)) {
            state = h.state == HandState::PortableObject ? HandState::StationaryObject
                                                         : HandState::PortableObject;
        } else if (m_rng.chance(0.005)) {
            state = HandState::SelfContact;
        }
        d.state = state;
        const Vec2 hc = d.box.center();
        Vec2 offset;
        const bool inContact =
            state == HandState::PortableObject || state == HandState::StationaryObject;
        if (inContact && h.object >= 0) {
            // The true offset starts at the true hand centre; aim it from the detected one.
            const Vec2 trueHand = h.box.center();
            offset = {trueHand.x + h.offset.x - hc.x + m_rng.normal(0, 0.01),
                      trueHand.y + h.offset.y - hc.y + m_rng.normal(0, 0.01)};
        } else {
            offset = {m_rng.normal(0, inContact ? 0.08 : 0.05),
                      m_rng.normal(0, inContact ? 0.08 : 0.05)};
        }
        d.objectOffset = {f32(std::clamp(offset.x, -1.0, 1.0)),
                          f32(std::clamp(offset.y, -1.0, 1.0))};
        out.hands.push_back(d);
    }
    // A rare false hand: a reddish patch the detector mistakes for one.
    if (m_rng.chance(0.004)) {
        const double w = m_rng.uniform(0.06, 0.15);
        const double h = m_rng.uniform(0.1, 0.25);
        const double x = m_rng.uniform(0, 1 - w);
        const double y = m_rng.uniform(0.4, 1 - h);
        HandDetection d;
        d.box = f32(Box{x, y, x + w, y + h});
        d.score = score(m_rng.uniform(0.1, 0.45));
        d.side = m_rng.chance(0.5) ? HandSide::Left : HandSide::Right;
        d.objectOffset = {f32(m_rng.normal(0, 0.05)), f32(m_rng.normal(0, 0.05))};
        out.hands.push_back(d);
    }

    const auto byScore = [](const auto& a, const auto& b) { return a.score > b.score; };
    std::stable_sort(out.hands.begin(), out.hands.end(), byScore);
    std::stable_sort(out.objects.begin(), out.objects.end(), byScore);
    return out;
}

} // namespace hp::core
