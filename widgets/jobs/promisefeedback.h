// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/feedback.h"

#include <QPointer>
#include <QPromise>
#include <QString>

#include <functional>

namespace hp::ui {

/// Engine Feedback backed by a QPromise: isCanceled() follows QFuture::cancel(), and each
/// progress report (with rate and ETA) is handed to `report`, which is called on the worker
/// thread and must be thread-safe (JobRunner posts it to the GUI thread).
class PromiseFeedback final : public core::Feedback {
public:
    using Reporter =
        std::function<void(double fraction, const QString& stage, const QString& rateText)>;

    template <typename T>
    PromiseFeedback(QPromise<T>& promise, Reporter report)
        : m_isCanceled([&promise] { return promise.isCanceled(); })
        , m_report(std::move(report))
    {
    }

protected:
    void onProgress(const core::Progress& progress) override;
    bool externalCancel() const override { return m_isCanceled(); }

private:
    std::function<bool()> m_isCanceled;
    Reporter m_report;
    core::RateMeter m_meter;
};

} // namespace hp::ui
