// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"
#include "core/synth/shape.h"

#include <cstdint>
#include <string_view>
#include <vector>

namespace hp::core {

/// Object categories of the synthetic kitchen, named as in EPIC-STATES (reference 4.1).
enum class ObjectCategory : std::uint8_t {
    Cupboard,
    Drawer,
    Fridge,
    Microwave,
    Jar,
    Bottle,
    Knife,
    Spoon,
    Carrot,
    Onion,
    Potato,
};

/// "cupboard", ..., "microwave/oven" (the EPIC-STATES object names).
std::string_view categoryName(ObjectCategory category) noexcept;
/// Fixtures (cupboards, drawers, fridges, microwaves) are touched, not carried: HOA contact
/// state 4 (stationary) rather than 3 (portable).
bool isStationary(ObjectCategory category) noexcept;
/// Jars and bottles: a lid or cap that comes off.
bool hasLid(ObjectCategory category) noexcept;
bool isVegetable(ObjectCategory category) noexcept;
/// The EPIC-STATES states that apply to the category (reference 4.1), e.g. drawer: open, close.
std::vector<std::string_view> applicableStates(ObjectCategory category);

/// One object of a video's world; fixed for the whole video. Units are world units
/// (1 unit = 1 pixel of the 456x256 detector frame); y grows downwards.
struct SceneObject {
    int id = 0; ///< 0-based, unique in the video
    ObjectCategory category = ObjectCategory::Jar;
    Vec2 size; ///< width and height of the closed object (portable: lying or standing upright)
    Vec2 home; ///< centre at the start of the video
    /// Doors: +1 hinge on the right, -1 on the left. Lidded objects: the side the lid is put.
    int side = 1;
    Color color;            ///< main colour (panel, glass, skin of a vegetable)
    Color accent;           ///< second colour (content of a jar, lid, flesh of a vegetable, handle)
    std::uint64_t look = 0; ///< seeds the object's small details (grain, spots, contents)
    int pieces = 4;         ///< vegetables: pieces when fully cut
};

/// The changing state of an object at one instant.
struct ObjectPose {
    Vec2 center;         ///< world units
    double angle = 0;    ///< radians, portable objects only
    double openness = 0; ///< 0 closed .. 1 open (doors, drawers; lids: 0 on .. 1 set aside)
    double cut = 0;      ///< vegetables: 0 whole .. 1 cut into `pieces`
    double peel = 0;     ///< onions and potatoes: 0 unpeeled .. 1 peeled
};

/// Linear blend of two poses (centre, angle and every state value).
ObjectPose mixPoses(const ObjectPose& a, const ObjectPose& b, double t) noexcept;

/// EPIC-STATES labels of an object in `pose`, in the vocabulary order (open/close,
/// inhand/outofhand, raw/cooked, whole/cut, peeled/unpeeled). `ambiguous` is set while a
/// state is half way (a door half open, a lid half off): EPIC-STATES rejected such crops.
struct StateLabels {
    std::vector<std::string_view> states;
    bool ambiguous = false;
};
StateLabels stateLabels(const SceneObject& object, const ObjectPose& pose, bool inHand);

/// Completed cuts of a vegetable at `cut` progress (0 .. pieces-1).
int completedCuts(const SceneObject& object, double cut) noexcept;

} // namespace hp::core
