// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/video/lrucache.h"
#include "core/video/scrubproxy.h"
#include "core/video/videoreader.h"

#include <QImage>
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QThread>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace cv {
class Mat;
}

namespace hp::ui {

/// What the GUI knows about an open video: the reader's info and the presentation time of
/// every frame, so the frame number and time shown are exact (VFR-aware) without touching
/// the reader from the GUI thread. Cheap to copy (the times are shared, immutable).
struct VideoMeta {
    QString path;
    core::VideoInfo info;
    /// Seconds from the first frame, one per frame (info.frameCount values).
    std::shared_ptr<const std::vector<double>> frameTimes;

    /// Time of frame `index` in seconds; 0 outside the video.
    double timeOf(std::int64_t index) const noexcept;
};

/// The decode side of the video view: a QObject that lives on its own QThread (see
/// FrameProviderThread) and owns the VideoReader of one video, so no decoding ever runs on the
/// GUI thread.
///
/// requestFrame() may be called from any thread and never blocks: the latest request wins
/// (a request not yet started is replaced by a newer one, so scrubbing never queues up work),
/// and the answer is frameReady(requestId, frameIndex, image) with a deep copy of the pixels
/// (QImage::Format_RGB32, owned by the receiver). When idle after a request, the thread reads
/// ahead in the direction of travel into a bounded cache of converted images, so playback is
/// served from memory; each read-ahead frame is one event, so a new request waits for at most
/// one frame's decode.
///
/// A request that needs more than a few frames decoded (a seek into a long GOP) first answers
/// framePreview() with a stand-in: the cached frame nearest to the target, or else the first
/// frame of the decode run (the keyframe), which is decoded on the way anyway. While a timeline
/// drag goes backwards, every frame decoded on the way to the target is kept (as far as half
/// the cache holds), so the next steps back are served from memory; and a newer request for a
/// frame between the run's first kept frame and the target stops the run at once (that frame
/// is cached already or on the way), so the decoder does not finish a frame nobody waits for.
///
/// With a scrub proxy attached (attachProxy), a request that allows it and is not cached is
/// answered at once from the proxy with exactly its frame at proxy quality (proxyFrameReady),
/// with no decoding; a full-quality request during a drag then decodes without a stand-in and
/// gives way to any newer request between two frames of its run (the reader keeps its place,
/// so asking again resumes it).
class FrameProvider : public QObject {
    Q_OBJECT
public:
    struct Options {
        /// Budget of the converted-image cache (RGB32: 4 bytes a pixel).
        std::size_t cacheBytes = std::size_t(192) << 20;
        /// Frames decoded past the last request while idle (capped so they fit half the cache).
        int framesAhead = 24;
        /// Decoder threads of the reader (0: FFmpeg's choice).
        int decoderThreads = 0;
    };

    FrameProvider();
    explicit FrameProvider(const Options& options);
    ~FrameProvider() override;

    /// Asks for frame `frameIndex`, replacing any request not yet started. Thread-safe, never
    /// blocks. Requests before open() succeeded, or outside the video, answer frameFailed.
    /// `proxyOk`: a frame not cached may come from the scrub proxy (proxyFrameReady) when one
    /// is attached.
    void requestFrame(quint64 requestId, qint64 frameIndex, bool proxyOk = false);

    /// While a timeline drag is on, nothing is read ahead backwards: a backward read-ahead step
    /// past the frames the reader keeps decodes the whole GOP before the next request can
    /// start. Forwards it goes on (those frames are decoded on the way to the next request
    /// anyway). A backward drag instead keeps the frames decoded on the way to each target
    /// (see the class comment). Thread-safe, never blocks.
    void setScrubbing(bool scrubbing) noexcept
    {
        m_scrubbing.store(scrubbing, std::memory_order_relaxed);
    }
    /// Makes a running open() (the packet scan of a long file on first use) stop soon; it then
    /// reports openFailed. Thread-safe.
    void cancelOpen() noexcept { m_cancelOpen.store(true, std::memory_order_relaxed); }

public Q_SLOTS:
    /// Opens `path` (a video file or EPIC frame folder) on the provider's thread, replacing the
    /// current video; `indexCacheDir` is the project's `<project>.data/video-index/` (empty:
    /// no index cache). Answers opened() or openFailed() with the same `openId`.
    void open(quint64 openId, const QString& path, const QString& indexCacheDir);
    /// Closes the current video and drops the cache.
    void close();
    /// Uses `proxyFile` (see core::ScrubProxy) as the scrub proxy of video `openId` when it is
    /// the open one and the file is intact and current; answers proxyAttached.
    void attachProxy(quint64 openId, const QString& proxyFile);

Q_SIGNALS:
    void opened(quint64 openId, const hp::ui::VideoMeta& meta);
    /// `message` is one line naming the file and the problem.
    void openFailed(quint64 openId, const QString& message);
    /// 0..1 while the first open of a file scans its packets.
    void openProgress(quint64 openId, double fraction);
    void frameReady(quint64 requestId, qint64 frameIndex, const QImage& image);
    /// A stand-in for request `requestId` while its frame decodes: the picture of frame
    /// `frameIndex` (not the one asked for; show it with its own number). At most one per
    /// request, always before its frameReady or frameFailed.
    void framePreview(quint64 requestId, qint64 frameIndex, const QImage& image);
    void frameFailed(quint64 requestId, qint64 frameIndex, const QString& message);
    /// Frame `frameIndex` itself for request `requestId`, from the scrub proxy: exact, at proxy
    /// quality and size (`image` may be smaller than the video). Instead of frameReady.
    void proxyFrameReady(quint64 requestId, qint64 frameIndex, const QImage& image);
    /// Whether attachProxy(openId, …) took the proxy; `message` says why not (one line), or,
    /// after a proxy frame failed to read, why the proxy was dropped (`ok` false).
    void proxyAttached(quint64 openId, bool ok, const QString& message);

private:
    struct Request {
        quint64 id = 0;
        qint64 frame = 0;
        bool proxyOk = false;
    };
    /// Serves the latest pending request (queued from requestFrame()).
    void serve();
    /// Decodes one read-ahead frame, then queues itself again while there is more to read.
    void readAhead();
    /// Frame `index` converted, from the cache or decoded (and cached). Throws core::Error.
    QImage image(qint64 index);
    /// Decodes up to `request`'s frame (not cached), answering framePreview first when that
    /// takes more than a few frames. Returns the frame, or a null image when a newer request
    /// made the rest of the run pointless. Throws core::Error.
    QImage decodeFor(const Request& request);
    /// Decodes up to `target` frame by frame, returning a null image as soon as a newer
    /// request is pending. Throws core::Error.
    QImage decodeYielding(qint64 target);
    /// The proxy's frame for `request` converted, or a null image when the proxy failed (it is
    /// dropped and proxyAttached(…, false, why) sent).
    QImage proxyImage(const Request& request);
    /// The cached frame nearest to `index` within `radius` frames (not `index`), or -1.
    qint64 nearestCached(qint64 index, qint64 radius) const;
    /// Frames of the converted-image cache that read-ahead or a kept run may fill (half the
    /// cache, at `perFrame` bytes a frame).
    int framesFitting(std::size_t perFrame) const;
    /// Posts serve() unless one is already queued.
    void schedule();

    const Options m_options;
    std::unique_ptr<core::VideoReader> m_reader; ///< provider thread only
    std::unique_ptr<core::ScrubProxy> m_proxy;   ///< provider thread only
    quint64 m_openId = 0;                        ///< of the open video
    core::LruCache<QImage> m_cache;              ///< provider thread only
    std::unique_ptr<cv::Mat> m_scratch;          ///< decode buffer, reused
    std::unique_ptr<cv::Mat> m_proxyScratch;     ///< proxy frame buffer (its own size)
    qint64 m_frameCount = 0;                     ///< provider thread only
    qint64 m_lastServed = -1;
    int m_direction = 1;
    qint64 m_aheadNext = 0;
    int m_aheadLeft = 0;
    bool m_aheadQueued = false;
    std::atomic<bool> m_cancelOpen{false};
    std::atomic<bool> m_scrubbing{false};

    std::mutex m_mutex;
    std::optional<Request> m_pending; ///< guarded by m_mutex
    bool m_serveQueued = false;       ///< guarded by m_mutex
};

/// Owns a FrameProvider and the QThread it lives on (GUI-side handle). The destructor asks a
/// running open to stop, ends the thread and deletes the provider once the thread is done.
class FrameProviderThread {
public:
    explicit FrameProviderThread(const FrameProvider::Options& options = {});
    FrameProviderThread(const FrameProviderThread&) = delete;
    FrameProviderThread& operator=(const FrameProviderThread&) = delete;
    ~FrameProviderThread();

    /// The provider; connect to its signals (queued) and call requestFrame() from any thread.
    /// Its slots must be invoked queued (QMetaObject::invokeMethod or a queued connection).
    FrameProvider* provider() const noexcept { return m_provider; }

private:
    QThread m_thread;
    FrameProvider* m_provider;
};

/// BGR CV_8UC3 `bgr` as a new RGB32 QImage owning its pixels (one pass, no shared data).
QImage toQImage(const cv::Mat& bgr);

} // namespace hp::ui

Q_DECLARE_METATYPE(hp::ui::VideoMeta)
