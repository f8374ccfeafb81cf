// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/command.h"

#include "app/cli/consolefeedback.h"
#include "app/version.h"
#include "core/base/error.h"
#include "core/base/text.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <ostream>
#include <set>
#include <sstream>

namespace hp::app {

void CommandContext::printJson(const nlohmann::json& value) const
{
    out << value.dump(2) << "\n";
}

CommandRegistry& CommandRegistry::instance()
{
    static CommandRegistry registry;
    return registry;
}

void CommandRegistry::add(Command command)
{
    m_commands.push_back(std::move(command));
}

const Command* CommandRegistry::find(const std::vector<std::string>& words,
                                     std::size_t& consumed) const
{
    const Command* best = nullptr;
    consumed = 0;
    for (const Command& c : m_commands) {
        const std::vector<std::string> path = core::split(c.path, ' ');
        if (path.size() > words.size() || path.size() <= consumed)
            continue;
        if (std::equal(path.begin(), path.end(), words.begin())) {
            best = &c;
            consumed = path.size();
        }
    }
    return best;
}

std::vector<const Command*> CommandRegistry::under(const std::string& prefix) const
{
    std::vector<const Command*> out;
    for (const Command& c : m_commands) {
        if (prefix.empty() || c.path == prefix || core::startsWith(c.path, prefix + " "))
            out.push_back(&c);
    }
    std::sort(out.begin(), out.end(),
              [](const Command* a, const Command* b) { return a->path < b->path; });
    return out;
}

CommandRegistration::CommandRegistration(Command command)
{
    CommandRegistry::instance().add(std::move(command));
}

namespace {

std::string commandList(const std::vector<const Command*>& commands)
{
    std::size_t width = 0;
    for (const Command* c : commands)
        width = std::max(width, c->path.size());
    std::string out;
    for (const Command* c : commands)
        out += "  " + c->path + std::string(width + 3 - c->path.size(), ' ') + c->summary + "\n";
    return out;
}

} // namespace

CommandLine commandOptions(const Command& command)
{
    CommandLine line =
        command.options ? command.options() : CommandLine(command.path, command.summary);
    line.flag("quiet", "No progress line on stderr.");
    if (command.jsonOutput)
        line.flag("json", "Print machine-readable results (JSON) on stdout.");
    return line;
}

std::string topLevelHelp()
{
    std::string out = "Usage: handprobe [command [options]]\n\n"
                      "HandProbe " +
                      std::string(kVersion) +
                      ": learn how objects work by watching hands in egocentric video.\n"
                      "Without a command it opens the GUI; with one it runs headless.\n\n"
                      "Commands:\n";
    out += commandList(CommandRegistry::instance().under({}));
    out += "\nGlobal options:\n  --help       Show help (also after any command).\n"
           "  --version    Show the version and the compute runtime.\n\n"
           "Exit codes: 0 ok, 1 failure, 2 usage error, 130 cancelled.\n";
    return out;
}

int runCommandLine(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err)
{
    if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
        out << topLevelHelp();
        return 0;
    }
    std::vector<std::string> words;
    for (const std::string& a : argv) {
        if (core::startsWith(a, "-"))
            break;
        words.push_back(a);
    }
    std::size_t consumed = 0;
    const Command* command = CommandRegistry::instance().find(words, consumed);
    if (!command) {
        // A group word ("project") or a typo: list what is there.
        const std::string prefix = words.empty() ? std::string() : words[0];
        const auto group = CommandRegistry::instance().under(prefix);
        if (!prefix.empty() && !group.empty()) {
            const bool help = CommandLine::wantsHelp(argv);
            (help ? out : err) << "Usage: handprobe " << prefix << " <command> [options]\n\n"
                               << "Commands:\n"
                               << commandList(group);
            return help ? 0 : 2;
        }
        err << "handprobe: unknown command '" << (words.empty() ? argv[0] : words[0])
            << "'\nTry 'handprobe --help'.\n";
        return 2;
    }
    const std::vector<std::string> rest(argv.begin() + std::ptrdiff_t(consumed), argv.end());
    const CommandLine line = commandOptions(*command);
    if (CommandLine::wantsHelp(rest)) {
        out << line.help();
        return 0;
    }
    try {
        const Args args = line.parse(rest);
        const bool quiet = args.has("quiet") || std::getenv("HP_QUIET") != nullptr;
        ConsoleFeedback::installInterruptHandler();
        ConsoleFeedback feedback(quiet);
        CommandContext context{out, err, feedback, args.has("json"), quiet};
        const int code = command->run(args, context);
        feedback.finishLine();
        return code;
    } catch (const UsageError& e) {
        err << "handprobe " << command->path << ": " << e.what() << "\nTry 'handprobe "
            << command->path << " --help'.\n";
        return 2;
    } catch (const core::CanceledError&) {
        err << "handprobe " << command->path << ": cancelled\n";
        return 130;
    } catch (const std::exception& e) {
        std::string what = e.what();
        std::replace(what.begin(), what.end(), '\n', ' ');
        err << "handprobe " << command->path << ": error: " << what << "\n";
        return 1;
    }
}

core::Shard shardOption(const Args& args)
{
    try {
        return core::parseShard(args.value("shard"));
    } catch (const core::InvalidArgument& e) {
        throw UsageError(e.what());
    }
}

nlohmann::json runSubcommand(const std::vector<std::string>& argv, CommandContext& ctx)
{
    std::vector<std::string> words;
    for (const std::string& a : argv) {
        if (core::startsWith(a, "-"))
            break;
        words.push_back(a);
    }
    std::size_t consumed = 0;
    const Command* command = CommandRegistry::instance().find(words, consumed);
    const std::string line = "handprobe " + core::join(argv, " ");
    if (!command || !command->jsonOutput)
        throw core::Error(line + ": not a command with --json output");
    std::vector<std::string> rest(argv.begin() + std::ptrdiff_t(consumed), argv.end());
    rest.push_back("--json");
    const Args args = commandOptions(*command).parse(rest);
    std::ostringstream out;
    std::ostringstream err;
    CommandContext sub{out, err, ctx.feedback, true, ctx.quiet};
    const int code = command->run(args, sub);
    if (code != 0) {
        std::string why = err.str();
        why = why.substr(0, why.find('\n'));
        throw core::Error(line + ": " + (why.empty() ? "failed" : why));
    }
    return nlohmann::json::parse(out.str());
}

} // namespace hp::app
