// SPDX-License-Identifier: GPL-3.0-or-later
// The videos a batch command works on: `--video ID` (repeatable, all when absent) and
// `--shard K/N`, the same for `mine` and every `export`.
#pragma once

#include "core/base/shard.h"
#include "db/videorepository.h"

#include <string>
#include <vector>

namespace hp::db {
class Project;
}

namespace hp::app {

/// The videos of `project` named by `codes` (every video when empty) that belong to `shard`,
/// in the project's order, each once. Throws core::InvalidArgument("--video", ...) naming the
/// first code that is not in the project. Reads the videos table; one thread per Project.
std::vector<db::VideoRecord>
selectVideos(db::Project& project, const std::vector<std::string>& codes, const core::Shard& shard);

} // namespace hp::app
