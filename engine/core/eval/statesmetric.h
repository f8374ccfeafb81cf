// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace hp::core {

/// The ten EPIC-STATES classes, in the reference's sorted order (class index 0..9).
enum class ObjectState : std::uint8_t {
    Close,
    Cooked,
    Cut,
    Inhand,
    Open,
    Outofhand,
    Peeled,
    Raw,
    Unpeeled,
    Whole,
};
constexpr std::size_t kObjectStateCount = 10;

/// A set of states (bit k = class k), the multi-hot label of one sample.
using StateSet = std::uint16_t;

constexpr StateSet stateBit(ObjectState s) noexcept
{
    return StateSet(1u << unsigned(s));
}

/// "close", "cooked", ... as in the annotation CSV.
std::string_view stateName(ObjectState state) noexcept;
/// The state of a CSV name (exact, lower case); nullopt for anything else.
std::optional<ObjectState> parseStateName(std::string_view name) noexcept;
/// The reference's opposites (dic_opp): open-close, inhand-outofhand, peeled-unpeeled,
/// whole-cut, cooked-raw.
ObjectState oppositeState(ObjectState state) noexcept;

/// AP of one class with the samples it was computed on.
struct StateAp {
    std::optional<double> ap; ///< nullopt: skipped (no positive or no opposite-state negative)
    std::int64_t positives = 0;
    std::int64_t negatives = 0;
};

struct StatesApResult {
    std::array<StateAp, kObjectStateCount> states;
    /// Unweighted mean over the classes that were not skipped; nullopt when all were.
    std::optional<double> mAP;
};

/// EPIC-STATES metric (reference.md §4.3, APMeterCustom.value(use_opposite=True)): for each
/// class k, positives are the samples labelled k and negatives the samples not labelled k that
/// carry opposite(k) (so only objects to which the state applies count, and a sample labelled
/// with both counts as a positive); AP_k is sklearn's step average precision of score k over
/// those samples; a class without positives or negatives is skipped; mAP is the unweighted mean
/// of the rest.
///
/// `labels[i]` is sample i's state set; `scores` is row-major N x 10 (sample i, class k at
/// i*10 + k), e.g. the linear probe's sigmoid outputs. Throws InvalidArgument when the sizes
/// disagree or a used score is NaN. Thread-safe.
StatesApResult statesAveragePrecision(std::span<const StateSet> labels,
                                      std::span<const double> scores);

} // namespace hp::core
