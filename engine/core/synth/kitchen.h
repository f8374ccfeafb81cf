// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/synth/handgeometry.h"
#include "core/synth/rng.h"
#include "core/synth/sceneobject.h"
#include "core/synth/shape.h"

#include <cstdint>
#include <vector>

namespace hp::core {

/// The camera's view in world units: the 456x256 detector frame.
inline constexpr double kViewWidth = 456;
inline constexpr double kViewHeight = 256;

/// One participant's kitchen, shared by all of that participant's videos (as in EPIC, where
/// a participant films one kitchen): the wall, counter and cabinet look, the fixtures that can
/// be opened (drawers, cupboards, a fridge, a microwave), the decor that never moves (closed
/// cabinet fronts, sink, board, plate, towel) and the participant's hands.
///
/// World units are pixels of the 456x256 detector frame; the camera sees a 456x256 window of
/// the `width` x `height` world.
struct Kitchen {
    int participant = 0;
    double width = 760;
    double height = 330;
    double counterBack = 140;  ///< y where the counter top meets the wall
    double counterFront = 238; ///< y of the counter's front edge (cabinet fronts below)
    double counterRight = 760; ///< the counter ends here (a fridge may stand beyond)

    Color wall, grout, counter, cabinet;
    double tile = 20;     ///< wall tile size
    int counterStyle = 0; ///< 0 speckled stone, 1 wood
    HandLook hands;
    std::uint64_t textureSeed = 0;

    std::vector<SceneObject> fixtures; ///< ids 0..n-1
    Shape decor;                       ///< world coordinates, drawn into the background
    std::vector<Box> decorBoxes;       ///< decor items the detector may see (world units)
    std::vector<Box> keepClear;        ///< counter areas no portable object stands on
};

/// Builds participant `participant`'s kitchen from `rng` (pure: same stream, same kitchen).
Kitchen makeKitchen(int participant, const Rng& rng);

/// The objects of one video: the kitchen's fixtures (same ids) followed by three to five
/// portable objects standing on the counter (jars, bottles, knives, spoons, vegetables; a
/// knife whenever there is a vegetable to cut).
std::vector<SceneObject> furnish(const Kitchen& kitchen, const Rng& rng);

} // namespace hp::core
