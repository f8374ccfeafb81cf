// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/handgeometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace hp::core {

namespace {

constexpr double kPalmLength = 24;
constexpr double kUpperArm = 170;
constexpr double kForearm = 140;

struct Finger {
    double knuckle;   ///< across the hand, towards the thumb positive
    double length;    ///< extended length
    double thickness; ///< width
    double spread;    ///< fan-out angle of the open hand, towards the thumb positive
};

// Index, middle, ring, little.
constexpr std::array<Finger, 4> kFingers{{
    {8.4, 23, 5.6, 0.16},
    {2.8, 25, 5.9, 0.05},
    {-2.8, 23, 5.5, -0.06},
    {-8.4, 18, 4.8, -0.17},
}};
constexpr std::array<double, 3> kSegment{0.45, 0.3, 0.25};
/// How much each segment foreshortens in a fist (seen from above, curled fingers shrink).
constexpr std::array<double, 3> kCurl{0.35, 0.6, 0.75};

/// Distance from the wrist to the point the fingers close on.
double reach(double closure, double scale) noexcept
{
    double visible = 0;
    for (std::size_t j = 0; j < 3; ++j)
        visible += kSegment[j] * (1 - closure * kCurl[j]);
    return scale * (kPalmLength + 0.5 * kFingers[1].length * visible);
}

/// Maps hand-local (x along the fingers, y across towards the thumb) to world.
struct HandFrame {
    Vec2 origin, along, across;

    Vec2 at(double x, double y) const noexcept
    {
        return {origin.x + along.x * x + across.x * y, origin.y + along.y * x + across.y * y};
    }
};

double wrapAngle(double a) noexcept
{
    while (a > std::numbers::pi)
        a -= 2 * std::numbers::pi;
    while (a < -std::numbers::pi)
        a += 2 * std::numbers::pi;
    return a;
}

Vec2 elbowFor(Vec2 shoulder, Vec2 wrist, HandSide side) noexcept
{
    const double dx = wrist.x - shoulder.x;
    const double dy = wrist.y - shoulder.y;
    const double d = std::max(1e-6, std::hypot(dx, dy));
    const Vec2 u{dx / d, dy / d};
    if (d >= kUpperArm + kForearm)
        return {shoulder.x + u.x * kUpperArm, shoulder.y + u.y * kUpperArm};
    // Law of cosines; the elbow bends away from the body's midline.
    const double a = (kUpperArm * kUpperArm - kForearm * kForearm + d * d) / (2 * d);
    const double h = std::sqrt(std::max(0.0, kUpperArm * kUpperArm - a * a));
    const double out = side == HandSide::Left ? -1 : 1;
    Vec2 n{-u.y, u.x};
    if (n.x * out < 0)
        n = {-n.x, -n.y};
    return {shoulder.x + u.x * a + n.x * h, shoulder.y + u.y * a + n.y * h};
}

/// A tapered quad from `a` (half width wa) to `b` (half width wb).
std::vector<Vec2> limb(Vec2 a, Vec2 b, double wa, double wb)
{
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double d = std::max(1e-6, std::hypot(dx, dy));
    const Vec2 n{-dy / d, dx / d};
    return {{a.x + n.x * wa, a.y + n.y * wa},
            {b.x + n.x * wb, b.y + n.y * wb},
            {b.x - n.x * wb, b.y - n.y * wb},
            {a.x - n.x * wa, a.y - n.y * wa}};
}

} // namespace

HandPose poseForAnchor(const Anchor& anchor, const HandLook& look)
{
    const double r = reach(anchor.closure, look.scale);
    return {
        {anchor.point.x - std::cos(anchor.angle) * r, anchor.point.y - std::sin(anchor.angle) * r},
        anchor.angle,
        anchor.closure};
}

HandPose mixHandPoses(const HandPose& a, const HandPose& b, double t) noexcept
{
    return {{a.wrist.x + (b.wrist.x - a.wrist.x) * t, a.wrist.y + (b.wrist.y - a.wrist.y) * t},
            a.angle + wrapAngle(b.angle - a.angle) * t,
            a.closure + (b.closure - a.closure) * t};
}

Shape handShape(HandSide side, const HandPose& pose, Vec2 shoulder, const HandLook& look)
{
    Shape shape;
    const double s = look.scale;
    const double c = std::clamp(pose.closure, 0.0, 1.0);
    const Vec2 along{std::cos(pose.angle), std::sin(pose.angle)};
    // Palm down, seen from above: a right hand has its thumb on the left of the fingers.
    const double thumb = side == HandSide::Right ? -1 : 1;
    const Vec2 across{-along.y * thumb, along.x * thumb};
    const HandFrame f{pose.wrist, along, across};
    const Color skin = look.skin;
    const Color shade = skin.scaled(0.78);

    // Arm: upper arm in the sleeve, forearm bare towards the wrist.
    const Vec2 elbow = elbowFor(shoulder, pose.wrist, side);
    const Vec2 cuff{elbow.x + (pose.wrist.x - elbow.x) * 0.45,
                    elbow.y + (pose.wrist.y - elbow.y) * 0.45};
    shape.push_back({limb(shoulder, elbow, 17 * s, 14 * s), look.sleeve, 0, Part::Arm});
    shape.push_back({limb(elbow, pose.wrist, 12.5 * s, 8.5 * s), skin.scaled(0.93), 0, Part::Arm});
    shape.push_back({limb(elbow, cuff, 14 * s, 12 * s), look.sleeve, 0, Part::Arm});
    shape.push_back({{{cuff.x - across.x * 12 * s, cuff.y - across.y * 12 * s},
                      {cuff.x + across.x * 12 * s, cuff.y + across.y * 12 * s}},
                     look.sleeve.scaled(0.7),
                     2.5 * s,
                     Part::Arm});

    // Fingers as chains of points; outlines first so the palm and fills overlap them cleanly.
    struct Chain {
        std::vector<Vec2> points;
        double thickness;
    };
    std::vector<Chain> chains;
    for (const Finger& finger : kFingers) {
        double x = kPalmLength * s - 1.5 * s;
        double y = finger.knuckle * s;
        double a = finger.spread * (1 - 0.7 * c);
        std::vector<Vec2> points{f.at(x, y)};
        for (std::size_t j = 0; j < 3; ++j) {
            const double len = finger.length * s * kSegment[j] * (1 - c * kCurl[j]);
            x += std::cos(a) * len;
            y += std::sin(a) * len;
            points.push_back(f.at(x, y));
            a += 0.12 * c; // curled fingers lean towards the thumb
        }
        chains.push_back({std::move(points), finger.thickness * s});
    }
    {
        double x = 0.25 * kPalmLength * s;
        double y = 9 * s;
        double a = 0.85 - 0.45 * c;
        std::vector<Vec2> points{f.at(x, y)};
        for (const double len : {12.0, 10.0}) {
            x += std::cos(a) * len * s * (1 - 0.3 * c);
            y += std::sin(a) * len * s * (1 - 0.3 * c);
            points.push_back(f.at(x, y));
            a -= 0.3 * c;
        }
        chains.push_back({std::move(points), 7.0 * s});
    }
    const double p = kPalmLength * s;
    std::vector<Vec2> palm{f.at(-2 * s, -8.5 * s),    f.at(0.55 * p, -11.5 * s), f.at(p, -10.5 * s),
                           f.at(p + 1.5 * s, -4 * s), f.at(p + 1.5 * s, 4 * s),  f.at(p, 10.5 * s),
                           f.at(0.55 * p, 11.5 * s),  f.at(-2 * s, 8.5 * s)};
    shape.push_back({palm, skin, 0, Part::Hand});
    palm.push_back(palm.front());
    shape.push_back({palm, shade, 1.0 * s, Part::Hand});
    // Little finger first, each outlined, so every finger stands out against its neighbour.
    for (auto chain = chains.rbegin(); chain != chains.rend(); ++chain) {
        shape.push_back({chain->points, shade, chain->thickness + 1.4 * s, Part::Hand});
        shape.push_back({chain->points, skin, chain->thickness, Part::Hand});
    }
    // Knuckle creases and nails give the articulation away.
    for (std::size_t i = 0; i < 4; ++i) {
        const auto& pts = chains[i].points;
        const Vec2 j = pts[1];
        const Vec2 d{pts[2].x - pts[1].x, pts[2].y - pts[1].y};
        const double len = std::max(1e-6, std::hypot(d.x, d.y));
        const Vec2 n{-d.y / len * 2.2 * s, d.x / len * 2.2 * s};
        shape.push_back(
            {{{j.x - n.x, j.y - n.y}, {j.x + n.x, j.y + n.y}}, shade, 0.9 * s, Part::Hand});
        if (c < 0.6) {
            const Vec2 tip = pts[3];
            shape.push_back(
                {ellipsePoints({tip.x - d.x / len * 1.8 * s, tip.y - d.y / len * 1.8 * s}, 1.9 * s,
                               1.5 * s, std::atan2(d.y, d.x), 10),
                 skin.mixed(Color{235, 235, 245}, 0.35), 0, Part::Hand});
        }
    }
    return shape;
}

} // namespace hp::core
