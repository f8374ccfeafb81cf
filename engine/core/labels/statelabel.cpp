// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/labels/statelabel.h"

#include "core/base/text.h"
#include "core/eval/statesmetric.h"

#include <algorithm>
#include <set>

namespace hp::core {
namespace {

bool contains(std::span<const std::string> list, std::string_view name)
{
    return std::find(list.begin(), list.end(), name) != list.end();
}

/// `states` sorted by their position in `order`; unknown names after, in their own order.
std::vector<std::string> inOrder(std::vector<std::string> states,
                                 std::span<const std::string> order)
{
    const auto rank = [&](const std::string& s) {
        const auto it = std::find(order.begin(), order.end(), s);
        return std::size_t(it - order.begin());
    };
    std::stable_sort(states.begin(), states.end(),
                     [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    return states;
}

} // namespace

std::string_view oppositeStateName(std::string_view state) noexcept
{
    const auto parsed = parseStateName(state);
    return parsed ? stateName(oppositeState(*parsed)) : std::string_view();
}

std::vector<std::string> parseStateList(std::string_view text)
{
    std::vector<std::string> out;
    for (const std::string& part : split(text, ',')) {
        const std::string name(trim(part));
        if (!name.empty() && !contains(out, name))
            out.push_back(name);
    }
    return out;
}

std::string formatStateList(std::span<const std::string> states)
{
    return join(std::vector<std::string>(states.begin(), states.end()), ",");
}

bool sameStateSet(std::string_view text, std::string_view other)
{
    const auto a = parseStateList(text), b = parseStateList(other);
    return std::set<std::string>(a.begin(), a.end()) == std::set<std::string>(b.begin(), b.end());
}

std::vector<std::string> toggleState(std::span<const std::string> current, std::string_view state,
                                     std::span<const std::string> order)
{
    std::vector<std::string> out(current.begin(), current.end());
    if (contains(out, state)) {
        out.erase(std::remove(out.begin(), out.end(), state), out.end());
        return inOrder(std::move(out), order);
    }
    if (state == kAmbiguousState)
        return {std::string(state)};
    const std::string_view opposite = oppositeStateName(state);
    std::erase_if(out, [&](const std::string& s) {
        return s == kAmbiguousState || (!opposite.empty() && s == opposite);
    });
    out.emplace_back(state);
    return inOrder(std::move(out), order);
}

std::vector<std::string> normalizeStates(std::span<const std::string> states,
                                         std::span<const std::string> order)
{
    std::vector<std::string> out;
    for (const std::string& s : states)
        if (!contains(out, s))
            out = toggleState(out, s, order);
    return out;
}

} // namespace hp::core
