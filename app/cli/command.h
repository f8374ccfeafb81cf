// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "app/cli/commandline.h"
#include "core/base/shard.h"

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace hp::app {

class ConsoleFeedback;

/// What a running command gets besides its arguments.
struct CommandContext {
    std::ostream& out;         ///< results (human text or --json)
    std::ostream& err;         ///< warnings and the final error line
    ConsoleFeedback& feedback; ///< progress line, SIGINT cancellation
    bool json = false;         ///< --json given: print machine-readable results on `out`
    bool quiet = false;        ///< --quiet given: no progress line

    /// Prints `value` as indented JSON followed by a newline.
    void printJson(const nlohmann::json& value) const;
};

/// One headless command ("project info", "eval roi"). `run` returns the exit code (0 ok, 1
/// failure); it may throw UsageError (exit 2), core::CanceledError (130) or any other
/// std::exception (1, one line on stderr).
struct Command {
    std::string path;    ///< words after `handprobe`, e.g. "import detections"
    std::string summary; ///< one line for the command list
    std::function<CommandLine()> options;
    std::function<int(const Args&, CommandContext&)> run;
    bool jsonOutput = false; ///< adds --json
};

/// Every command, registered by static CommandRegistration objects in app/cli/commands/.
class CommandRegistry {
public:
    static CommandRegistry& instance();

    void add(Command command);
    /// The command whose path is the longest prefix of `words`; `consumed` gets its length.
    const Command* find(const std::vector<std::string>& words, std::size_t& consumed) const;
    /// Commands whose path starts with `prefix` (all when empty), sorted by path.
    std::vector<const Command*> under(const std::string& prefix) const;

private:
    std::vector<Command> m_commands;
};

struct CommandRegistration {
    explicit CommandRegistration(Command command);
};

/// Runs `handprobe <argv...>` headless and returns the process exit code.
int runCommandLine(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);

/// Runs another command in this process with `--json` and returns its parsed JSON result, so
/// pipelines (the demo, batch scripts) reuse commands instead of copying them. Progress and
/// cancellation go through `ctx.feedback`. Throws core::Error with the command's stderr when
/// it exits non-zero.
nlohmann::json runSubcommand(const std::vector<std::string>& argv, CommandContext& ctx);

/// The `--shard K/N` option of a batch command; a malformed value is a UsageError (exit 2).
core::Shard shardOption(const Args& args);

/// The top-level help text (`handprobe --help`).
std::string topLevelHelp();

/// The full option set of a command as the parser sees it (its own options plus --quiet and,
/// when it prints results, --json).
CommandLine commandOptions(const Command& command);

} // namespace hp::app
