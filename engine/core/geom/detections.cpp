// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geom/detections.h"

namespace hp::core {

std::string_view handStateName(HandState state) noexcept
{
    switch (state) {
    case HandState::NoContact:
        return "no contact";
    case HandState::SelfContact:
        return "self";
    case HandState::AnotherPerson:
        return "other person";
    case HandState::PortableObject:
        return "portable";
    case HandState::StationaryObject:
        return "stationary";
    }
    return "unknown";
}

std::string_view handSideName(HandSide side) noexcept
{
    return side == HandSide::Left ? "left" : "right";
}

} // namespace hp::core
