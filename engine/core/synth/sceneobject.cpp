// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/sceneobject.h"

#include <algorithm>
#include <cmath>

namespace hp::core {

std::string_view categoryName(ObjectCategory category) noexcept
{
    switch (category) {
    case ObjectCategory::Cupboard:
        return "cupboard";
    case ObjectCategory::Drawer:
        return "drawer";
    case ObjectCategory::Fridge:
        return "fridge";
    case ObjectCategory::Microwave:
        return "microwave/oven";
    case ObjectCategory::Jar:
        return "jar";
    case ObjectCategory::Bottle:
        return "bottle";
    case ObjectCategory::Knife:
        return "knife";
    case ObjectCategory::Spoon:
        return "spoon";
    case ObjectCategory::Carrot:
        return "carrot";
    case ObjectCategory::Onion:
        return "onion";
    case ObjectCategory::Potato:
        return "potato";
    }
    return "unknown";
}

bool isStationary(ObjectCategory category) noexcept
{
    return category == ObjectCategory::Cupboard || category == ObjectCategory::Drawer ||
           category == ObjectCategory::Fridge || category == ObjectCategory::Microwave;
}

bool hasLid(ObjectCategory category) noexcept
{
    return category == ObjectCategory::Jar || category == ObjectCategory::Bottle;
}

bool isVegetable(ObjectCategory category) noexcept
{
    return category == ObjectCategory::Carrot || category == ObjectCategory::Onion ||
           category == ObjectCategory::Potato;
}

std::vector<std::string_view> applicableStates(ObjectCategory category)
{
    if (isStationary(category))
        return {"open", "close"};
    if (hasLid(category))
        return {"open", "close", "inhand", "outofhand"};
    if (category == ObjectCategory::Carrot)
        return {"inhand", "outofhand", "raw", "whole", "cut"};
    if (isVegetable(category))
        return {"inhand", "outofhand", "raw", "whole", "cut", "peeled", "unpeeled"};
    return {"inhand", "outofhand"};
}

ObjectPose mixPoses(const ObjectPose& a, const ObjectPose& b, double t) noexcept
{
    const auto mix = [t](double x, double y) { return x + (y - x) * t; };
    return {{mix(a.center.x, b.center.x), mix(a.center.y, b.center.y)},
            mix(a.angle, b.angle),
            mix(a.openness, b.openness),
            mix(a.cut, b.cut),
            mix(a.peel, b.peel)};
}

int completedCuts(const SceneObject& object, double cut) noexcept
{
    const int cuts = std::max(1, object.pieces - 1);
    return std::clamp(int(std::floor(cut * cuts + 1e-9)), 0, cuts);
}

StateLabels stateLabels(const SceneObject& object, const ObjectPose& pose, bool inHand)
{
    StateLabels labels;
    const ObjectCategory c = object.category;
    if (isStationary(c)) {
        // A door or drawer reads as open once it is half way.
        labels.states.push_back(pose.openness >= 0.5 ? "open" : "close");
        labels.ambiguous = pose.openness > 0.15 && pose.openness < 0.85;
        return labels;
    }
    if (hasLid(c)) {
        // The lid is off once it has been lifted (openness 0.4, see objectgeometry.cpp).
        labels.states.push_back(pose.openness >= 0.4 ? "open" : "close");
        labels.ambiguous = pose.openness > 0.15 && pose.openness < 0.6;
    }
    labels.states.push_back(inHand ? "inhand" : "outofhand");
    if (isVegetable(c)) {
        labels.states.push_back("raw");
        labels.states.push_back(completedCuts(object, pose.cut) > 0 ? "cut" : "whole");
        if (c != ObjectCategory::Carrot) {
            labels.states.push_back(pose.peel >= 0.5 ? "peeled" : "unpeeled");
            labels.ambiguous = labels.ambiguous || (pose.peel > 0.2 && pose.peel < 0.8);
        }
    }
    return labels;
}

} // namespace hp::core
