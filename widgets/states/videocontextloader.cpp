// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/states/videocontextloader.h"

#include <QMetaObject>

namespace hp::ui {

VideoContextLoader::VideoContextLoader(QObject* parent)
    : QObject(parent)
{
}

VideoContextLoader::~VideoContextLoader() = default;

void VideoContextLoader::load(const QString& videoFile, const QString& indexCacheDir,
                              const std::vector<std::int64_t>& frameNumbers)
{
    m_pending.assign(frameNumbers.begin(), frameNumbers.end());
    ++m_requestId; // an answer still in flight belongs to the previous load
    if (!m_thread) {
        // Few frames, each decoded once: a small cache and no read-ahead beyond the next GOP.
        FrameProvider::Options options;
        options.cacheBytes = std::size_t(32) << 20;
        options.framesAhead = 2;
        m_thread = std::make_unique<FrameProviderThread>(options);
        FrameProvider* provider = m_thread->provider();
        connect(provider, &FrameProvider::opened, this, [this](quint64 id, const VideoMeta&) {
            if (id != m_openId)
                return;
            m_isOpen = true;
            requestNext();
        });
        connect(provider, &FrameProvider::openFailed, this, [this](quint64 id, const QString& m) {
            if (id != m_openId)
                return;
            m_openFile.clear();
            m_pending.clear();
            Q_EMIT failed(m);
        });
        connect(provider, &FrameProvider::frameReady, this,
                [this](quint64 id, qint64 index, const QImage& image) {
                    if (id != m_requestId)
                        return;
                    m_pending.pop_front();
                    Q_EMIT frameLoaded(std::int64_t(index) + 1, image);
                    requestNext();
                });
        connect(provider, &FrameProvider::frameFailed, this,
                [this](quint64 id, qint64, const QString&) {
                    if (id != m_requestId)
                        return;
                    m_pending.pop_front();
                    requestNext();
                });
    }
    if (videoFile != m_openFile) {
        m_openFile = videoFile;
        m_isOpen = false;
        QMetaObject::invokeMethod(m_thread->provider(), "open", Qt::QueuedConnection,
                                  Q_ARG(quint64, ++m_openId), Q_ARG(QString, videoFile),
                                  Q_ARG(QString, indexCacheDir));
        return; // opened() starts the requests
    }
    if (m_isOpen)
        requestNext();
}

void VideoContextLoader::clear()
{
    m_pending.clear();
    ++m_requestId;
}

void VideoContextLoader::requestNext()
{
    // Frame numbers before the first frame are skipped here; past the end the provider
    // answers frameFailed.
    while (!m_pending.empty() && m_pending.front() < 1)
        m_pending.pop_front();
    if (m_pending.empty())
        return;
    m_thread->provider()->requestFrame(++m_requestId, qint64(m_pending.front() - 1));
}

} // namespace hp::ui
