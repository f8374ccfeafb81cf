// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/feedback.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <cstdio>

namespace hp::core {

double Progress::fraction() const noexcept
{
    if (total <= 0)
        return 0.0;
    return std::clamp(done / total, 0.0, 1.0);
}

void Feedback::setStage(std::string_view stage)
{
    if (stage == m_progress.stage)
        return;
    m_progress.stage = std::string(stage);
    m_progress.done = 0;
    m_progress.total = 0;
    m_progress.unit.clear();
    emitProgress(true);
}

void Feedback::setProgress(double done, double total, std::string_view unit)
{
    m_progress.done = done;
    m_progress.total = total;
    if (m_progress.unit != unit)
        m_progress.unit = std::string(unit);
    emitProgress(total > 0 && done >= total);
}

void Feedback::message(LogLevel level, std::string_view text)
{
    onMessage(level, text);
}

bool Feedback::isCanceled() const noexcept
{
    return m_canceled.load(std::memory_order_relaxed) || externalCancel();
}

void Feedback::throwIfCanceled() const
{
    if (isCanceled())
        throw CanceledError();
}

void Feedback::onMessage(LogLevel level, std::string_view text)
{
    logMessage(level, "engine", text);
}

void Feedback::emitProgress(bool force)
{
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - m_lastEmit < std::chrono::milliseconds(100))
        return;
    m_lastEmit = now;
    onProgress(m_progress);
}

void RateMeter::update(double done, double total)
{
    const Clock::time_point now = Clock::now();
    m_total = total;
    if (m_lastDone < 0 || done < m_lastDone) {
        m_lastDone = done;
        m_lastTime = now;
        m_rate = 0;
        return;
    }
    const double dt = std::chrono::duration<double>(now - m_lastTime).count();
    if (dt < 0.2)
        return;
    const double instant = (done - m_lastDone) / dt;
    // Exponential smoothing: steady numbers on screen without hiding real slow-downs.
    m_rate = m_rate > 0 ? 0.7 * m_rate + 0.3 * instant : instant;
    m_lastDone = done;
    m_lastTime = now;
}

double RateMeter::etaSeconds() const noexcept
{
    if (m_rate <= 0 || m_total <= 0)
        return -1;
    return std::max(0.0, (m_total - m_lastDone) / m_rate);
}

std::string RateMeter::describe(std::string_view unit) const
{
    if (m_rate <= 0)
        return {};
    char buf[64];
    std::snprintf(buf, sizeof buf, m_rate >= 100 ? "%.0f %s/s" : "%.1f %s/s", m_rate,
                  unit.empty() ? "items" : std::string(unit).c_str());
    std::string out = buf;
    if (const double eta = etaSeconds(); eta >= 0)
        out += ", ETA " + formatDuration(eta);
    return out;
}

SubFeedback::SubFeedback(Feedback& parent, double begin, double end, std::string stagePrefix,
                         ProgressScale scale)
    : m_parent(parent)
    , m_begin(begin)
    , m_end(end)
    , m_prefix(std::move(stagePrefix))
    , m_scale(std::move(scale))
{
}

void SubFeedback::onProgress(const Progress& progress)
{
    std::string stage = m_prefix;
    if (!progress.stage.empty())
        stage += m_prefix.empty() ? progress.stage : ": " + progress.stage;
    if (!stage.empty())
        m_parent.setStage(stage);
    const double f = m_begin + (m_end - m_begin) * progress.fraction();
    m_parent.setProgress(f * m_scale.total, m_scale.total, m_scale.unit);
}

void SubFeedback::onMessage(LogLevel level, std::string_view text)
{
    m_parent.message(level, text);
}

} // namespace hp::core
