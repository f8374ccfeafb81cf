// SPDX-License-Identifier: GPL-3.0-or-later
// The extension point of `handprobe eval states`: where its scores come from.
#pragma once

#include "app/cli/command.h"
#include "core/eval/statesbenchmark.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace hp::app {

/// What a scores source hands back to `eval states`, which prints it (--json or a table),
/// plots it (--plot) and stores it (--project) the same way for every source.
struct StatesEvalResult {
    core::StatesReport report;
    /// Merged into the --json output and the stored result (e.g. per-run numbers).
    nlohmann::json extra = nlohmann::json::object();
    /// Printed under the human-readable table (e.g. "mean of 5 linear-probe runs").
    std::string note;
};

/// One way for `handprobe eval states` to obtain scores: the metric-only `--scores CSV` mode
/// lives in evalcommands.cpp; the linear probe (--checkpoint/--features ...) registers itself
/// from its own file with a static StatesEvalModeRegistration. Exactly one mode must be
/// selected by the given options. `--labels`, `--split`, `--project` and `--plot` are common
/// and must not be declared again.
struct StatesEvalMode {
    std::string name;                             ///< e.g. "--scores", for messages
    std::function<void(CommandLine&)> addOptions; ///< declares the mode's own options
    std::function<bool(const Args&)> selected;    ///< the mode's options are present
    /// Computes the report; throws like any command (UsageError, core::Error).
    std::function<StatesEvalResult(const Args&, CommandContext&)> run;
};

struct StatesEvalModeRegistration {
    explicit StatesEvalModeRegistration(StatesEvalMode mode);
};

} // namespace hp::app
