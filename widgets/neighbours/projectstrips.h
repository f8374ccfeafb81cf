// SPDX-License-Identifier: GPL-3.0-or-later
// A project's track strips as the ML engine's TrackStrip list: the db -> ml bridge that the
// headless commands (`train states`, `embed`) and the GUI's embed job share (Qt-free; it lives
// here because widgets is the lowest layer that sees both the db and the engine).
#pragma once

#include "ml/states/strips.h"

#include <vector>

namespace hp::db {
class Project;
}

namespace hp::ui {

/// Every object-track segment of `project` that has an object strip, with its strip files
/// (resolved inside the project's data folder), video, participant and per-sample object and
/// hand boxes; sorted by segment name. Throws db::Error, and core::FileError for a strip path
/// that leaves the data folder. Uses the project's connection: call from its thread.
std::vector<ml::TrackStrip> projectStrips(db::Project& project);

} // namespace hp::ui
