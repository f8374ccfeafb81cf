// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// The frame names of split "val" or "test" in a benchmark's annotated_frames.json (EPIC-ROI
/// and GAO both list them as `<split>_images`), without `extension` (".png", ".jpg") when they
/// end with it. Names become file names below data folders, so path-like names are refused.
/// Throws FileError for a missing or malformed file, InvalidArgument for another split.
std::vector<std::string> readBenchmarkSplit(const std::filesystem::path& framesJson,
                                            std::string_view split, std::string_view extension);

} // namespace hp::core
