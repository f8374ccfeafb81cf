// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace hp::core {

/// `value` serialised exactly as Python's `json.dumps(value)` with its defaults does
/// (separators ", " and ": ", keys in insertion order, ensure_ascii: non-ASCII as \uXXXX with
/// surrogate pairs, floats as Python's repr: "1.0", "1e-05", "Infinity", "NaN"), which is how
/// the released epic-states.json was written, so an export can be byte-identical to it.
/// Throws InvalidArgument for a string that is not valid UTF-8. Thread-safe.
std::string pythonJsonDumps(const nlohmann::ordered_json& value);

} // namespace hp::core
