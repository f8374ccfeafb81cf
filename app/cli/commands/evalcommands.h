// SPDX-License-Identifier: GPL-3.0-or-later
// The extension point of `handprobe eval states`: where its scores come from.
#pragma once

#include "app/cli/command.h"
#include "core/eval/statesbenchmark.h"

#include <nlohmann/json.hpp>

#include <filesystem>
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
    /// Position in messages and help, lowest first. Static initialisation runs in link order,
    /// which no one controls, so registration order must not decide it.
    int order = 0;
    std::string name;                             ///< e.g. "--scores", for messages
    std::function<void(CommandLine&)> addOptions; ///< declares the mode's own options
    std::function<bool(const Args&)> selected;    ///< the mode's options are present
    /// Computes the report; throws like any command (UsageError, core::Error).
    std::function<StatesEvalResult(const Args&, CommandContext&)> run;
};

struct StatesEvalModeRegistration {
    explicit StatesEvalModeRegistration(StatesEvalMode mode);
};

/// One part of a sharded evaluation (`eval roi --shard K/N --partial FILE`), as
/// `merge-shards` read it (its manifest checks done: same N, every K once).
struct EvalPart {
    std::filesystem::path file;
    nlohmann::json content;
};

/// `merge-shards --kind eval`: combines the parts into the exact metric of the unsharded run
/// and prints, plots and stores it as `eval roi` does (--json, --curves, --plot, --project of
/// `args`, declared by addEvalMergeOptions()). Throws core::FileError naming the part for
/// parts of other inputs or benchmarks, overlapping parts (a frame twice) and malformed
/// content; core::Error listing the split's frames that no part holds.
void mergeEvalParts(const std::vector<EvalPart>& parts, const Args& args, CommandContext& ctx);

/// Declares --curves and --plot, which mergeEvalParts() reads besides --json and --project.
void addEvalMergeOptions(CommandLine& line);

} // namespace hp::app
