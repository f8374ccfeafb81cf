// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/feedback.h"

#include <cstdio>
#include <string>

namespace hp::app {

/// Feedback for the headless CLI: a single progress line on stderr ("stage  45 %  1.2k
/// frames/s, ETA 2 min 05 s") redrawn in place, shown only when stderr is a terminal and not
/// --quiet; warnings and errors always print on their own line. SIGINT cancels cooperatively
/// (a second SIGINT kills the process).
class ConsoleFeedback final : public core::Feedback {
public:
    explicit ConsoleFeedback(bool quiet, std::FILE* stream = stderr);
    ~ConsoleFeedback() override;

    /// Installs the SIGINT handler for the lifetime of the process (idempotent).
    static void installInterruptHandler();
    /// Ends the progress line so the next output starts on a fresh line.
    void finishLine();

protected:
    void onProgress(const core::Progress& progress) override;
    void onMessage(core::LogLevel level, std::string_view text) override;
    bool externalCancel() const override;

private:
    std::FILE* m_stream;
    bool m_quiet;
    bool m_showProgress;
    bool m_lineOpen = false;
    core::RateMeter m_meter;
    std::string m_stage;
};

} // namespace hp::app
