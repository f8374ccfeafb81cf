// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/kitchen.h"

#include "core/synth/objectgeometry.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hp::core {

namespace {

constexpr std::array<Color, 6> kWalls{{{205, 225, 235},
                                       {230, 220, 200},
                                       {238, 238, 236},
                                       {190, 210, 195},
                                       {200, 200, 204},
                                       {170, 200, 225}}};
constexpr std::array<Color, 6> kCabinets{{{236, 238, 240},
                                          {90, 140, 190},
                                          {50, 80, 120},
                                          {110, 70, 40},
                                          {95, 120, 90},
                                          {150, 150, 150}}};
constexpr std::array<Color, 4> kStones{
    {{120, 120, 125}, {60, 62, 66}, {215, 218, 220}, {150, 160, 170}}};
constexpr std::array<Color, 3> kWoods{{{70, 110, 150}, {90, 140, 185}, {50, 80, 120}}};
constexpr std::array<Color, 6> kSkins{{{95, 135, 190},
                                       {120, 160, 205},
                                       {80, 110, 160},
                                       {60, 85, 125},
                                       {140, 175, 220},
                                       {45, 65, 100}}};

Color vary(Color c, Rng& rng, double amount)
{
    const auto ch = [&](std::uint8_t v) {
        return std::uint8_t(std::clamp(v + rng.normal(0, amount), 0.0, 255.0));
    };
    return {ch(c.b), ch(c.g), ch(c.r)};
}

Color randomColor(Rng& rng, int lo = 30, int hi = 220)
{
    return {std::uint8_t(rng.integer(lo, hi)), std::uint8_t(rng.integer(lo, hi)),
            std::uint8_t(rng.integer(lo, hi))};
}

Box boxAround(Vec2 c, Vec2 size)
{
    return {c.x - size.x / 2, c.y - size.y / 2, c.x + size.x / 2, c.y + size.y / 2};
}

bool overlaps(const Box& a, const Box& b, double margin)
{
    return a.left - margin < b.right && b.left - margin < a.right && a.top - margin < b.bottom &&
           b.top - margin < a.bottom;
}

SceneObject fixture(ObjectCategory category, Vec2 center, Vec2 size, int side, Color color,
                    Color accent, Rng& rng)
{
    SceneObject o;
    o.category = category;
    o.home = center;
    o.size = size;
    o.side = side;
    o.color = color;
    o.accent = accent;
    o.look = rng.next();
    return o;
}

void addDecorItem(Kitchen& k, const Shape& shape, bool detectable)
{
    k.decor.insert(k.decor.end(), shape.begin(), shape.end());
    if (detectable)
        k.decorBoxes.push_back(objectBounds(shape));
}

} // namespace

Kitchen makeKitchen(int participant, const Rng& stream)
{
    Rng rng = stream;
    Kitchen k;
    k.participant = participant;
    k.wall = vary(kWalls[std::size_t(rng.index(int(kWalls.size())))], rng, 8);
    k.grout = k.wall.scaled(0.82);
    k.cabinet = vary(kCabinets[std::size_t(rng.index(int(kCabinets.size())))], rng, 6);
    k.counterStyle = rng.index(2);
    k.counter = k.counterStyle == 1
                    ? vary(kWoods[std::size_t(rng.index(int(kWoods.size())))], rng, 6)
                    : vary(kStones[std::size_t(rng.index(int(kStones.size())))], rng, 6);
    k.tile = rng.uniform(16, 26);
    k.hands.skin = vary(kSkins[std::size_t(rng.index(int(kSkins.size())))], rng, 5);
    k.hands.sleeve = randomColor(rng, 20, 200);
    k.hands.scale = rng.uniform(1.25, 1.45);
    k.textureSeed = rng.next();

    const bool fridge = rng.chance(0.6);
    k.counterRight = fridge ? 600 : k.width;
    const Color handle = randomColor(rng, 40, 120);
    if (fridge)
        k.fixtures.push_back(fixture(ObjectCategory::Fridge, {682, 168}, {136, 316}, 1,
                                     vary(Color{228, 230, 230}, rng, 6), handle, rng));

    // Counter front: columns of a drawer above a cupboard door.
    const double columnW = rng.uniform(108, 124);
    const int columns = int((k.counterRight - 16) / columnW);
    const double x0 = (k.counterRight - columns * columnW) / 2;
    const int drawerColumn = rng.index(columns);
    int secondDrawer = rng.chance(0.5) ? rng.index(columns) : -1;
    if (secondDrawer == drawerColumn)
        secondDrawer = -1;
    const int lowerCupboard = rng.index(columns);
    for (int c = 0; c < columns; ++c) {
        const double cx = x0 + columnW * (c + 0.5);
        SceneObject drawer = fixture(ObjectCategory::Drawer, {cx, 264}, {columnW - 8, 40}, 1,
                                     k.cabinet, k.cabinet.scaled(0.7), rng);
        SceneObject door = fixture(ObjectCategory::Cupboard, {cx, 309}, {columnW - 8, 38},
                                   rng.chance(0.5) ? 1 : -1, k.cabinet, handle, rng);
        if (c == drawerColumn || c == secondDrawer)
            k.fixtures.push_back(drawer);
        else
            addDecorItem(k, objectShape(drawer, {drawer.home}), false);
        if (c == lowerCupboard)
            k.fixtures.push_back(door);
        else
            addDecorItem(k, objectShape(door, {door.home}), false);
    }

    // Wall cupboards, some of them openable, with gaps of bare wall.
    const double upperW = rng.uniform(92, 106);
    const int uppers = int((k.counterRight - 16) / (upperW + 6));
    const int openable = rng.index(uppers);
    int secondOpenable = rng.chance(0.4) ? rng.index(uppers) : -1;
    for (int c = 0; c < uppers; ++c) {
        const double cx = 8 + (upperW + 6) * (c + 0.5);
        SceneObject door = fixture(ObjectCategory::Cupboard, {cx, 56}, {upperW, 96},
                                   rng.chance(0.5) ? 1 : -1, k.cabinet, handle, rng);
        if (c == openable || c == secondOpenable)
            k.fixtures.push_back(door);
        else if (rng.chance(0.7))
            addDecorItem(k, objectShape(door, {door.home}), false);
    }

    // Sink, board, plate and towel on the counter; a microwave at the back of it.
    const double sinkX = rng.uniform(80, k.counterRight - 80);
    Shape sink;
    sink.push_back({roundedRect(sinkX - 46, 150, sinkX + 46, 198, 8), Color{175, 172, 168}});
    sink.push_back({roundedRect(sinkX - 40, 154, sinkX + 40, 194, 7), Color{120, 118, 116}});
    sink.push_back({{{sinkX + 20, 146}, {sinkX + 20, 132}, {sinkX + 2, 132}, {sinkX + 2, 140}},
                    Color{200, 200, 198},
                    4.0});
    addDecorItem(k, sink, true);
    k.keepClear.push_back({sinkX - 52, 120, sinkX + 52, 204});

    if (rng.chance(0.4)) {
        double mx = rng.uniform(70, k.counterRight - 70);
        if (std::abs(mx - sinkX) < 110)
            mx = sinkX + (mx < sinkX ? -110 : 110);
        mx = std::clamp(mx, 60.0, k.counterRight - 60);
        SceneObject microwave =
            fixture(ObjectCategory::Microwave, {mx, 127}, {104, 62}, -1,
                    vary(Color{60, 60, 62}, rng, 10), Color{190, 190, 190}, rng);
        k.fixtures.push_back(microwave);
        k.keepClear.push_back(boxAround(microwave.home, {116, 70}));
    }
    const auto freeSpot = [&](Vec2 size, Box& placed) {
        for (int attempt = 0; attempt < 100; ++attempt) {
            const Vec2 c{
                rng.uniform(size.x / 2 + 10, k.counterRight - size.x / 2 - 10),
                rng.uniform(k.counterBack + 20 + size.y / 2, k.counterFront - 6 - size.y / 2)};
            const Box b = boxAround(c, size);
            if (std::none_of(k.keepClear.begin(), k.keepClear.end(),
                             [&](const Box& o) { return overlaps(b, o, 4); })) {
                placed = b;
                return true;
            }
        }
        return false;
    };
    Box spot;
    if (freeSpot({rng.uniform(70, 90), rng.uniform(34, 44)}, spot)) {
        Shape board;
        board.push_back({roundedRect(spot.left, spot.top, spot.right, spot.bottom, 4),
                         vary(Color{110, 160, 200}, rng, 10)});
        board.push_back(
            {roundedRect(spot.left + 3, spot.top + 3, spot.right - 3, spot.bottom - 3, 3),
             vary(Color{120, 172, 212}, rng, 6)});
        addDecorItem(k, board, true);
    }
    if (freeSpot({44, 26}, spot)) {
        const Vec2 c = spot.center();
        Shape plate;
        plate.push_back({ellipsePoints(c, 22, 13), Color{236, 236, 236}});
        plate.push_back({ellipsePoints(c, 15, 8.5), Color{222, 222, 224}});
        addDecorItem(k, plate, true);
        k.keepClear.push_back(spot);
    }
    if (rng.chance(0.6)) {
        const double tx = rng.uniform(20, k.counterRight - 40);
        const Color cloth = randomColor(rng, 60, 230);
        Shape towel;
        towel.push_back(
            {roundedRect(tx, k.counterFront - 4, tx + 26, k.counterFront + 40, 2), cloth});
        for (int i = 1; i < 4; ++i)
            towel.push_back(
                {{{tx + 1, k.counterFront + i * 10.0}, {tx + 25, k.counterFront + i * 10.0}},
                 cloth.scaled(0.7),
                 1.5});
        addDecorItem(k, towel, true);
    }
    for (std::size_t i = 0; i < k.fixtures.size(); ++i)
        k.fixtures[i].id = int(i);
    return k;
}

std::vector<SceneObject> furnish(const Kitchen& kitchen, const Rng& stream)
{
    Rng rng = stream;
    std::vector<SceneObject> objects = kitchen.fixtures;
    constexpr std::array<ObjectCategory, 7> kPool{ObjectCategory::Jar,    ObjectCategory::Bottle,
                                                  ObjectCategory::Knife,  ObjectCategory::Spoon,
                                                  ObjectCategory::Carrot, ObjectCategory::Onion,
                                                  ObjectCategory::Potato};
    std::vector<ObjectCategory> chosen;
    const int count = rng.integer(3, 5);
    while (int(chosen.size()) < count) {
        const ObjectCategory c = kPool[std::size_t(rng.index(int(kPool.size())))];
        if (std::count(chosen.begin(), chosen.end(), c) < (c == ObjectCategory::Knife ? 1 : 2))
            chosen.push_back(c);
    }
    const bool vegetable = std::any_of(chosen.begin(), chosen.end(), isVegetable);
    if (vegetable && std::find(chosen.begin(), chosen.end(), ObjectCategory::Knife) == chosen.end())
        chosen.push_back(ObjectCategory::Knife);

    std::vector<Box> taken = kitchen.keepClear;
    for (const ObjectCategory category : chosen) {
        SceneObject o;
        o.category = category;
        o.look = rng.next();
        o.side = rng.chance(0.5) ? 1 : -1;
        o.pieces = rng.integer(4, 6);
        switch (category) {
        case ObjectCategory::Jar: {
            constexpr std::array<Color, 4> kContents{
                {{40, 40, 160}, {30, 140, 210}, {60, 140, 90}, {30, 50, 80}}};
            o.size = {rng.uniform(34, 40), rng.uniform(42, 50)};
            o.color = vary(kContents[std::size_t(rng.index(4))], rng, 8);
            o.accent = randomColor(rng);
            break;
        }
        case ObjectCategory::Bottle: {
            constexpr std::array<Color, 3> kGlass{{{60, 110, 40}, {30, 60, 100}, {200, 170, 120}}};
            o.size = {rng.uniform(22, 26), rng.uniform(70, 82)};
            o.color = vary(kGlass[std::size_t(rng.index(3))], rng, 8);
            o.accent = randomColor(rng);
            break;
        }
        case ObjectCategory::Knife:
            o.size = {rng.uniform(78, 88), rng.uniform(11, 13)};
            o.color = vary(Color{200, 198, 195}, rng, 5);
            o.accent = rng.chance(0.5) ? Color{30, 30, 32} : vary(Color{50, 90, 140}, rng, 10);
            break;
        case ObjectCategory::Spoon:
            o.size = {rng.uniform(56, 64), rng.uniform(11, 13)};
            o.color = rng.chance(0.5) ? vary(Color{195, 195, 192}, rng, 5)
                                      : vary(Color{80, 130, 180}, rng, 8);
            o.accent = o.color;
            break;
        case ObjectCategory::Carrot:
            o.size = {rng.uniform(58, 68), rng.uniform(13, 16)};
            o.color = vary(Color{30, 120, 235}, rng, 8);
            o.accent = vary(Color{70, 170, 250}, rng, 6);
            break;
        case ObjectCategory::Onion:
            o.size = {rng.uniform(28, 34), rng.uniform(28, 32)};
            o.color = rng.chance(0.7) ? vary(Color{50, 120, 185}, rng, 8)
                                      : vary(Color{90, 50, 140}, rng, 8);
            o.accent = vary(Color{225, 215, 235}, rng, 5);
            break;
        default:
            o.size = {rng.uniform(32, 38), rng.uniform(22, 26)};
            o.color = vary(Color{70, 120, 160}, rng, 8);
            o.accent = vary(Color{150, 215, 235}, rng, 6);
            break;
        }
        // The footprint includes where a lid will be set down.
        const double lidRoom = hasLid(category) ? o.size.x + 14 : 0;
        for (int attempt = 0; attempt < 200; ++attempt) {
            const double bottom = rng.uniform(kitchen.counterBack + 36, kitchen.counterFront - 6);
            const Vec2 c{rng.uniform(o.size.x / 2 + 12 + lidRoom,
                                     kitchen.counterRight - o.size.x / 2 - 12 - lidRoom),
                         bottom - o.size.y / 2};
            Box footprint = boxAround(c, o.size);
            footprint.top -= hasLid(category) ? 12 : 0;
            if (o.side > 0)
                footprint.right += lidRoom;
            else
                footprint.left -= lidRoom;
            if (std::none_of(taken.begin(), taken.end(),
                             [&](const Box& b) { return overlaps(footprint, b, 6); })) {
                o.home = c;
                o.id = int(objects.size());
                objects.push_back(o);
                taken.push_back(footprint);
                break;
            }
        }
    }
    return objects;
}

} // namespace hp::core
