// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/feedback.h"

#include <QObject>
#include <QString>
#include <QThread>

#include <memory>
#include <vector>

namespace hp::ui {

/// Builds the scrub proxy of one video (core::ensureScrubProxy) on a thread of its own at the
/// lowest CPU priority (nice 19 for that thread only), so it takes what the decode and GUI
/// threads leave. When another builder holds the proxy's lock (a `handprobe proxies` run, the
/// main window's proxies job, the other player) it waits for that one and reports its proxy
/// as built, so a proxy is never built twice and the player picks up one built outside it. start()
/// cancels the build before it, without waiting for it (a cancelled build stops within one frame
/// and reports nothing but its cancel). Reports progress and the result as queued signals on the
/// GUI thread. The destructor cancels every build and waits for them. GUI thread only.
class ScrubProxyBuilder : public QObject {
    Q_OBJECT
public:
    /// `niceness`: the build thread's nice value (19, the lowest priority, unless a test
    /// needs it done quickly on a loaded machine).
    explicit ScrubProxyBuilder(QObject* parent = nullptr, int niceness = 19);
    ~ScrubProxyBuilder() override;

    /// Starts building `proxyFile` from `videoFile` (its packet index cached in
    /// `indexCacheDir`, may be empty); `buildId` comes back in the signals.
    void start(quint64 buildId, const QString& videoFile, const QString& indexCacheDir,
               const QString& proxyFile);
    /// Stops the running build (it then reports finished with ok false and an empty message).
    void cancel();

Q_SIGNALS:
    /// 0..1 of the frames, at most once per percent.
    void progress(quint64 buildId, double fraction);
    /// The build ended: `ok` with the proxy written, else `message` says why (empty when it
    /// was cancelled).
    void finished(quint64 buildId, bool ok, const QString& message);

private:
    struct Build {
        QThread* thread;
        std::shared_ptr<core::Feedback> feedback;
    };
    std::vector<Build> m_builds; ///< the last one is current; earlier ones are cancelled
    int m_niceness;
};

} // namespace hp::ui
