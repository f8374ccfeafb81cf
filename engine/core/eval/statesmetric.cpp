// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eval/statesmetric.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/eval/averageprecision.h"

#include <vector>

namespace hp::core {
namespace {

constexpr std::array<std::string_view, kObjectStateCount> kNames = {
    "close", "cooked", "cut", "inhand", "open", "outofhand", "peeled", "raw", "unpeeled", "whole"};

} // namespace

std::string_view stateName(ObjectState state) noexcept
{
    return kNames[std::size_t(state)];
}

std::optional<ObjectState> parseStateName(std::string_view name) noexcept
{
    for (std::size_t k = 0; k < kNames.size(); ++k)
        if (kNames[k] == name)
            return ObjectState(k);
    return std::nullopt;
}

ObjectState oppositeState(ObjectState state) noexcept
{
    switch (state) {
    case ObjectState::Open:
        return ObjectState::Close;
    case ObjectState::Close:
        return ObjectState::Open;
    case ObjectState::Inhand:
        return ObjectState::Outofhand;
    case ObjectState::Outofhand:
        return ObjectState::Inhand;
    case ObjectState::Peeled:
        return ObjectState::Unpeeled;
    case ObjectState::Unpeeled:
        return ObjectState::Peeled;
    case ObjectState::Whole:
        return ObjectState::Cut;
    case ObjectState::Cut:
        return ObjectState::Whole;
    case ObjectState::Cooked:
        return ObjectState::Raw;
    case ObjectState::Raw:
        return ObjectState::Cooked;
    }
    return state;
}

StatesApResult statesAveragePrecision(std::span<const StateSet> labels,
                                      std::span<const double> scores)
{
    if (scores.size() != labels.size() * kObjectStateCount)
        throw InvalidArgument("scores", str(scores.size(), " values for ", labels.size(),
                                            " samples, expected ", kObjectStateCount, " each"));
    StatesApResult result;
    double sum = 0;
    int used = 0;
    std::vector<double> classScores;
    std::vector<std::uint8_t> classLabels;
    for (std::size_t k = 0; k < kObjectStateCount; ++k) {
        const StateSet self = stateBit(ObjectState(k));
        const StateSet opposite = stateBit(oppositeState(ObjectState(k)));
        classScores.clear();
        classLabels.clear();
        for (std::size_t i = 0; i < labels.size(); ++i) {
            const bool positive = (labels[i] & self) != 0;
            if (!positive && (labels[i] & opposite) == 0)
                continue;
            classScores.push_back(scores[i * kObjectStateCount + k]);
            classLabels.push_back(positive ? 1 : 0);
        }
        StateAp& s = result.states[k];
        for (std::uint8_t l : classLabels)
            (l ? s.positives : s.negatives) += 1;
        if (s.positives == 0 || s.negatives == 0)
            continue;
        s.ap = averagePrecision(classScores, classLabels);
        sum += *s.ap;
        ++used;
    }
    if (used > 0)
        result.mAP = sum / used;
    return result;
}

} // namespace hp::core
