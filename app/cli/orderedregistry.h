// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

namespace hp::app {

/// Adds `entry` to a list that static registration objects fill (demo stages, `eval states`
/// modes), keeping it sorted by the entries' `order` whatever order the linker runs the
/// registrations in; equal orders keep their registration order.
template <typename Entry>
void insertByOrder(std::vector<Entry>& entries, Entry entry)
{
    const auto after = std::upper_bound(entries.begin(), entries.end(), entry.order,
                                        [](int order, const Entry& e) { return order < e.order; });
    entries.insert(after, std::move(entry));
}

} // namespace hp::app
