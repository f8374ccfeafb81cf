// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hp::app {

/// A command line the user got wrong (unknown option, missing value): exit code 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The parsed arguments of one command.
class Args {
public:
    bool has(const std::string& name) const;
    /// The last value of option `name`, or its default ("" when none).
    std::string value(const std::string& name) const;
    std::vector<std::string> values(const std::string& name) const;
    /// Typed accessors: throw UsageError naming the option when the text is not a number.
    long long intValue(const std::string& name) const;
    double doubleValue(const std::string& name) const;
    std::optional<std::string> optional(const std::string& name) const;
    const std::vector<std::string>& positionals() const noexcept { return m_positionals; }

private:
    friend class CommandLine;
    std::map<std::string, std::vector<std::string>> m_values;
    std::map<std::string, std::string> m_defaults;
    std::vector<std::string> m_positionals;
};

/// The options of one command: declares them, parses argv, and writes --help.
/// Options are GNU style: `--name value`, `--name=value`, flags without values; a one-letter
/// option may also be spelled `-x` (`neighbours -k 10`).
class CommandLine {
public:
    CommandLine(std::string command, std::string summary);

    CommandLine& flag(const std::string& name, const std::string& help);
    CommandLine& option(const std::string& name, const std::string& valueName,
                        const std::string& help, const std::string& defaultValue = {});
    CommandLine& required(const std::string& name, const std::string& valueName,
                          const std::string& help);
    /// An option whose value may be left out: `--name` alone means `implicitValue`, a value is
    /// `--name=V` or the next argument when that does not start with '-'.
    CommandLine& optionalValue(const std::string& name, const std::string& valueName,
                               const std::string& help, const std::string& implicitValue);
    /// An option that may be given several times (`--video A --video B`).
    CommandLine& repeated(const std::string& name, const std::string& valueName,
                          const std::string& help);
    /// Positional arguments: `min`..`max` of them (max < 0: unbounded).
    CommandLine& positionals(const std::string& valueName, const std::string& help, int min,
                             int max);
    /// Free text shown at the end of --help (examples, notes).
    CommandLine& epilog(const std::string& text);

    /// Parses; throws UsageError. `--help` is handled by the caller via wantsHelp().
    Args parse(const std::vector<std::string>& argv) const;
    static bool wantsHelp(const std::vector<std::string>& argv);
    std::string help() const;
    /// The option names ("--project", ...), for shell completion.
    std::vector<std::string> optionNames() const;
    const std::string& command() const noexcept { return m_command; }
    const std::string& summary() const noexcept { return m_summary; }

private:
    struct Option {
        std::string name;
        std::string valueName; // empty for flags
        std::string help;
        std::string defaultValue;
        bool required = false;
        bool repeatable = false;
        std::string implicitValue; // non-empty: the value may be left out
    };
    const Option* find(const std::string& name) const;

    std::string m_command;
    std::string m_summary;
    std::vector<Option> m_options;
    std::string m_positionalName;
    std::string m_positionalHelp;
    int m_minPositionals = 0;
    int m_maxPositionals = 0;
    std::string m_epilog;
};

} // namespace hp::app
