// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/scrubproxybuilder.h"

#include "core/base/error.h"
#include "core/base/threadpriority.h"
#include "core/video/scrubproxy.h"
#include "core/video/videoreader.h"

#include <algorithm>

namespace hp::ui {
namespace {

/// Forwards the build's progress, one signal per percent (the build reports every frame).
class BuildFeedback final : public core::Feedback {
public:
    BuildFeedback(ScrubProxyBuilder& builder, quint64 buildId)
        : m_builder(builder)
        , m_buildId(buildId)
    {
    }

protected:
    void onProgress(const core::Progress& progress) override
    {
        const int percent = int(progress.fraction() * 100);
        if (percent == m_percent)
            return;
        m_percent = percent;
        QMetaObject::invokeMethod(
            &m_builder,
            [b = &m_builder, id = m_buildId, f = progress.fraction()] {
                Q_EMIT b->progress(id, f);
            },
            Qt::QueuedConnection);
    }

private:
    ScrubProxyBuilder& m_builder; ///< outlives the build (its destructor waits)
    quint64 m_buildId;
    int m_percent = -1;
};

} // namespace

ScrubProxyBuilder::ScrubProxyBuilder(QObject* parent, int niceness)
    : QObject(parent)
    , m_niceness(niceness)
{
}

ScrubProxyBuilder::~ScrubProxyBuilder()
{
    for (const Build& build : m_builds)
        build.feedback->cancel();
    for (const Build& build : m_builds) {
        build.thread->wait();
        delete build.thread;
    }
}

void ScrubProxyBuilder::cancel()
{
    if (!m_builds.empty())
        m_builds.back().feedback->cancel();
}

void ScrubProxyBuilder::start(quint64 buildId, const QString& videoFile,
                              const QString& indexCacheDir, const QString& proxyFile)
{
    cancel();
    auto feedback = std::make_shared<BuildFeedback>(*this, buildId);
    QThread* thread = QThread::create(
        [self = this, feedback, niceness = m_niceness, buildId, video = videoFile.toStdString(),
         cache = indexCacheDir.toStdString(), proxy = proxyFile.toStdString()] {
            core::setThreadNice(niceness);
            bool ok = false;
            QString message;
            try {
                core::VideoOpenOptions options;
                options.indexCacheDir = cache;
                options.decoderThreads = 1; // one core at most, beside the player's decoder
                auto reader = core::VideoReader::open(video, options);
                // Waits instead when a proxies job (or another player) builds the same
                // proxy, and then reports that one.
                core::ensureScrubProxy(*reader, proxy, core::ScrubProxyOptions{}, false, *feedback);
                ok = true;
            } catch (const core::CanceledError&) {
            } catch (const std::exception& e) {
                message = QString::fromUtf8(e.what());
            }
            QMetaObject::invokeMethod(
                self, [self, buildId, ok, message] { Q_EMIT self->finished(buildId, ok, message); },
                Qt::QueuedConnection);
        });
    thread->setObjectName(QStringLiteral("ScrubProxyBuilder"));
    // A finished thread is deleted on the GUI thread (finished() is queued to this object).
    connect(thread, &QThread::finished, this, [this, thread] {
        const auto it = std::find_if(m_builds.begin(), m_builds.end(),
                                     [thread](const Build& b) { return b.thread == thread; });
        if (it != m_builds.end()) {
            thread->wait();
            delete thread;
            m_builds.erase(it);
        }
    });
    m_builds.push_back({thread, feedback});
    thread->start(); // its nice value is set inside: QThread's priorities do nothing here
}

} // namespace hp::ui
