// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/frameprovider.h"
#include "widgets/video/overlaypainter.h"

#include <QElapsedTimer>
#include <QHash>
#include <QWidget>

#include <functional>
#include <memory>

class QComboBox;
class QLabel;
class QSpinBox;
class QTimer;
class QToolButton;

namespace hp::core {
class Feedback;
}

namespace hp::ui {

class CollapsingRow;
class OverlayLegend;
class PlaybackController;
class ScrubProxyBuilder;
class TimelineView;
class VideoAnnotations;
class VideoView;

/// Loads the annotations of the video being opened; runs on a worker thread (open your own
/// db connection in it), throws core::Error on failure and polls the Feedback for cancel.
using AnnotationLoader = std::function<std::shared_ptr<VideoAnnotations>(core::Feedback&)>;

/// A video to open in the player.
struct VideoSource {
    qint64 videoId = 0;    ///< videos.id (0 for a file outside a project)
    QString code;          ///< 'P01_11'
    QString path;          ///< absolute media path (file or EPIC frame folder)
    QString indexCacheDir; ///< `<project>.data/video-index/`, or empty
    /// `<project>.data/proxies/`, or empty: no scrub proxy (see core::ScrubProxy).
    QString proxyDir;
};

/// The video player of the browser and the track inspector: the VideoView with its overlay
/// and legend, the transport bar (play/pause, steps, speed, zoom, the exact frame number and
/// time, go-to-frame) and optionally the timeline lanes. It owns the FrameProvider thread and
/// the PlaybackController and wires them: a position change requests the frame (latest wins)
/// and the image arriving is shown with the overlay of exactly that frame.
///
/// Scrub proxy: when the source has a proxyDir, the first showing of a video file builds its
/// all-intra proxy in the background (ScrubProxyBuilder, lowest priority, progress in the main
/// window's status bar); once attached, a timeline drag shows exactly the frame under the
/// cursor from the proxy (labelled "proxy" on the view), and the full-quality frame from the
/// decoder replaces it when the drag rests for kSettleMs or ends.
///
/// Keyboard (while focus is inside the player): Space play/pause, ←/→ one frame (Shift: 10),
/// J/K/L shuttle, Home/End, Ctrl+G go to frame, F fit, 1 actual size, +/- zoom.
///
/// While it opens a video, loads annotations or waits for a video's first frame, its dynamic
/// property `hpLoading` is true (`handprobe gui --screenshot` waits for such widgets).
/// GUI thread only.
class VideoPlayer : public QWidget {
    Q_OBJECT
public:
    explicit VideoPlayer(bool withTimeline, QWidget* parent = nullptr);
    ~VideoPlayer() override;

    /// Opens `source` (decoding on the provider thread, indexing a new file there) and shows
    /// frame `startFrame`; `loader` (may be empty) fetches its annotations on a worker thread.
    /// Re-opening the video already open only seeks.
    void openVideo(const VideoSource& source, qint64 startFrame = 0, AnnotationLoader loader = {});
    void closeVideo(const QString& message = {});
    /// The video shown (videoId 0 and empty path when none).
    const VideoSource& source() const noexcept { return m_source; }
    /// Valid after videoOpened().
    const VideoMeta& meta() const noexcept { return m_meta; }
    bool hasVideo() const noexcept { return m_meta.info.frameCount > 0; }

    /// Reloads the annotations of the open video with `loader` (after the project changed);
    /// the current ones stay until the new ones arrive.
    void loadAnnotations(AnnotationLoader loader) { startAnnotationLoad(std::move(loader)); }
    /// Replaces the annotations of the open video (what the loader would deliver).
    void setAnnotations(std::shared_ptr<const VideoAnnotations> annotations);
    const std::shared_ptr<const VideoAnnotations>& annotations() const noexcept
    {
        return m_annotations;
    }

    /// Goes to `frame` (pausing nothing: a playing video plays on from there).
    void seek(qint64 frame);
    /// Highlights the track at `row` of annotations()->tracks (-1: none), without seeking.
    void highlightTrack(int row);
    /// Highlights the track and goes to its first frame.
    void selectTrack(int row);
    int highlightedTrack() const noexcept { return m_highlightRow; }

    /// The frame whose image is on screen, -1 when none (what the frame label shows).
    qint64 displayedFrame() const noexcept;
    QString frameText() const;
    QString timeText() const;

    PlaybackController* controller() const noexcept { return m_controller; }
    VideoView* view() const noexcept { return m_view; }
    OverlayLegend* legend() const noexcept { return m_legend; }
    /// nullptr without a timeline.
    TimelineView* timeline() const noexcept { return m_timeline; }
    FrameProvider* provider() const noexcept { return m_provider->provider(); }
    /// Whether a scrub proxy is attached to the open video (drags show proxy frames).
    bool hasProxy() const noexcept { return m_proxyReady; }

    /// How long a drag must rest on a proxy frame before the full-quality frame is asked for.
    static constexpr int kSettleMs = 120;

Q_SIGNALS:
    void videoOpened(const hp::ui::VideoMeta& meta);
    void videoFailed(const QString& message);
    void annotationsLoaded();
    /// A requested frame reached the screen, `latencyMs` after it was requested; `proxy`: at
    /// scrub-proxy quality (the exact frame; the full-quality one follows when the drag rests).
    void frameDisplayed(qint64 frame, double latencyMs, bool proxy);
    /// The first picture for a request reached the screen, `latencyMs` after the request: a
    /// stand-in (the nearest frame at hand, shown with its own number while the requested one
    /// decodes, see FrameProvider::framePreview) or the requested frame itself. At most once
    /// per request; requests overtaken before any picture get none.
    void pictureDisplayed(qint64 frame, double latencyMs);
    /// The user picked a track on the timeline (row of annotations()->tracks).
    void trackSelected(int row);
    /// What the scrub proxy is doing ("Building the scrub proxy of P01_11… 40%", "ready",
    /// why it failed), as also shown in the main window's status bar.
    void proxyStatus(const QString& text);

private:
    void buildTransport(CollapsingRow* bar);
    void installShortcuts();
    void requestFrame(qint64 frame);
    /// Requests `frame`; `proxyOk`: the scrub proxy may answer.
    void requestFrameAt(qint64 frame, bool proxyOk);
    /// Asks for the full-quality frame at the position when a proxy picture is on screen.
    void replaceProxyPicture();
    void onProxyAttached(quint64 openId, bool ok, const QString& message);
    void showProxyStatus(const QString& text, int timeoutMs = 0);
    void onOpened(quint64 openId, const VideoMeta& meta);
    void onFrameReady(quint64 requestId, qint64 frame, const QImage& image);
    /// Shows the exact frame answering `requestId` (from the decoder, or the proxy); false
    /// when it came too late (an earlier video's, or overtaken).
    bool showAnswer(quint64 requestId, qint64 frame, const QImage& image, bool proxy);
    /// The open video's proxy file in the source's proxyDir.
    QString proxyFile() const;
    /// Asks the provider to attach proxyFile() to the open video (answer: onProxyAttached).
    void attachProxy();
    void onFramePreview(quint64 requestId, qint64 frame, const QImage& image);
    /// Puts `image` (frame `frame`, for request `requestId`) on screen.
    void showPicture(quint64 requestId, qint64 frame, const QImage& image, bool exact,
                     bool proxy = false);
    void onFramePainted(qint64 frame);
    void refreshOverlay();
    void refreshLabels();
    void rebuildLanes(bool keepRange);
    void startAnnotationLoad(AnnotationLoader loader);
    int highlightedTrackIndex() const;
    /// What the player is waiting for, as the `hpLoading` property (any of Busy).
    enum Busy { Opening = 1, Annotations = 2, FirstFrame = 4 };
    void setBusy(int what, bool on);

    std::unique_ptr<FrameProviderThread> m_provider;
    ScrubProxyBuilder* m_proxyBuilder;
    QTimer* m_settle; ///< single shot: the drag rested on a proxy frame
    PlaybackController* m_controller;
    VideoView* m_view;
    OverlayLegend* m_legend;
    TimelineView* m_timeline = nullptr;
    QLabel* m_title;
    QLabel* m_frameLabel;
    QLabel* m_timeLabel;
    QLabel* m_zoomLabel;
    QSpinBox* m_goTo;
    QComboBox* m_speed;
    QToolButton* m_play;

    VideoSource m_source;
    VideoMeta m_meta;
    std::shared_ptr<const VideoAnnotations> m_annotations;
    int m_highlightRow = -1;
    qint64 m_pendingStart = 0;
    int m_busy = 0;
    quint64 m_openId = 0;
    quint64 m_loadId = 0;
    std::shared_ptr<core::Feedback> m_loadFeedback; ///< of the running load, to cancel it
    quint64 m_nextRequest = 1;
    quint64 m_firstRequestOfVideo = 1; ///< frames of earlier videos have smaller ids
    quint64 m_shownRequest = 0;
    QElapsedTimer m_clock;
    QHash<quint64, qint64> m_requestedAt; ///< request id -> m_clock ns
    /// The picture set on the view, until it is painted: its request, when that was made,
    /// and whether it is the requested frame (not a stand-in).
    quint64 m_paintRequest = 0;
    qint64 m_paintRequestedAt = -1;
    bool m_paintExact = false;
    bool m_paintProxy = false;
    bool m_scrubbing = false;         ///< a timeline drag is on
    bool m_proxyReady = false;        ///< the provider has the open video's proxy
    bool m_proxyBuilt = false;        ///< this open built it already (no second build)
    quint64 m_lastPictureRequest = 0; ///< the newest request that got pictureDisplayed
};

} // namespace hp::ui
