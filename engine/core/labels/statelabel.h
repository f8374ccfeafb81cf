// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// The label an annotator gives a crop that fits no state (reference §4.1: such crops were
/// dropped before the release, so exports leave them out).
inline constexpr std::string_view kAmbiguousState = "ambiguous";

/// The EPIC-STATES opposite of `state` (open-close, inhand-outofhand, raw-cooked, whole-cut,
/// peeled-unpeeled, reference §4.1 `dic_opp`); empty for any other name. Thread-safe.
std::string_view oppositeStateName(std::string_view state) noexcept;

/// The state names of a label text ("close,inhand"), trimmed, empty parts and repeats dropped,
/// in their order of first appearance (the released CSV repeats a state in 4 rows and keeps
/// no order, so a label is a set).
std::vector<std::string> parseStateList(std::string_view text);

/// "close,inhand": the names joined with commas, as the CSV stores them.
std::string formatStateList(std::span<const std::string> states);

/// True when `text` and `other` name the same set of states.
bool sameStateSet(std::string_view text, std::string_view other);

/// The label after the annotator presses the key of `state` on a crop labelled `current`,
/// with the rules the labelling UI enforces (docs/annotation.md):
///  - a state already in the label is removed (the key toggles);
///  - adding a state removes its opposite (a crop cannot be open and close) and `ambiguous`;
///  - adding `ambiguous` removes every other state.
/// `order` is the category's schema order; the result lists states in that order (states not
/// in it keep their relative order after the others), so a label typed in any key order is
/// stored the same way. Pure; thread-safe.
std::vector<std::string> toggleState(std::span<const std::string> current, std::string_view state,
                                     std::span<const std::string> order);

/// `states` as if their keys were pressed in that order on an unlabelled crop (so of two
/// opposites the later wins, and ambiguous stays only when nothing follows it), in `order`.
/// For labels set by value (scripts, imports into the editor).
std::vector<std::string> normalizeStates(std::span<const std::string> states,
                                         std::span<const std::string> order);

} // namespace hp::core
