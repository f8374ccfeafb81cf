// SPDX-License-Identifier: GPL-3.0-or-later
// Frame selections on the command line, shared by `infer` and `export heatmaps`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hp::app {

/// "12,40-60,100-200:10" -> sorted unique 0-based frame indices (a range "A-B" is inclusive;
/// ":S" takes every S-th). Throws core::InvalidArgument("--frames", ...) for a malformed part
/// or a range of more than a million frames.
std::vector<std::int64_t> parseFrameList(const std::string& text);

} // namespace hp::app
