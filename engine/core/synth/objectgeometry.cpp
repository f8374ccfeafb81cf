// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/objectgeometry.h"

#include "core/synth/rng.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hp::core {

namespace {

constexpr Color kMetal{188, 186, 182};
constexpr Color kPaper{214, 226, 232};
/// A door swings to 100 degrees; a drawer slides out by 0.8 of its height.
constexpr double kDoorMaxAngle = 1.75;
constexpr double kDrawerTravel = 0.8;

Vec2 lerp(Vec2 a, Vec2 b, double t) noexcept
{
    return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
}

/// Appends primitives; keeps the shape builders short.
class ShapeBuilder {
public:
    explicit ShapeBuilder(Shape& out)
        : m_out(out)
    {
    }

    Primitive& fill(std::vector<Vec2> points, Color color, Part part = Part::Body,
                    bool region = false)
    {
        m_out.push_back({std::move(points), color, 0, part, region, false});
        return m_out.back();
    }
    Primitive& line(std::vector<Vec2> points, Color color, double thickness, Part part = Part::Body,
                    bool region = false)
    {
        m_out.push_back({std::move(points), color, thickness, part, region, false});
        return m_out.back();
    }
    void add(Primitive primitive) { m_out.push_back(std::move(primitive)); }
    /// The closed outline of `points` as a polyline.
    Primitive& outline(std::vector<Vec2> points, Color color, double thickness)
    {
        points.push_back(points.front());
        return line(std::move(points), color, thickness);
    }

private:
    Shape& m_out;
};

// ---------------------------------------------------------------------------------------------
// Fixtures

void drawerShape(const SceneObject& o, const ObjectPose& p, Shape& shape)
{
    ShapeBuilder s(shape);
    const double w = o.size.x;
    const double h = o.size.y;
    const double x0 = p.center.x - w / 2;
    const double x1 = p.center.x + w / 2;
    const double y0 = p.center.y - h / 2;
    // Sliding out towards the camera: the front moves down and grows.
    const double k = 1 + 0.22 * p.openness;
    const double fw = w * k;
    const double fh = h * k;
    const Vec2 fc{p.center.x, p.center.y + kDrawerTravel * h * p.openness};
    const double fl = fc.x - fw / 2;
    const double fr = fc.x + fw / 2;
    const double ft = fc.y - fh / 2;
    if (p.openness > 0.002) {
        s.fill({{x0, y0}, {x1, y0}, {fr, ft}, {fl, ft}}, o.color.scaled(0.55), Part::Interior);
        if (ft - y0 > 4) {
            s.fill({{x0 + 4, y0 + 2}, {x1 - 4, y0 + 2}, {fr - 5, ft}, {fl + 5, ft}},
                   o.accent.scaled(0.45), Part::Interior);
            // Cutlery and utensils lying in the drawer.
            Rng rng(o.look);
            const int items = 2 + rng.index(3);
            for (int i = 0; i < items; ++i) {
                const double u = 0.18 + 0.64 * (i + 0.5) / items + rng.uniform(-0.04, 0.04);
                const Vec2 a{x0 + 4 + (x1 - x0 - 8) * u, y0 + 4};
                const Vec2 b{fl + 5 + (fr - fl - 10) * u, ft - 2};
                s.line({a, lerp(a, b, 0.65)}, kMetal.scaled(rng.uniform(0.8, 1.1)), 2.2,
                       Part::Interior);
            }
        }
    }
    const auto front = roundedRect(fl, ft, fr, fc.y + fh / 2, 2.5);
    s.fill(front, o.color);
    s.outline(roundedRect(fl + 3, ft + 3, fr - 3, fc.y + fh / 2 - 3, 2), o.color.scaled(0.8), 1.2);
    s.line({{fl + 2, ft + 1}, {fr - 2, ft + 1}}, o.color.scaled(1.18), 1.2);
    const double hy = ft + 0.3 * fh;
    s.line({{fc.x - 0.2 * fw, hy + 1.6}, {fc.x + 0.2 * fw, hy + 1.6}}, o.color.scaled(0.6),
           4.0 * k);
    s.line({{fc.x - 0.2 * fw, hy}, {fc.x + 0.2 * fw, hy}}, kMetal, 4.0 * k, Part::Handle, true);
}

/// The projected quad of a hinged door: hinge edge fixed, free edge swinging towards the
/// camera and outwards (a cheap perspective), taller as it comes closer.
struct DoorQuad {
    Vec2 hingeTop, hingeBottom, freeTop, freeBottom;
    bool frontVisible = true;

    /// u: 0 hinge .. 1 free edge; v: 0 top .. 1 bottom.
    Vec2 at(double u, double v) const noexcept
    {
        return lerp(lerp(hingeTop, freeTop, u), lerp(hingeBottom, freeBottom, u), v);
    }
    std::vector<Vec2> patch(double u0, double v0, double u1, double v1) const
    {
        return {at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)};
    }
};

DoorQuad doorQuad(double left, double top, double right, double bottom, int side, double openness)
{
    const double w = right - left;
    const double cy = (top + bottom) / 2;
    const double theta = kDoorMaxAngle * openness;
    const double hx = side > 0 ? right : left;
    const double toFree = side > 0 ? -1 : 1;
    const double fx = hx + toFree * w * (std::cos(theta) - 0.35 * std::sin(theta));
    const double half = (bottom - top) / 2 * (1 + 0.25 * std::sin(theta));
    DoorQuad q{{hx, top}, {hx, bottom}, {fx, cy - half}, {fx, cy + half}};
    q.frontVisible = (fx - hx) * toFree > 0;
    return q;
}

enum class DoorStyle { Cupboard, Fridge, Microwave };

void doorInterior(const SceneObject& o, DoorStyle style, double l, double t, double r, double b,
                  ShapeBuilder& s)
{
    Rng rng(o.look);
    const double w = r - l;
    const double h = b - t;
    if (style == DoorStyle::Microwave) {
        s.fill(roundedRect(l, t, r, b), Color{44, 46, 48}, Part::Interior);
        s.fill(ellipsePoints({l + w / 2, b - h * 0.22}, w * 0.36, h * 0.12), Color{150, 150, 146},
               Part::Interior);
        return;
    }
    const bool fridge = style == DoorStyle::Fridge;
    s.fill(roundedRect(l, t, r, b), fridge ? Color{226, 231, 230} : o.color.scaled(0.3),
           Part::Interior);
    const int shelves = fridge ? 3 : 1;
    for (int i = 1; i <= shelves; ++i) {
        const double y = t + h * i / (shelves + 1);
        s.line({{l + 1, y}, {r - 1, y}}, fridge ? Color{176, 182, 184} : o.color.scaled(0.55), 2.0,
               Part::Interior);
        // A few things standing on each shelf.
        double x = l + 4 + rng.uniform(0, 8);
        while (x < r - 14) {
            const double iw = rng.uniform(7, 15);
            const double ih = rng.uniform(8, std::min(22.0, h / (shelves + 1) - 4));
            const Color c{std::uint8_t(rng.integer(30, 220)), std::uint8_t(rng.integer(30, 220)),
                          std::uint8_t(rng.integer(30, 220))};
            s.fill(roundedRect(x, y - ih, std::min(x + iw, r - 3), y - 1, 1.5), c, Part::Interior);
            x += iw + rng.uniform(3, 12);
        }
    }
}

DoorStyle doorStyle(ObjectCategory category) noexcept
{
    if (category == ObjectCategory::Fridge)
        return DoorStyle::Fridge;
    if (category == ObjectCategory::Microwave)
        return DoorStyle::Microwave;
    return DoorStyle::Cupboard;
}

/// The door's opening (closed door rectangle): all of a cupboard or fridge, a microwave's
/// front left of its control panel.
Box doorOpening(const SceneObject& o, const ObjectPose& p)
{
    Box r{p.center.x - o.size.x / 2, p.center.y - o.size.y / 2, p.center.x + o.size.x / 2,
          p.center.y + o.size.y / 2};
    if (o.category == ObjectCategory::Microwave)
        r = {r.left + 3, r.top + 3, r.right - o.size.x * 0.24, r.bottom - 3};
    return r;
}

DoorQuad doorQuadOf(const SceneObject& o, const ObjectPose& p)
{
    const Box r = doorOpening(o, p);
    return doorQuad(r.left, r.top, r.right, r.bottom, o.side, p.openness);
}

/// Where a door's knob (v0 == v1) or vertical handle (v0 .. v1) sits, in door coordinates.
struct DoorGrip {
    double u, v0, v1;
};

DoorGrip doorGrip(const SceneObject& o)
{
    switch (doorStyle(o.category)) {
    case DoorStyle::Fridge:
        return {0.92, 0.28, 0.58};
    case DoorStyle::Microwave:
        return {0.9, 0.2, 0.8};
    case DoorStyle::Cupboard:
        break;
    }
    // Upper cupboards have the knob low, lower ones high: where a hand reaches.
    const double v = o.home.y < 150 ? 0.8 : 0.2;
    return {0.88, v, v};
}

void hingedShape(const SceneObject& o, const ObjectPose& p, DoorStyle style, Shape& shape)
{
    ShapeBuilder s(shape);
    if (style == DoorStyle::Microwave) {
        // The cabinet with its control panel on the right; the door covers the rest.
        const double l = p.center.x - o.size.x / 2;
        const double r = p.center.x + o.size.x / 2;
        const double t = p.center.y - o.size.y / 2;
        const double b = p.center.y + o.size.y / 2;
        s.fill(roundedRect(l, t, r, b, 3), o.color);
        const double panel = r - o.size.x * 0.24;
        s.fill(roundedRect(panel + 3, t + 5, r - 4, b - 5, 1.5), o.color.scaled(0.82));
        for (int i = 0; i < 4; ++i)
            s.fill(roundedRect(panel + 7, t + 9 + i * 8, r - 8, t + 14 + i * 8, 1),
                   o.accent.scaled(0.6 + 0.1 * i));
    }
    const Box opening = doorOpening(o, p);
    if (p.openness > 0.002)
        doorInterior(o, style, opening.left + 1, opening.top + 1, opening.right - 1,
                     opening.bottom - 1, s);
    const DoorQuad q = doorQuadOf(o, p);
    const double sinT = std::sin(kDoorMaxAngle * p.openness);
    const Color face = q.frontVisible ? o.color.scaled(1 - 0.25 * sinT)
                                      : o.color.mixed(Color{235, 235, 235}, 0.25).scaled(0.85);
    s.fill({q.hingeTop, q.freeTop, q.freeBottom, q.hingeBottom}, face);
    if (q.frontVisible) {
        if (style == DoorStyle::Cupboard)
            s.outline(q.patch(0.12, 0.07, 0.88, 0.93), face.scaled(0.78), 1.3);
        else if (style == DoorStyle::Microwave)
            s.fill(q.patch(0.08, 0.12, 0.8, 0.88), Color{38, 32, 30});
        else
            s.line({q.at(0.05, 0.3), q.at(0.95, 0.3)}, face.scaled(0.85), 1.2);
    } else if (style == DoorStyle::Fridge) {
        // Door shelves on the inside of a fridge door.
        for (double v : {0.3, 0.55, 0.8})
            s.fill(q.patch(0.1, v - 0.06, 0.9, v), Color{205, 212, 214});
    }
    s.line({q.freeTop, q.freeBottom}, o.color.scaled(0.55), 1.5 + 3 * sinT);
    if (!q.frontVisible)
        return;
    if (style == DoorStyle::Cupboard) {
        const DoorGrip g = doorGrip(o);
        const double radius = 3.6 * (1 + 0.2 * sinT);
        s.fill(ellipsePoints(q.at(g.u, g.v0), radius, radius, 0, 16), kMetal, Part::Knob, true);
        s.line({q.at(g.u, g.v0), q.at(g.u, g.v0)}, kMetal.scaled(1.25), 1.5, Part::Knob, true);
    } else {
        const DoorGrip g = doorGrip(o);
        s.line({q.at(g.u, g.v0), q.at(g.u, g.v1)}, style == DoorStyle::Fridge ? kMetal : o.accent,
               style == DoorStyle::Fridge ? 5.0 : 4.5, Part::Handle, true);
    }
}

/// The knob or handle point of a hinged door (the hand's hold).
Vec2 doorHold(const SceneObject& o, const ObjectPose& p)
{
    const DoorGrip g = doorGrip(o);
    return doorQuadOf(o, p).at(g.u, (g.v0 + g.v1) / 2);
}

Vec2 drawerHold(const SceneObject& o, const ObjectPose& p)
{
    const double k = 1 + 0.22 * p.openness;
    const double fh = o.size.y * k;
    const double fcy = p.center.y + kDrawerTravel * o.size.y * p.openness;
    return {p.center.x, fcy - fh / 2 + 0.3 * fh};
}

// ---------------------------------------------------------------------------------------------
// Portable objects, built in local coordinates (centre at the origin) and then placed.

struct LidPlace {
    Vec2 center;
    double angle = 0;
};

/// The lid's path as `openness` goes 0 -> 1: twist (0 .. 0.3), lift (.. 0.5), carry aside
/// and set down on the counter beside the object (.. 1). `seat` is the lid's centre when on,
/// `rest` its centre when set aside (local coordinates).
LidPlace lidPlace(double openness, Vec2 seat, Vec2 rest)
{
    constexpr double kLift = 16;
    if (openness < 0.3)
        return {seat, 0.1 * std::sin(openness / 0.3 * 4 * std::numbers::pi)};
    if (openness < 0.5)
        return {{seat.x, seat.y - kLift * (openness - 0.3) / 0.2}, 0};
    const double s = (openness - 0.5) / 0.5;
    const Vec2 lifted{seat.x, seat.y - kLift};
    Vec2 c = lerp(lifted, rest, s);
    c.y -= 14 * std::sin(std::numbers::pi * s);
    return {c, 0};
}

struct LidGeometry {
    Vec2 seat, rest;
    double width, height;
};

LidGeometry lidGeometry(const SceneObject& o)
{
    const double w = o.size.x;
    const double h = o.size.y;
    if (o.category == ObjectCategory::Bottle) {
        const double lw = 0.44 * w;
        return {{0, -h / 2 + 3.5}, {o.side * (w / 2 + lw / 2 + 9), h / 2 - 3.5}, lw, 7};
    }
    const double lw = 1.04 * w;
    return {{0, -h / 2 - 5}, {o.side * (w / 2 + lw / 2 + 8), h / 2 - 5}, lw, 10};
}

void lidShape(const SceneObject& o, const ObjectPose& p, ShapeBuilder& s)
{
    const LidGeometry g = lidGeometry(o);
    const LidPlace place = lidPlace(p.openness, g.seat, g.rest);
    Shape lid;
    ShapeBuilder l(lid);
    l.fill(roundedRect(-g.width / 2, -g.height / 2, g.width / 2, g.height / 2, 2.5), o.accent,
           Part::Lid, true);
    for (int i = 1; i < 5; ++i) {
        const double x = -g.width / 2 + g.width * i / 5;
        l.line({{x, -g.height / 2 + 1.5}, {x, g.height / 2 - 1.5}}, o.accent.scaled(0.75), 1.0,
               Part::Lid, true);
    }
    l.line({{-g.width / 2 + 2, -g.height / 2 + 1}, {g.width / 2 - 2, -g.height / 2 + 1}},
           o.accent.scaled(1.3), 1.0, Part::Lid, true);
    // Once carried aside the lid no longer belongs to the object's box.
    const bool detached = p.openness >= 0.5;
    Shape placed;
    placeShape(lid, {place.center, place.angle}, placed);
    for (Primitive& prim : placed) {
        prim.detached = detached;
        s.add(std::move(prim));
    }
}

void jarShape(const SceneObject& o, const ObjectPose& p, ShapeBuilder& s)
{
    const double w = o.size.x;
    const double h = o.size.y;
    const bool open = p.openness >= 0.3;
    s.fill(roundedRect(-0.42 * w, -h / 2 - 4, 0.42 * w, -h / 2 + 3, 1.5),
           o.color.mixed(Color{240, 240, 240}, 0.45), Part::Rim, open);
    s.fill(roundedRect(-w / 2, -h / 2, w / 2, h / 2, 0.2 * w), o.color);
    s.fill(roundedRect(-w / 2 + 1, -0.08 * h, w / 2 - 1, 0.26 * h), kPaper);
    s.line({{-0.3 * w, 0.03 * h}, {0.25 * w, 0.03 * h}}, o.accent.scaled(0.7), 1.6);
    s.line({{-0.3 * w, 0.14 * h}, {0.05 * w, 0.14 * h}}, o.accent.scaled(0.7), 1.2);
    s.line({{-0.3 * w, -0.36 * h}, {-0.3 * w, -0.14 * h}}, o.color.mixed(Color{255, 255, 255}, 0.5),
           2.2);
    if (open) // the opening seen from above
        s.fill(ellipsePoints({0, -h / 2 - 3}, 0.36 * w, 2.2, 0, 16), o.color.scaled(0.45),
               Part::Rim, true);
    lidShape(o, p, s);
}

void bottleShape(const SceneObject& o, const ObjectPose& p, ShapeBuilder& s)
{
    const double w = o.size.x;
    const double h = o.size.y;
    const bool open = p.openness >= 0.3;
    s.fill(roundedRect(-w / 2, -0.12 * h, w / 2, h / 2, 0.16 * w), o.color);
    s.fill({{-w / 2, -0.1 * h}, {w / 2, -0.1 * h}, {0.18 * w, -0.3 * h}, {-0.18 * w, -0.3 * h}},
           o.color);
    s.fill(roundedRect(-0.18 * w, -h / 2 + 6, 0.18 * w, -0.29 * h), o.color);
    s.fill(roundedRect(-0.2 * w, -h / 2 + 5, 0.2 * w, -h / 2 + 9, 1),
           o.color.mixed(Color{240, 240, 240}, 0.4), Part::Rim, open);
    s.fill(roundedRect(-w / 2 + 1, 0.06 * h, w / 2 - 1, 0.3 * h), kPaper.mixed(o.accent, 0.3));
    s.line({{-0.28 * w, -0.05 * h}, {-0.28 * w, 0.42 * h}},
           o.color.mixed(Color{255, 255, 255}, 0.45), 2.0);
    lidShape(o, p, s);
}

void knifeShape(const SceneObject& o, ShapeBuilder& s)
{
    const double len = o.size.x;
    const double t = o.size.y;
    const double hx = -len / 2 + 0.38 * len;
    s.fill({{hx - 1, -t / 2},
            {len / 2 - 0.18 * len, -t / 2},
            {len / 2, -0.1 * t},
            {len / 2 - 0.1 * len, 0.22 * t},
            {hx + 0.1 * len, t / 2},
            {hx - 1, t / 2}},
           o.color);
    s.line({{hx + 2, -t / 2 + 1}, {len / 2 - 0.2 * len, -t / 2 + 1}}, o.color.scaled(1.2), 1.0);
    s.fill(roundedRect(-len / 2, -0.42 * t, hx, 0.42 * t, 3), o.accent, Part::Handle, true);
    for (const double x : {-len / 2 + 0.1 * len, -len / 2 + 0.26 * len})
        s.fill(ellipsePoints({x, 0}, 1.2, 1.2, 0, 8), kMetal, Part::Handle, true);
}

void spoonShape(const SceneObject& o, ShapeBuilder& s)
{
    const double len = o.size.x;
    const double t = o.size.y;
    s.line({{-len / 2 + 2, 0}, {len / 2 - 0.3 * len, 0}}, o.color, 0.38 * t, Part::Handle, true);
    s.fill(ellipsePoints({len / 2 - 0.16 * len, 0}, 0.16 * len, t / 2, 0, 20), o.color);
    s.fill(ellipsePoints({len / 2 - 0.15 * len, 0}, 0.11 * len, t / 2 - 2, 0, 16),
           o.color.scaled(0.8));
}

/// The outline of a vegetable (local coordinates).
std::vector<Vec2> vegetableOutline(const SceneObject& o)
{
    const double w = o.size.x;
    const double h = o.size.y;
    if (o.category == ObjectCategory::Carrot) {
        std::vector<Vec2> top, bottom;
        constexpr int kSteps = 8;
        for (int i = 0; i <= kSteps; ++i) {
            const double u = double(i) / kSteps;
            const double x = -w / 2 + w * u;
            const double half = h / 2 * (1 - 0.85 * u * u) * (i == 0 ? 0.85 : 1);
            top.push_back({x, -half});
            bottom.push_back({x, half});
        }
        std::vector<Vec2> points = top;
        points.insert(points.end(), bottom.rbegin(), bottom.rend());
        return points;
    }
    Rng rng(o.look);
    const double p1 = rng.uniform(0, 2 * std::numbers::pi);
    const double p2 = rng.uniform(0, 2 * std::numbers::pi);
    const bool onion = o.category == ObjectCategory::Onion;
    std::vector<Vec2> points;
    constexpr int kSegments = 28;
    for (int i = 0; i < kSegments; ++i) {
        const double a = 2 * std::numbers::pi * i / kSegments;
        double r = 1 + (onion ? 0.03 : 0.07) * std::sin(3 * a + p1) + 0.04 * std::sin(5 * a + p2);
        // An onion narrows to a tip at the top.
        if (onion)
            r *= 1 + 0.22 * std::pow(std::max(0.0, -std::sin(a)), 8);
        points.push_back({w / 2 * r * std::cos(a), h / 2 * r * std::sin(a)});
    }
    return points;
}

/// Sutherland-Hodgman clip of a polygon to the slab lo <= x <= hi.
std::vector<Vec2> clipSlab(const std::vector<Vec2>& polygon, double lo, double hi)
{
    const auto clip = [](const std::vector<Vec2>& in, double edge, bool keepAbove) {
        std::vector<Vec2> out;
        const auto inside = [&](Vec2 p) { return keepAbove ? p.x >= edge : p.x <= edge; };
        for (std::size_t i = 0; i < in.size(); ++i) {
            const Vec2 a = in[i];
            const Vec2 b = in[(i + 1) % in.size()];
            if (inside(a))
                out.push_back(a);
            if (inside(a) != inside(b)) {
                const double t = (edge - a.x) / (b.x - a.x);
                out.push_back({edge, a.y + (b.y - a.y) * t});
            }
        }
        return out;
    };
    return clip(clip(polygon, lo, true), hi, false);
}

/// x of the k-th cut in cutting order (right to left, away from the holding hand).
double cutX(const SceneObject& o, int k)
{
    const int cuts = std::max(1, o.pieces - 1);
    const double w = o.size.x;
    const double lo = o.category == ObjectCategory::Carrot ? -0.18 * w : -0.16 * w;
    const double hi = o.category == ObjectCategory::Carrot ? 0.4 * w : 0.34 * w;
    const int j = cuts - 1 - std::clamp(k, 0, cuts - 1);
    return cuts == 1 ? (lo + hi) / 2 : lo + (hi - lo) * j / (cuts - 1);
}

void vegetableShape(const SceneObject& o, const ObjectPose& p, ShapeBuilder& s)
{
    const bool carrot = o.category == ObjectCategory::Carrot;
    const double w = o.size.x;
    const double h = o.size.y;
    if (carrot) {
        for (const double dy : {-0.3, 0.0, 0.3})
            s.line({{-w / 2 + 1, dy * h * 0.3}, {-w / 2 - 11, dy * h * 1.1}}, Color{40, 130, 60},
                   2.6);
    }
    const std::vector<Vec2> outline = vegetableOutline(o);
    // Peeling shows the flesh colour in growing patches; fully peeled is all flesh.
    const Color skin = p.peel >= 1 ? o.accent : o.color;
    const int cuts = completedCuts(o, p.cut);
    const int total = std::max(1, o.pieces - 1);
    std::vector<double> edges{-1e9};
    for (int k = cuts - 1; k >= 0; --k)
        edges.push_back(cutX(o, k));
    edges.push_back(1e9);
    const double gap = cuts == total ? 4.0 : 2.5;
    Rng rng(o.look ^ 0x5eedULL);
    const int patches = int(std::floor(p.peel * 10));
    std::vector<Vec2> spots;
    for (int i = 0; i < 10; ++i)
        spots.push_back({rng.uniform(-0.35, 0.35) * w, rng.uniform(-0.3, 0.3) * h});
    for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
        std::vector<Vec2> piece = cuts == 0 ? outline : clipSlab(outline, edges[i], edges[i + 1]);
        if (piece.size() < 3)
            continue;
        const double dx = gap * double(i);
        for (Vec2& v : piece)
            v.x += dx;
        s.fill(piece, skin);
        if (i > 0) {
            // The cut face: the flesh showing at the piece's left edge.
            double top = 1e9;
            double bottom = -1e9;
            for (const Vec2& v : piece) {
                if (std::abs(v.x - (edges[i] + dx)) < 1e-6) {
                    top = std::min(top, v.y);
                    bottom = std::max(bottom, v.y);
                }
            }
            if (bottom > top)
                s.line({{edges[i] + dx + 1, top + 1}, {edges[i] + dx + 1, bottom - 1}},
                       o.accent.mixed(Color{245, 245, 245}, 0.3), 2.0);
        }
    }
    if (p.peel < 1) {
        for (int i = 0; i < patches; ++i)
            s.fill(ellipsePoints(spots[std::size_t(i)], 0.16 * w, 0.14 * h, 0.5 * i, 12), o.accent);
    }
    if (carrot) {
        for (int i = 1; i < 6; ++i) {
            const double x = -w / 2 + w * i / 7.0;
            const double half = h / 2 * (1 - 0.85 * std::pow((x + w / 2) / w, 2)) * 0.6;
            s.line({{x, -half}, {x + 1.5, -half * 0.2}}, o.color.scaled(0.72), 1.0);
        }
    } else if (o.category == ObjectCategory::Onion && p.peel < 0.5) {
        for (const double u : {-0.22, 0.0, 0.22})
            s.line({{u * w, -0.42 * h}, {u * w * 1.25, 0}, {u * w, 0.42 * h}}, o.color.scaled(0.7),
                   1.0);
    } else if (o.category == ObjectCategory::Potato && p.peel < 0.5) {
        for (int i = 0; i < 4; ++i)
            s.fill(ellipsePoints(spots[std::size_t(9 - i)], 1.3, 1.0, 0, 8), o.color.scaled(0.55));
    }
}

Vec2 rotate(Vec2 v, double angle) noexcept
{
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    return {c * v.x - s * v.y, s * v.x + c * v.y};
}

Vec2 localToWorld(const ObjectPose& p, Vec2 local) noexcept
{
    const Vec2 r = rotate(local, p.angle);
    return {p.center.x + r.x, p.center.y + r.y};
}

/// The point of a tool that does the work: the middle of a knife's edge, a spoon's bowl.
Vec2 workingPoint(const SceneObject& tool) noexcept
{
    if (tool.category == ObjectCategory::Spoon)
        return {tool.size.x / 2 - 0.16 * tool.size.x, 0};
    return {0.2 * tool.size.x, 0};
}

/// Fingers wrap across a long object lying on the counter, pointing away from the body.
double acrossAngle(const ObjectPose& p) noexcept
{
    return p.angle - std::numbers::pi / 2;
}

/// Fingers close round an upright object from the side the hand comes from.
double besideAngle(const ObjectPose& p, HandSide side) noexcept
{
    return p.angle + (side == HandSide::Left ? -0.35 : std::numbers::pi + 0.35);
}

} // namespace

Shape objectShape(const SceneObject& object, const ObjectPose& pose)
{
    Shape shape;
    switch (object.category) {
    case ObjectCategory::Drawer:
        drawerShape(object, pose, shape);
        return shape;
    case ObjectCategory::Cupboard:
    case ObjectCategory::Fridge:
    case ObjectCategory::Microwave:
        hingedShape(object, pose, doorStyle(object.category), shape);
        return shape;
    default:
        break;
    }
    Shape local;
    ShapeBuilder s(local);
    switch (object.category) {
    case ObjectCategory::Jar:
        jarShape(object, pose, s);
        break;
    case ObjectCategory::Bottle:
        bottleShape(object, pose, s);
        break;
    case ObjectCategory::Knife:
        knifeShape(object, s);
        break;
    case ObjectCategory::Spoon:
        spoonShape(object, s);
        break;
    default:
        vegetableShape(object, pose, s);
        // A vegetable is held as a whole: all of it is the interaction region.
        for (Primitive& p : local)
            p.region = true;
        break;
    }
    placeShape(local, {pose.center, pose.angle}, shape);
    return shape;
}

Anchor objectAnchor(const SceneObject& object, const ObjectPose& pose, Grip grip, HandSide side)
{
    const double w = object.size.x;
    const double h = object.size.y;
    switch (object.category) {
    case ObjectCategory::Drawer:
        return {drawerHold(object, pose), -std::numbers::pi / 2, 0.75};
    case ObjectCategory::Cupboard:
        return {doorHold(object, pose), -std::numbers::pi / 2 - 0.2 * object.side, 0.7};
    case ObjectCategory::Fridge:
    case ObjectCategory::Microwave:
        return {doorHold(object, pose), -std::numbers::pi / 2 + 0.9 * object.side, 0.8};
    case ObjectCategory::Jar:
    case ObjectCategory::Bottle:
        if (grip == Grip::Lid) {
            const LidGeometry g = lidGeometry(object);
            const LidPlace place = lidPlace(pose.openness, g.seat, g.rest);
            return {localToWorld(pose, place.center),
                    pose.angle - std::numbers::pi / 2 + place.angle, 0.55};
        }
        return {localToWorld(pose, {side == HandSide::Left ? -0.2 * w : 0.2 * w,
                                    object.category == ObjectCategory::Jar ? 0.1 * h : 0.2 * h}),
                besideAngle(pose, side), 0.6};
    case ObjectCategory::Knife:
    case ObjectCategory::Spoon:
        return {localToWorld(pose, {-w / 2 + 0.19 * w, 0}), acrossAngle(pose), 0.85};
    default:
        break;
    }
    // Vegetables: held still at their left end while cut, or picked up whole.
    if (grip == Grip::Steady)
        return {localToWorld(pose, {-0.32 * w, 0}), acrossAngle(pose) + 0.25, 0.4};
    return {pose.center, acrossAngle(pose), 0.65};
}

Vec2 cutPoint(const SceneObject& vegetable, const ObjectPose& pose, int k)
{
    // Cuts go right to left and only pieces right of a cut move, so the line stays put.
    return localToWorld(pose, {cutX(vegetable, k), 0});
}

ObjectPose toolPoseAt(const SceneObject& tool, const ObjectPose& pose, Vec2 point, double angle)
{
    ObjectPose result = pose;
    const Vec2 r = rotate(workingPoint(tool), angle);
    result.center = {point.x - r.x, point.y - r.y};
    result.angle = angle;
    return result;
}

} // namespace hp::core
