// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// Concatenates anything streamable into one string: str("frame ", 12, " of ", n).
template <typename... Args>
std::string str(const Args&... args)
{
    std::ostringstream out;
    (out << ... << args);
    return out.str();
}

std::vector<std::string> split(std::string_view text, char separator);
std::string_view trim(std::string_view text) noexcept;
std::string join(const std::vector<std::string>& parts, std::string_view separator);
std::string toLower(std::string_view text);
bool startsWith(std::string_view text, std::string_view prefix) noexcept;
bool endsWith(std::string_view text, std::string_view suffix) noexcept;

/// Strict number parsing: the whole (trimmed) text must be a number. Throws InvalidArgument
/// naming `what` otherwise.
std::int64_t parseInt(std::string_view text, std::string_view what);
double parseDouble(std::string_view text, std::string_view what);

/// Escapes a string for a one-line message (control characters shown as \xNN), at most
/// `maxLength` characters.
std::string printable(std::string_view text, std::size_t maxLength = 80);

/// Human-readable byte counts ("3.2 MiB") and durations ("1 h 02 min", "12.3 s").
std::string formatBytes(double bytes);
std::string formatDuration(double seconds);

} // namespace hp::core
