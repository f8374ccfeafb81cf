// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/log.h"

#include <atomic>
#include <chrono>
#include <string>
#include <string_view>

namespace hp::core {

/// One progress report: `done` of `total` items counted in `unit` ("frames", "steps"), and the
/// current stage. `fraction()` is done/total clamped to [0,1] (0 when the total is unknown).
struct Progress {
    std::string stage;
    double done = 0;
    double total = 0;
    std::string unit;

    double fraction() const noexcept;
};

/// Passed by reference into every long engine function: progress, stage text, messages and
/// cooperative cancellation. The base class is a usable no-op feedback (for tests and callers
/// that do not care); the CLI and the GUI job runner override the hooks.
///
/// Threading: the worker thread calls setProgress/setStage/message; cancel() and isCanceled()
/// may be called from any thread. Progress hooks are throttled to about 10 calls a second,
/// except for stage changes and completion, which are always delivered.
class Feedback {
public:
    Feedback() = default;
    Feedback(const Feedback&) = delete;
    Feedback& operator=(const Feedback&) = delete;
    virtual ~Feedback() = default;

    void setStage(std::string_view stage);
    void setProgress(double done, double total, std::string_view unit = {});
    void message(LogLevel level, std::string_view text);

    void cancel() noexcept { m_canceled.store(true, std::memory_order_relaxed); }
    bool isCanceled() const noexcept;
    /// Throws CanceledError when cancelled; call once per batch, frame or item.
    void throwIfCanceled() const;

    const Progress& lastProgress() const noexcept { return m_progress; }

protected:
    virtual void onProgress(const Progress& progress) {}
    /// Default: forwards to the process log sink under the "engine" category.
    virtual void onMessage(LogLevel level, std::string_view text);
    /// Extra cancellation source polled by isCanceled() (for example QPromise::isCanceled).
    virtual bool externalCancel() const { return false; }

private:
    void emitProgress(bool force);

    std::atomic<bool> m_canceled{false};
    Progress m_progress;
    std::chrono::steady_clock::time_point m_lastEmit{};
};

/// Smoothed rate (items per second) and time left from successive (done, total) readings;
/// shared by the console progress line and the GUI job dock.
class RateMeter {
public:
    /// Feeds one reading; resets itself when `done` goes backwards (a new stage).
    void update(double done, double total);
    double rate() const noexcept { return m_rate; }
    /// Seconds left, or a negative value while unknown.
    double etaSeconds() const noexcept;
    /// "123 frames/s, ETA 2 min 05 s" (empty until a rate is known).
    std::string describe(std::string_view unit) const;

private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point m_lastTime{};
    double m_lastDone = -1;
    double m_total = 0;
    double m_rate = 0;
};

/// How a SubFeedback counts in its parent: `total` items of `unit`. The default, 1000 unnamed
/// items, keeps the resolution of nested ranges; a batch of videos may count "frames".
struct ProgressScale {
    double total = 1000.0;
    std::string unit;
};

/// Maps the progress of a sub-step into [begin, end] of a parent's progress and forwards
/// messages and cancellation, so a pipeline can hand each stage its own Feedback.
class SubFeedback final : public Feedback {
public:
    SubFeedback(Feedback& parent, double begin, double end, std::string stagePrefix = {},
                ProgressScale scale = {});

protected:
    void onProgress(const Progress& progress) override;
    void onMessage(LogLevel level, std::string_view text) override;
    bool externalCancel() const override { return m_parent.isCanceled(); }

private:
    Feedback& m_parent;
    double m_begin;
    double m_end;
    std::string m_prefix;
    ProgressScale m_scale;
};

} // namespace hp::core
