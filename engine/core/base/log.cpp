// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/log.h"

#include <cstdio>
#include <mutex>

namespace hp::core {
namespace {

class StderrSink final : public LogSink {
public:
    void write(LogLevel level, std::string_view category, std::string_view message) override
    {
        if (level < LogLevel::Warning)
            return;
        std::fprintf(stderr, "%s: %.*s\n", logLevelName(level), int(message.size()),
                     message.data());
    }
};

std::mutex g_sinkMutex;
std::shared_ptr<LogSink> g_sink = std::make_shared<StderrSink>();

} // namespace

const char* logLevelName(LogLevel level) noexcept
{
    switch (level) {
    case LogLevel::Debug:
        return "debug";
    case LogLevel::Info:
        return "info";
    case LogLevel::Warning:
        return "warning";
    case LogLevel::Error:
        return "error";
    }
    return "?";
}

void setLogSink(std::shared_ptr<LogSink> sink)
{
    std::lock_guard lock(g_sinkMutex);
    g_sink = sink ? std::move(sink) : std::make_shared<StderrSink>();
}

void logMessage(LogLevel level, std::string_view category, std::string_view message)
{
    std::shared_ptr<LogSink> sink;
    {
        std::lock_guard lock(g_sinkMutex);
        sink = g_sink;
    }
    sink->write(level, category, message);
}

} // namespace hp::core
