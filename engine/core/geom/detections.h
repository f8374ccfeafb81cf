// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// HOA contact state (reference 1a), with the protobuf enum values.
enum class HandState : std::int32_t {
    NoContact = 0,
    SelfContact = 1,
    AnotherPerson = 2,
    PortableObject = 3,
    StationaryObject = 4,
};

/// HOA hand side, with the protobuf enum values.
enum class HandSide : std::int32_t { Left = 0, Right = 1 };

std::string_view handStateName(HandState state) noexcept; ///< "no contact", "portable", ...
std::string_view handSideName(HandSide side) noexcept;    ///< "left", "right"

/// One hand of a frame, in the HOA's normalised coordinates: `box` in [0,1] of the 456x256
/// detector frame, `objectOffset` the normalised vector from the hand box centre to the
/// estimated centre of the touched object (clipped to [-1,1]).
struct HandDetection {
    Box box;
    float score = 0;
    HandState state = HandState::NoContact;
    Vec2 objectOffset;
    HandSide side = HandSide::Left;

    friend bool operator==(const HandDetection&, const HandDetection&) = default;
};

struct ObjectDetection {
    Box box;
    float score = 0;

    friend bool operator==(const ObjectDetection&, const ObjectDetection&) = default;
};

/// The detections of one frame (protobuf `model.detections.Detections`). `frameNumber` is the
/// 1-based EPIC frame number: entry i of a per-video HOA list is frame i + 1.
struct FrameDetections {
    std::string videoId;
    std::int32_t frameNumber = 0;
    std::vector<HandDetection> hands;
    std::vector<ObjectDetection> objects;

    friend bool operator==(const FrameDetections&, const FrameDetections&) = default;
};

} // namespace hp::core
