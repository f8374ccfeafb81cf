// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/commandline.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace hp::app {

bool Args::has(const std::string& name) const
{
    return m_values.count(name) > 0;
}

std::string Args::value(const std::string& name) const
{
    if (auto it = m_values.find(name); it != m_values.end() && !it->second.empty())
        return it->second.back();
    if (auto it = m_defaults.find(name); it != m_defaults.end())
        return it->second;
    return {};
}

std::vector<std::string> Args::values(const std::string& name) const
{
    if (auto it = m_values.find(name); it != m_values.end())
        return it->second;
    return {};
}

std::optional<std::string> Args::optional(const std::string& name) const
{
    if (!has(name))
        return std::nullopt;
    return value(name);
}

long long Args::intValue(const std::string& name) const
{
    try {
        return core::parseInt(value(name), "--" + name);
    } catch (const core::InvalidArgument& e) {
        throw UsageError(e.what());
    }
}

double Args::doubleValue(const std::string& name) const
{
    try {
        return core::parseDouble(value(name), "--" + name);
    } catch (const core::InvalidArgument& e) {
        throw UsageError(e.what());
    }
}

CommandLine::CommandLine(std::string command, std::string summary)
    : m_command(std::move(command))
    , m_summary(std::move(summary))
{
}

CommandLine& CommandLine::flag(const std::string& name, const std::string& help)
{
    m_options.push_back({name, {}, help, {}, false, false, {}});
    return *this;
}

CommandLine& CommandLine::option(const std::string& name, const std::string& valueName,
                                 const std::string& help, const std::string& defaultValue)
{
    m_options.push_back({name, valueName, help, defaultValue, false, false, {}});
    return *this;
}

CommandLine& CommandLine::required(const std::string& name, const std::string& valueName,
                                   const std::string& help)
{
    m_options.push_back({name, valueName, help, {}, true, false, {}});
    return *this;
}

CommandLine& CommandLine::optionalValue(const std::string& name, const std::string& valueName,
                                        const std::string& help, const std::string& implicitValue)
{
    m_options.push_back({name, valueName, help, {}, false, false, implicitValue});
    return *this;
}

CommandLine& CommandLine::repeated(const std::string& name, const std::string& valueName,
                                   const std::string& help)
{
    m_options.push_back({name, valueName, help, {}, false, true, {}});
    return *this;
}

CommandLine& CommandLine::positionals(const std::string& valueName, const std::string& help,
                                      int min, int max)
{
    m_positionalName = valueName;
    m_positionalHelp = help;
    m_minPositionals = min;
    m_maxPositionals = max;
    return *this;
}

CommandLine& CommandLine::epilog(const std::string& text)
{
    m_epilog = text;
    return *this;
}

const CommandLine::Option* CommandLine::find(const std::string& name) const
{
    for (const Option& o : m_options) {
        if (o.name == name)
            return &o;
    }
    return nullptr;
}

bool CommandLine::wantsHelp(const std::vector<std::string>& argv)
{
    for (const std::string& a : argv) {
        if (a == "--")
            return false;
        if (a == "--help" || a == "-h")
            return true;
    }
    return false;
}

Args CommandLine::parse(const std::vector<std::string>& argv) const
{
    Args args;
    for (const Option& o : m_options) {
        if (!o.defaultValue.empty())
            args.m_defaults[o.name] = o.defaultValue;
    }
    bool onlyPositionals = false;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (onlyPositionals || a.size() < 2 || a[0] != '-' ||
            (a[1] != '-' && a != "-" && !std::isalpha(a[1]))) {
            args.m_positionals.push_back(a);
            continue;
        }
        if (a == "--") {
            onlyPositionals = true;
            continue;
        }
        // A one-letter option may also be spelled -x (neighbours -k 10).
        const bool shortForm = a[1] != '-' && a.size() == 2 && find(a.substr(1));
        if (a[1] != '-' && !shortForm)
            throw UsageError("unknown option '" + a + "' (options are spelled --name)");
        std::string name = a.substr(shortForm ? 1 : 2);
        std::optional<std::string> inlineValue;
        if (const auto eq = name.find('='); eq != std::string::npos) {
            inlineValue = name.substr(eq + 1);
            name = name.substr(0, eq);
        }
        const Option* o = find(name);
        if (!o)
            throw UsageError("unknown option '--" + name + "'");
        auto& slot = args.m_values[name];
        if (!slot.empty() && !o->repeatable && o->valueName.empty())
            continue; // a repeated flag is harmless
        if (o->valueName.empty()) {
            if (inlineValue)
                throw UsageError("option '--" + name + "' takes no value");
            slot.emplace_back();
            continue;
        }
        if (inlineValue) {
            slot.push_back(*inlineValue);
        } else if (!o->implicitValue.empty() &&
                   (i + 1 >= argv.size() || argv[i + 1].starts_with('-'))) {
            slot.push_back(o->implicitValue);
        } else {
            if (i + 1 >= argv.size())
                throw UsageError("option '--" + name + "' needs a value (" + o->valueName + ")");
            slot.push_back(argv[++i]);
        }
    }
    for (const Option& o : m_options) {
        if (o.required && !args.has(o.name))
            throw UsageError("missing required option '--" + o.name + " " + o.valueName + "'");
    }
    const int n = int(args.m_positionals.size());
    if (n < m_minPositionals)
        throw UsageError(m_positionalName.empty() ? std::string("missing arguments")
                                                  : "missing " + m_positionalName);
    if (m_maxPositionals >= 0 && n > m_maxPositionals)
        throw UsageError("unexpected argument '" +
                         args.m_positionals[std::size_t(m_maxPositionals)] + "'");
    return args;
}

namespace {

/// Word-wraps `text` to `width` columns, indenting every line by `indent` spaces.
std::string wrap(const std::string& text, std::size_t indent, std::size_t width = 80)
{
    std::string out;
    std::size_t column = 0;
    std::istringstream words(text);
    std::string word;
    while (words >> word) {
        if (column > indent && column + 1 + word.size() > width) {
            out += "\n";
            column = 0;
        }
        if (column == 0) {
            out += std::string(indent, ' ');
            column = indent;
        } else {
            out += ' ';
            ++column;
        }
        out += word;
        column += word.size();
    }
    return out;
}

} // namespace

std::vector<std::string> CommandLine::optionNames() const
{
    std::vector<std::string> names;
    for (const Option& o : m_options)
        names.push_back("--" + o.name);
    names.push_back("--help");
    return names;
}

std::string CommandLine::help() const
{
    std::ostringstream out;
    out << "Usage: handprobe " << m_command;
    for (const Option& o : m_options) {
        if (o.required)
            out << " --" << o.name << " " << o.valueName;
    }
    if (std::any_of(m_options.begin(), m_options.end(),
                    [](const Option& o) { return !o.required; }))
        out << " [options]";
    if (!m_positionalName.empty())
        out << (m_minPositionals > 0 ? " " : " [") << m_positionalName
            << (m_maxPositionals < 0 || m_maxPositionals > 1 ? "..." : "")
            << (m_minPositionals > 0 ? "" : "]");
    out << "\n\n" << wrap(m_summary, 0) << "\n";
    if (!m_positionalName.empty())
        out << "\nArguments:\n  " << m_positionalName << "\n" << wrap(m_positionalHelp, 6) << "\n";
    out << "\nOptions:\n";
    std::vector<Option> shown = m_options;
    shown.push_back({"help", {}, "Show this help and exit.", {}, false, false, {}});
    for (const Option& o : shown) {
        out << "  --" << o.name;
        if (!o.implicitValue.empty())
            out << " [" << o.valueName << "]";
        else if (!o.valueName.empty())
            out << " " << o.valueName;
        std::string text = o.help;
        if (!o.implicitValue.empty())
            text += " (" + o.valueName + " defaults to " + o.implicitValue + ")";
        if (!o.defaultValue.empty())
            text += " (default: " + o.defaultValue + ")";
        if (o.required)
            text += " (required)";
        if (o.repeatable)
            text += " (may be repeated)";
        out << "\n" << wrap(text, 6) << "\n";
    }
    if (!m_epilog.empty())
        out << "\n" << m_epilog << "\n";
    return out.str();
}

} // namespace hp::app
