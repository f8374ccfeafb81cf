// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/consolefeedback.h"

#include <atomic>
#include <csignal>
#include <unistd.h>

namespace hp::app {
namespace {

std::atomic<int> g_interrupts{0};

extern "C" void onInterrupt(int)
{
    if (g_interrupts.fetch_add(1) >= 1) {
        std::signal(SIGINT, SIG_DFL);
        std::raise(SIGINT);
    }
}

} // namespace

ConsoleFeedback::ConsoleFeedback(bool quiet, std::FILE* stream)
    : m_stream(stream)
    , m_quiet(quiet)
    , m_showProgress(!quiet && ::isatty(::fileno(stream)) == 1)
{
}

ConsoleFeedback::~ConsoleFeedback()
{
    finishLine();
}

void ConsoleFeedback::installInterruptHandler()
{
    static const bool installed = [] {
        std::signal(SIGINT, onInterrupt);
        return true;
    }();
    (void)installed;
}

bool ConsoleFeedback::externalCancel() const
{
    return g_interrupts.load() > 0;
}

void ConsoleFeedback::finishLine()
{
    if (m_lineOpen) {
        std::fputc('\n', m_stream);
        std::fflush(m_stream);
        m_lineOpen = false;
    }
}

void ConsoleFeedback::onProgress(const core::Progress& progress)
{
    if (!m_showProgress)
        return;
    if (progress.stage != m_stage) {
        finishLine();
        m_stage = progress.stage;
    }
    m_meter.update(progress.done, progress.total);
    const std::string rate = m_meter.describe(progress.unit);
    std::fprintf(m_stream, "\r\033[K%s  %3.0f %%%s%s", progress.stage.c_str(),
                 progress.fraction() * 100.0, rate.empty() ? "" : "  ", rate.c_str());
    std::fflush(m_stream);
    m_lineOpen = true;
}

void ConsoleFeedback::onMessage(core::LogLevel level, std::string_view text)
{
    if (level == core::LogLevel::Debug)
        return;
    if (level == core::LogLevel::Info && m_quiet)
        return;
    finishLine();
    const char* prefix = level == core::LogLevel::Info ? "" : core::logLevelName(level);
    std::fprintf(m_stream, "%s%s%.*s\n", prefix, *prefix ? ": " : "", int(text.size()),
                 text.data());
    std::fflush(m_stream);
}

} // namespace hp::app
