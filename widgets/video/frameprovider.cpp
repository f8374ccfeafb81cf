// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/frameprovider.h"

#include "core/base/error.h"
#include "core/base/feedback.h"

#include <opencv2/core/mat.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace hp::ui {
namespace {

/// Progress of the first open's packet scan, and cancellation by cancelOpen().
class OpenFeedback final : public core::Feedback {
public:
    OpenFeedback(FrameProvider& provider, quint64 openId, const std::atomic<bool>& cancel)
        : m_provider(provider)
        , m_openId(openId)
        , m_cancel(cancel)
    {
    }

protected:
    void onProgress(const core::Progress& progress) override
    {
        Q_EMIT m_provider.openProgress(m_openId, progress.fraction());
    }
    bool externalCancel() const override { return m_cancel.load(std::memory_order_relaxed); }

private:
    FrameProvider& m_provider;
    quint64 m_openId;
    const std::atomic<bool>& m_cancel;
};

std::size_t imageBytes(const QImage& image)
{
    return std::size_t(image.sizeInBytes());
}

/// A drag request that decodes more frames than this on the way gets a stand-in first (about
/// the cost of one seek, see the reader).
constexpr qint64 kStandInAfterFrames = 8;

} // namespace

double VideoMeta::timeOf(std::int64_t index) const noexcept
{
    if (!frameTimes || index < 0 || index >= std::int64_t(frameTimes->size()))
        return 0;
    return (*frameTimes)[std::size_t(index)];
}

QImage toQImage(const cv::Mat& bgr)
{
    QImage image(bgr.cols, bgr.rows, QImage::Format_RGB32);
    // RGB32 is 0xffRRGGBB, i.e. bytes B, G, R, 255 in memory: exactly OpenCV's BGRA.
    cv::Mat target(bgr.rows, bgr.cols, CV_8UC4, image.bits(), std::size_t(image.bytesPerLine()));
    cv::cvtColor(bgr, target, cv::COLOR_BGR2BGRA);
    return image;
}

FrameProvider::FrameProvider()
    : FrameProvider(Options{})
{
}

FrameProvider::FrameProvider(const Options& options)
    : m_options(options)
    , m_cache(options.cacheBytes)
    , m_scratch(std::make_unique<cv::Mat>())
    , m_proxyScratch(std::make_unique<cv::Mat>())
{
    qRegisterMetaType<hp::ui::VideoMeta>();
}

FrameProvider::~FrameProvider() = default;

void FrameProvider::requestFrame(quint64 requestId, qint64 frameIndex, bool proxyOk)
{
    {
        std::lock_guard lock(m_mutex);
        m_pending = Request{requestId, frameIndex, proxyOk};
    }
    schedule();
}

void FrameProvider::schedule()
{
    {
        std::lock_guard lock(m_mutex);
        if (m_serveQueued)
            return;
        m_serveQueued = true;
    }
    QMetaObject::invokeMethod(this, &FrameProvider::serve, Qt::QueuedConnection);
}

void FrameProvider::open(quint64 openId, const QString& path, const QString& indexCacheDir)
{
    close();
    m_cancelOpen.store(false, std::memory_order_relaxed);
    OpenFeedback feedback(*this, openId, m_cancelOpen);
    core::VideoOpenOptions options;
    options.indexCacheDir = indexCacheDir.toStdString();
    options.decoderThreads = m_options.decoderThreads;
    options.feedback = &feedback;
    try {
        m_reader = core::VideoReader::open(path.toStdString(), options);
    } catch (const std::exception& e) {
        Q_EMIT openFailed(openId, QString::fromUtf8(e.what()));
        return;
    }
    const core::VideoInfo& info = m_reader->info();
    auto times = std::make_shared<std::vector<double>>(std::size_t(info.frameCount));
    for (std::int64_t i = 0; i < info.frameCount; ++i)
        (*times)[std::size_t(i)] = m_reader->frameTime(i);
    m_frameCount = info.frameCount;
    m_openId = openId;
    Q_EMIT opened(openId, VideoMeta{path, info, std::move(times)});
}

void FrameProvider::close()
{
    m_proxy.reset();
    m_reader.reset();
    m_cache.clear();
    m_frameCount = 0;
    m_lastServed = -1;
    m_aheadLeft = 0;
}

void FrameProvider::attachProxy(quint64 openId, const QString& proxyFile)
{
    if (!m_reader || openId != m_openId)
        return; // another video is open by now
    std::string whyNot;
    m_proxy =
        core::ScrubProxy::open(proxyFile.toStdString(), m_reader->path(), m_frameCount, &whyNot);
    Q_EMIT proxyAttached(openId, bool(m_proxy), QString::fromStdString(whyNot));
}

QImage FrameProvider::proxyImage(const Request& request)
{
    try {
        m_proxy->frame(request.frame, *m_proxyScratch);
        return toQImage(*m_proxyScratch);
    } catch (const core::Error& e) {
        // Never trusted again: the drag goes on with the decoder, the player rebuilds it.
        m_proxy.reset();
        Q_EMIT proxyAttached(m_openId, false, QString::fromUtf8(e.what()));
        return {};
    }
}

QImage FrameProvider::decodeYielding(qint64 target)
{
    for (qint64 k = m_reader->decodeFrom(target); k < target; ++k) {
        {
            std::lock_guard lock(m_mutex);
            if (m_pending)
                return {};
        }
        m_reader->frame(k, *m_scratch);
    }
    return image(target);
}

QImage FrameProvider::image(qint64 index)
{
    if (QImage* cached = m_cache.find(index))
        return *cached;
    m_reader->frame(index, *m_scratch);
    QImage converted = toQImage(*m_scratch);
    m_cache.insert(index, converted, imageBytes(converted));
    return converted;
}

int FrameProvider::framesFitting(std::size_t perFrame) const
{
    return int(std::min<std::size_t>(m_options.cacheBytes / 2 / std::max<std::size_t>(perFrame, 1),
                                     1 << 20));
}

qint64 FrameProvider::nearestCached(qint64 index, qint64 radius) const
{
    for (qint64 d = 1; d <= radius; ++d) {
        if (m_cache.contains(index - d))
            return index - d;
        if (m_cache.contains(index + d))
            return index + d;
    }
    return -1;
}

QImage FrameProvider::decodeFor(const Request& request)
{
    const qint64 target = request.frame;
    const bool scrubbing = m_scrubbing.load(std::memory_order_relaxed);
    if (scrubbing && m_proxy)
        return decodeYielding(target); // the proxy frame is on screen already: no stand-in
    const qint64 start = m_reader->decodeFrom(target);
    if (!scrubbing || target - start <= kStandInAfterFrames)
        return image(target);

    // The stand-in: the cached frame nearest to the target, if nearer than the run's first
    // frame, else that first frame (decoded on the way anyway).
    if (const qint64 near = nearestCached(target, target - start); near >= 0)
        Q_EMIT framePreview(request.id, near, *m_cache.find(near));
    else
        Q_EMIT framePreview(request.id, start, image(start));

    // Going backwards, the next requests fall between the run's start and this target: keep
    // the frames on the way (RGB32, as far as half the cache holds).
    const core::VideoInfo& info = m_reader->info();
    const qint64 keep =
        m_direction < 0 ? framesFitting(std::size_t(info.width) * std::size_t(info.height) * 4) : 1;
    const qint64 first = std::max(start + 1, target - keep + 1);
    for (qint64 k = first; k < target; ++k) {
        {
            std::lock_guard lock(m_mutex);
            if (m_pending && m_pending->frame >= first && m_pending->frame <= target)
                return {}; // the newer request is cached or on the way: serve it instead
        }
        if (!m_cache.contains(k))
            image(k);
    }
    return image(target);
}

void FrameProvider::serve()
{
    Request request;
    {
        std::lock_guard lock(m_mutex);
        m_serveQueued = false;
        if (!m_pending)
            return;
        request = *m_pending;
        m_pending.reset();
    }
    if (!m_reader || request.frame < 0 || request.frame >= m_frameCount) {
        Q_EMIT frameFailed(request.id, request.frame,
                           m_reader ? tr("frame %1 is outside 0..%2 of %3")
                                          .arg(request.frame)
                                          .arg(m_frameCount - 1)
                                          .arg(QString::fromStdString(m_reader->path().string()))
                                    : tr("no video is open"));
        return;
    }
    // The direction of travel: forwards unless the request stepped back.
    if (m_lastServed >= 0 && request.frame != m_lastServed)
        m_direction = request.frame > m_lastServed ? 1 : -1;
    QImage frame;
    try {
        if (const QImage* cached = m_cache.find(request.frame)) {
            frame = *cached;
        } else {
            if (request.proxyOk && m_proxy) {
                if (QImage fromProxy = proxyImage(request); !fromProxy.isNull()) {
                    m_lastServed = request.frame;
                    m_aheadLeft = 0; // a drag on the proxy needs no read-ahead
                    Q_EMIT proxyFrameReady(request.id, request.frame, fromProxy);
                    return;
                }
            }
            frame = decodeFor(request);
        }
    } catch (const std::exception& e) {
        Q_EMIT frameFailed(request.id, request.frame, QString::fromUtf8(e.what()));
        return;
    }
    if (frame.isNull())
        return; // overtaken: the queued serve() answers the newer request
    Q_EMIT frameReady(request.id, request.frame, frame);

    // Read ahead in the direction of travel.
    m_lastServed = request.frame;
    if ((m_direction < 0 || m_proxy) && m_scrubbing.load(std::memory_order_relaxed)) {
        m_aheadLeft = 0;
        return;
    }
    m_aheadLeft = std::min(m_options.framesAhead, framesFitting(imageBytes(frame)));
    m_aheadNext = request.frame + m_direction;
    if (m_aheadLeft > 0 && !m_aheadQueued) {
        m_aheadQueued = true;
        QMetaObject::invokeMethod(this, &FrameProvider::readAhead, Qt::QueuedConnection);
    }
}

void FrameProvider::readAhead()
{
    m_aheadQueued = false;
    {
        std::lock_guard lock(m_mutex);
        if (m_pending)
            return; // serve() is queued and restarts read-ahead from the new frame
    }
    if (!m_reader || m_aheadLeft <= 0 || m_aheadNext < 0 || m_aheadNext >= m_frameCount ||
        ((m_direction < 0 || m_proxy) && m_scrubbing.load(std::memory_order_relaxed)))
        return;
    const qint64 index = m_aheadNext;
    m_aheadNext += m_direction;
    --m_aheadLeft;
    try {
        image(index);
    } catch (const core::Error&) {
        m_aheadLeft = 0; // not requested, so nobody to tell; a request for it reports it
        return;
    }
    if (m_aheadLeft > 0) {
        m_aheadQueued = true;
        QMetaObject::invokeMethod(this, &FrameProvider::readAhead, Qt::QueuedConnection);
    }
}

FrameProviderThread::FrameProviderThread(const FrameProvider::Options& options)
    : m_provider(new FrameProvider(options))
{
    m_thread.setObjectName(QStringLiteral("FrameProvider"));
    m_provider->moveToThread(&m_thread);
    m_thread.start();
}

FrameProviderThread::~FrameProviderThread()
{
    m_provider->cancelOpen();
    m_thread.quit();
    m_thread.wait();
    delete m_provider; // its thread has ended, so no event can reach it any more
}

} // namespace hp::ui
