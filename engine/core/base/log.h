// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <string_view>

namespace hp::core {

enum class LogLevel { Debug, Info, Warning, Error };

const char* logLevelName(LogLevel level) noexcept;

/// Receives every engine log message. The CLI installs one that prints to stderr, the GUI one
/// that forwards to its log dock. Implementations must be thread-safe.
class LogSink {
public:
    virtual ~LogSink() = default;
    virtual void write(LogLevel level, std::string_view category, std::string_view message) = 0;
};

/// Replaces the process-wide sink (nullptr restores the default stderr sink for warnings).
void setLogSink(std::shared_ptr<LogSink> sink);

/// Sends one message to the current sink. Thread-safe.
void logMessage(LogLevel level, std::string_view category, std::string_view message);

} // namespace hp::core
