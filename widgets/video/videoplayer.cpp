// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/videoplayer.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/video/scrubproxy.h"
#include "widgets/timeline/timelineview.h"
#include "widgets/video/collapsingrow.h"
#include "widgets/video/loaderpool.h"
#include "widgets/video/overlaylegend.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/scrubproxybuilder.h"
#include "widgets/video/videoannotations.h"
#include "widgets/video/videoview.h"

#include <QComboBox>
#include <QFutureWatcher>
#include <QLabel>
#include <QMainWindow>
#include <QPointer>
#include <QShortcut>
#include <QSpinBox>
#include <QStatusBar>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtConcurrent>

#include <cmath>

namespace hp::ui {
namespace {

constexpr double kSpeeds[] = {0.25, 0.5, 1, 1.5, 2, 4};

QString clockText(double seconds)
{
    const qint64 ms = qint64(std::llround(seconds * 1000));
    const qint64 h = ms / 3600000;
    const QString mmss = QStringLiteral("%1:%2.%3")
                             .arg(ms / 60000 % 60, 2, 10, QLatin1Char('0'))
                             .arg(ms / 1000 % 60, 2, 10, QLatin1Char('0'))
                             .arg(ms % 1000, 3, 10, QLatin1Char('0'));
    return h ? QStringLiteral("%1:%2").arg(h).arg(mmss) : mmss;
}

QToolButton* transportButton(QStyle::StandardPixmap icon, const QString& tip, QWidget* parent)
{
    auto* button = new QToolButton(parent);
    button->setIcon(parent->style()->standardIcon(icon));
    button->setToolTip(tip);
    button->setAutoRaise(true);
    button->setFocusPolicy(Qt::NoFocus);
    return button;
}

} // namespace

VideoPlayer::VideoPlayer(bool withTimeline, QWidget* parent)
    : QWidget(parent)
    , m_provider(std::make_unique<FrameProviderThread>())
    , m_proxyBuilder(new ScrubProxyBuilder(this))
    , m_settle(new QTimer(this))
    , m_controller(new PlaybackController(this))
    , m_view(new VideoView(this))
    , m_legend(new OverlayLegend(this))
    , m_title(new QLabel(this))
    , m_frameLabel(new QLabel(this))
    , m_timeLabel(new QLabel(this))
    , m_zoomLabel(new QLabel(this))
    , m_goTo(new QSpinBox(this))
    , m_speed(new QComboBox(this))
    , m_play(nullptr)
{
    m_clock.start();
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(2);
    layout->addWidget(m_view, 1);
    layout->addWidget(m_legend);
    auto* bar = new CollapsingRow(this);
    bar->setObjectName(QStringLiteral("transportBar"));
    buildTransport(bar);
    layout->addWidget(bar);
    if (withTimeline) {
        m_timeline = new TimelineView(this);
        layout->addWidget(m_timeline);
    }
    m_view->clear(tr("No video open"));

    FrameProvider* provider = m_provider->provider();
    connect(provider, &FrameProvider::opened, this, &VideoPlayer::onOpened);
    connect(provider, &FrameProvider::openFailed, this,
            [this](quint64 openId, const QString& message) {
                if (openId != m_openId)
                    return;
                m_view->clear(message);
                setBusy(Busy::Opening | Busy::FirstFrame, false);
                Q_EMIT videoFailed(message);
            });
    connect(provider, &FrameProvider::openProgress, this, [this](quint64 openId, double fraction) {
        if (openId == m_openId)
            m_view->setMessage(
                tr("Indexing %1… %2%").arg(m_source.code).arg(qRound(fraction * 100)));
    });
    connect(provider, &FrameProvider::frameReady, this, &VideoPlayer::onFrameReady);
    connect(provider, &FrameProvider::framePreview, this, &VideoPlayer::onFramePreview);
    connect(provider, &FrameProvider::frameFailed, this,
            [this](quint64 requestId, qint64, const QString& message) {
                if (requestId < m_firstRequestOfVideo)
                    return;
                m_view->setMessage(message);
                setBusy(Busy::FirstFrame, false);
            });
    connect(provider, &FrameProvider::proxyFrameReady, this,
            [this](quint64 requestId, qint64 frame, const QImage& image) {
                if (showAnswer(requestId, frame, image, true))
                    m_settle->start();
            });
    connect(provider, &FrameProvider::proxyAttached, this, &VideoPlayer::onProxyAttached);
    m_settle->setSingleShot(true);
    m_settle->setInterval(kSettleMs);
    connect(m_settle, &QTimer::timeout, this, &VideoPlayer::replaceProxyPicture);
    connect(m_proxyBuilder, &ScrubProxyBuilder::progress, this,
            [this](quint64 buildId, double fraction) {
                if (buildId == m_openId)
                    showProxyStatus(tr("Building the scrub proxy of %1… %2%")
                                        .arg(m_source.code)
                                        .arg(qRound(fraction * 100)));
            });
    connect(m_proxyBuilder, &ScrubProxyBuilder::finished, this,
            [this](quint64 buildId, bool ok, const QString& message) {
                if (buildId != m_openId)
                    return;
                if (ok) {
                    m_proxyBuilt = true;
                    attachProxy();
                } else if (!message.isEmpty()) {
                    showProxyStatus(tr("Scrub proxy not built: %1").arg(message), 10000);
                }
            });
    connect(m_view, &VideoView::framePainted, this, &VideoPlayer::onFramePainted);
    connect(m_view, &VideoView::zoomChanged, this, &VideoPlayer::refreshLabels);

    connect(m_controller, &PlaybackController::positionChanged, this, &VideoPlayer::requestFrame);
    connect(m_controller, &PlaybackController::playingChanged, this, [this](bool playing) {
        m_play->setIcon(
            style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
        if (m_timeline)
            m_timeline->setFollowPlayhead(playing);
    });
    connect(m_controller, &PlaybackController::speedChanged, this, [this](double speed) {
        const int i = m_speed->findData(speed);
        if (i >= 0)
            m_speed->setCurrentIndex(i);
    });
    connect(m_legend, &OverlayLegend::optionsChanged, this, [this](const OverlayOptions& options) {
        const bool thresholdChanged = options.minScore != m_view->overlayOptions().minScore;
        m_view->setOverlayOptions(options);
        if (thresholdChanged)
            rebuildLanes(true);
    });
    if (m_timeline) {
        connect(m_timeline, &TimelineView::seekRequested, m_controller, &PlaybackController::seek);
        connect(m_timeline, &TimelineView::scrubStarted, this, [this] {
            m_controller->pause();
            m_scrubbing = true;
            m_provider->provider()->setScrubbing(true);
        });
        connect(m_timeline, &TimelineView::scrubFinished, this, [this] {
            m_scrubbing = false;
            m_provider->provider()->setScrubbing(false);
            replaceProxyPicture();
        });
        connect(m_timeline, &TimelineView::trackClicked, this, [this](int row) {
            selectTrack(row);
            Q_EMIT trackSelected(row);
        });
    }
    installShortcuts();
    refreshLabels();
}

VideoPlayer::~VideoPlayer()
{
    if (m_loadFeedback)
        m_loadFeedback->cancel();
}

void VideoPlayer::buildTransport(CollapsingRow* bar)
{
    // Priorities: what a narrow player hides first has the highest number; the steps, play
    // and the frame number always stay.
    enum Priority { Always = 0, Speed = 1, Time = 2, GoTo = 3, Zoom = 4, Captions = 5, Title = 6 };
    auto* start = transportButton(QStyle::SP_MediaSkipBackward, tr("First frame (Home)"), bar);
    auto* back =
        transportButton(QStyle::SP_MediaSeekBackward,
                        tr("Previous frame (←, Shift+← 10 frames; J plays backwards)"), bar);
    m_play = transportButton(QStyle::SP_MediaPlay, tr("Play / pause (Space; K pauses)"), bar);
    m_play->setObjectName(QStringLiteral("playButton"));
    auto* forward = transportButton(QStyle::SP_MediaSeekForward,
                                    tr("Next frame (→, Shift+→ 10 frames; L plays)"), bar);
    auto* end = transportButton(QStyle::SP_MediaSkipForward, tr("Last frame (End)"), bar);
    connect(start, &QToolButton::clicked, m_controller, &PlaybackController::goToStart);
    connect(back, &QToolButton::clicked, this, [this] { m_controller->step(-1); });
    connect(m_play, &QToolButton::clicked, m_controller, &PlaybackController::togglePlay);
    connect(forward, &QToolButton::clicked, this, [this] { m_controller->step(1); });
    connect(end, &QToolButton::clicked, m_controller, &PlaybackController::goToEnd);
    for (QToolButton* b : {start, back, m_play, forward, end})
        bar->addWidget(b, Always);

    QFont mono = font();
    mono.setFamily(QStringLiteral("monospace"));
    mono.setStyleHint(QFont::TypeWriter);
    m_frameLabel->setFont(mono);
    m_timeLabel->setFont(mono);
    m_frameLabel->setObjectName(QStringLiteral("frameLabel"));
    m_timeLabel->setObjectName(QStringLiteral("timeLabel"));
    m_frameLabel->setToolTip(
        tr("0-based frame index / frame count (EPIC frame number = index + 1)"));
    m_timeLabel->setToolTip(tr("Presentation time of the frame shown / duration"));
    bar->addWidget(m_frameLabel, Always, 6);
    bar->addWidget(m_timeLabel, Time, 6);
    bar->addStretch();

    m_title->setObjectName(QStringLiteral("videoTitle"));
    m_title->setStyleSheet(QStringLiteral("font-weight: 600;"));
    bar->addWidget(m_title, Title);

    bar->addWidget(new QLabel(tr("Go to"), bar), Captions, 10);
    m_goTo->setObjectName(QStringLiteral("goToFrame"));
    m_goTo->setToolTip(tr("Go to frame (Ctrl+G, then Enter)"));
    m_goTo->setKeyboardTracking(false);
    m_goTo->setRange(0, 0);
    m_goTo->setMinimumWidth(m_goTo->fontMetrics().horizontalAdvance(QStringLiteral("0000000")) +
                            30);
    connect(m_goTo, &QSpinBox::editingFinished, this, [this] {
        m_controller->seek(m_goTo->value());
        m_view->setFocus();
    });
    bar->addWidget(m_goTo, GoTo);

    bar->addWidget(new QLabel(tr("Speed"), bar), Captions);
    for (double s : kSpeeds)
        m_speed->addItem(QStringLiteral("%1×").arg(s), s);
    m_speed->setCurrentIndex(m_speed->findData(1.0));
    m_speed->setFocusPolicy(Qt::NoFocus);
    m_speed->setToolTip(tr("Playback speed (J/L shuttle doubles it)"));
    connect(m_speed, &QComboBox::activated, this,
            [this](int i) { m_controller->setSpeed(m_speed->itemData(i).toDouble()); });
    bar->addWidget(m_speed, Speed);

    auto* fit = new QToolButton(bar);
    fit->setText(tr("Fit"));
    fit->setToolTip(tr("Fit the frame to the view (F, double-click)"));
    fit->setFocusPolicy(Qt::NoFocus);
    auto* actual = new QToolButton(bar);
    actual->setText(QStringLiteral("1:1"));
    actual->setToolTip(tr("One video pixel per screen pixel (1); wheel zooms, drag pans"));
    actual->setFocusPolicy(Qt::NoFocus);
    connect(fit, &QToolButton::clicked, m_view, &VideoView::zoomFit);
    connect(actual, &QToolButton::clicked, m_view, &VideoView::zoomActual);
    m_zoomLabel->setMinimumWidth(
        m_zoomLabel->fontMetrics().horizontalAdvance(QStringLiteral("3200%")));
    bar->addWidget(fit, Zoom);
    bar->addWidget(actual, Zoom);
    bar->addWidget(m_zoomLabel, Zoom);
}

void VideoPlayer::installShortcuts()
{
    const auto add = [this](const QKeySequence& key, auto&& slot) {
        auto* shortcut = new QShortcut(key, this);
        shortcut->setContext(Qt::WidgetWithChildrenShortcut);
        connect(shortcut, &QShortcut::activated, this, slot);
        return shortcut;
    };
    add(Qt::Key_Space, [this] { m_controller->togglePlay(); });
    add(Qt::Key_Left, [this] { m_controller->step(-1); });
    add(Qt::Key_Right, [this] { m_controller->step(1); });
    add(QKeySequence(Qt::SHIFT | Qt::Key_Left), [this] { m_controller->step(-10); });
    add(QKeySequence(Qt::SHIFT | Qt::Key_Right), [this] { m_controller->step(10); });
    add(Qt::Key_J, [this] { m_controller->shuttleBackward(); });
    add(Qt::Key_K, [this] { m_controller->shuttleStop(); });
    add(Qt::Key_L, [this] { m_controller->shuttleForward(); });
    add(Qt::Key_Home, [this] { m_controller->goToStart(); });
    add(Qt::Key_End, [this] { m_controller->goToEnd(); });
    add(QKeySequence(Qt::CTRL | Qt::Key_G), [this] {
        m_goTo->setFocus(Qt::ShortcutFocusReason);
        m_goTo->selectAll();
    });
    add(Qt::Key_F, [this] { m_view->zoomFit(); });
    add(Qt::Key_1, [this] { m_view->zoomActual(); });
    add(Qt::Key_Plus, [this] { m_view->zoomBy(1.25, QPointF(m_view->rect().center())); });
    add(Qt::Key_Equal, [this] { m_view->zoomBy(1.25, QPointF(m_view->rect().center())); });
    add(Qt::Key_Minus, [this] { m_view->zoomBy(0.8, QPointF(m_view->rect().center())); });
}

void VideoPlayer::openVideo(const VideoSource& source, qint64 startFrame, AnnotationLoader loader)
{
    if (hasVideo() && source.path == m_source.path && source.videoId == m_source.videoId) {
        m_controller->seek(startFrame);
        return;
    }
    m_controller->pause();
    m_source = source;
    m_meta = {};
    m_annotations.reset();
    m_highlightRow = -1;
    m_pendingStart = startFrame;
    m_proxyReady = false;
    m_proxyBuilt = false;
    m_proxyBuilder->cancel();
    m_firstRequestOfVideo = m_nextRequest;
    m_requestedAt.clear();
    m_title->setText(source.code);
    m_view->clear(tr("Opening %1…").arg(source.code.isEmpty() ? source.path : source.code));
    if (m_timeline)
        m_timeline->clear();
    m_controller->setVideo(0, 30);
    refreshLabels();
    const quint64 openId = ++m_openId;
    setBusy(Busy::Opening | Busy::FirstFrame, true);
    FrameProvider* provider = m_provider->provider();
    QMetaObject::invokeMethod(
        provider,
        [provider, openId, path = source.path, cache = source.indexCacheDir] {
            provider->open(openId, path, cache);
        },
        Qt::QueuedConnection);
    startAnnotationLoad(std::move(loader));
}

void VideoPlayer::closeVideo(const QString& message)
{
    m_controller->pause();
    ++m_openId;
    startAnnotationLoad({}); // cancels a running load
    setBusy(Busy::Opening | Busy::FirstFrame, false);
    m_source = {};
    m_meta = {};
    m_annotations.reset();
    m_highlightRow = -1;
    m_proxyReady = false;
    m_proxyBuilder->cancel();
    m_firstRequestOfVideo = m_nextRequest;
    m_requestedAt.clear();
    m_title->clear();
    m_controller->setVideo(0, 30);
    m_view->clear(message.isEmpty() ? tr("No video open") : message);
    if (m_timeline)
        m_timeline->clear();
    FrameProvider* provider = m_provider->provider();
    QMetaObject::invokeMethod(
        provider, [provider] { provider->close(); }, Qt::QueuedConnection);
    refreshLabels();
}

void VideoPlayer::startAnnotationLoad(AnnotationLoader loader)
{
    const quint64 loadId = ++m_loadId;
    if (m_loadFeedback)
        m_loadFeedback->cancel(); // the previous load stops at its next check
    m_loadFeedback.reset();
    setBusy(Busy::Annotations, bool(loader));
    if (!loader)
        return;
    struct Loaded {
        std::shared_ptr<VideoAnnotations> annotations;
        QString error;
    };
    auto feedback = std::make_shared<core::Feedback>();
    m_loadFeedback = feedback;
    auto* watcher = new QFutureWatcher<Loaded>(this);
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, loadId] {
        watcher->deleteLater();
        if (loadId != m_loadId)
            return;
        setBusy(Busy::Annotations, false);
        const Loaded loaded = watcher->result();
        if (loaded.annotations)
            setAnnotations(loaded.annotations);
        else if (!loaded.error.isEmpty())
            m_view->setMessage(tr("Annotations not loaded: %1").arg(loaded.error));
    });
    watcher->setFuture(runLoader([loader = std::move(loader), feedback]() -> Loaded {
        try {
            return {loader(*feedback), {}};
        } catch (const core::CanceledError&) {
            return {};
        } catch (const std::exception& e) {
            return {nullptr, QString::fromUtf8(e.what())};
        }
    }));
}

void VideoPlayer::setAnnotations(std::shared_ptr<const VideoAnnotations> annotations)
{
    m_annotations = std::move(annotations);
    m_highlightRow = -1;
    rebuildLanes(false);
    refreshOverlay();
    Q_EMIT annotationsLoaded();
}

void VideoPlayer::rebuildLanes(bool keepRange)
{
    if (!m_timeline)
        return;
    if (!hasVideo()) {
        if (!keepRange)
            m_timeline->clear();
        return;
    }
    // Without annotations (none yet, or a bare file) the lanes are empty but span the video,
    // so the timeline scrubs from the moment the video is open.
    static const VideoAnnotations kNoAnnotations;
    TimelineLanes lanes =
        buildLanes(m_annotations ? *m_annotations : kNoAnnotations, int(m_meta.info.frameCount),
                   m_view->overlayOptions().minScore);
    if (keepRange) {
        m_timeline->updateLanes(std::move(lanes));
    } else {
        m_timeline->setLanes(std::move(lanes), m_meta.info.fps, m_annotations);
        m_timeline->setPosition(m_controller->position());
        m_timeline->setSelectedTrack(m_highlightRow);
    }
}

void VideoPlayer::onOpened(quint64 openId, const VideoMeta& meta)
{
    if (openId != m_openId)
        return;
    setBusy(Busy::Opening, false);
    m_meta = meta;
    m_goTo->setRange(0, int(std::max<qint64>(0, meta.info.frameCount - 1)));
    m_view->setMessage({});
    rebuildLanes(false);
    const qint64 start =
        std::clamp<qint64>(m_pendingStart, 0, std::max<qint64>(0, meta.info.frameCount - 1));
    m_controller->setVideo(meta.info.frameCount, meta.info.fps, start); // requests `start`
    refreshLabels();
    if (!m_source.proxyDir.isEmpty() && !meta.info.isFrameFolder)
        attachProxy(); // the proxy built before; onProxyAttached builds it when there is none
    Q_EMIT videoOpened(meta);
}

QString VideoPlayer::proxyFile() const
{
    return QString::fromStdString(
        core::scrubProxyPath(m_source.proxyDir.toStdString(), m_source.path.toStdString())
            .string());
}

void VideoPlayer::attachProxy()
{
    FrameProvider* provider = m_provider->provider();
    QMetaObject::invokeMethod(
        provider,
        [provider, openId = m_openId, file = proxyFile()] { provider->attachProxy(openId, file); },
        Qt::QueuedConnection);
}

void VideoPlayer::onProxyAttached(quint64 openId, bool ok, const QString& message)
{
    if (openId != m_openId)
        return;
    m_proxyReady = ok;
    if (ok) {
        showProxyStatus(tr("Scrub proxy of %1 ready").arg(m_source.code), 3000);
        return;
    }
    if (m_proxyBuilt) { // built this time and still refused, or damaged while in use
        showProxyStatus(tr("Scrub proxy not used: %1").arg(message), 10000);
        return;
    }
    showProxyStatus(tr("Building the scrub proxy of %1…").arg(m_source.code));
    m_proxyBuilder->start(openId, m_source.path, m_source.indexCacheDir, proxyFile());
}

void VideoPlayer::showProxyStatus(const QString& text, int timeoutMs)
{
    if (auto* window = qobject_cast<QMainWindow*>(this->window()))
        window->statusBar()->showMessage(text, timeoutMs);
    Q_EMIT proxyStatus(text);
}

void VideoPlayer::replaceProxyPicture()
{
    m_settle->stop();
    if (hasVideo() && m_view->isProxy())
        requestFrameAt(m_controller->position(), false);
}

void VideoPlayer::seek(qint64 frame)
{
    if (hasVideo())
        m_controller->seek(frame);
    else
        m_pendingStart = frame;
}

void VideoPlayer::requestFrame(qint64 frame)
{
    if (m_timeline)
        m_timeline->setPosition(frame);
    requestFrameAt(frame, m_scrubbing && m_proxyReady);
}

void VideoPlayer::requestFrameAt(qint64 frame, bool proxyOk)
{
    if (!hasVideo())
        return;
    const quint64 id = m_nextRequest++;
    m_requestedAt.insert(id, m_clock.nsecsElapsed());
    m_provider->provider()->requestFrame(id, frame, proxyOk);
}

void VideoPlayer::onFrameReady(quint64 requestId, qint64 frame, const QImage& image)
{
    showAnswer(requestId, frame, image, false);
}

bool VideoPlayer::showAnswer(quint64 requestId, qint64 frame, const QImage& image, bool proxy)
{
    if (requestId < m_firstRequestOfVideo || requestId <= m_shownRequest)
        return false; // an earlier video's frame, or overtaken by a newer one
    m_shownRequest = requestId;
    showPicture(requestId, frame, image, true, proxy);
    // Requests up to this one are answered or were replaced: forget them.
    for (auto it = m_requestedAt.begin(); it != m_requestedAt.end();)
        it = it.key() <= requestId ? m_requestedAt.erase(it) : std::next(it);
    return true;
}

void VideoPlayer::onFramePreview(quint64 requestId, qint64 frame, const QImage& image)
{
    if (requestId < m_firstRequestOfVideo || requestId <= m_shownRequest)
        return; // a stand-in for a request already answered (or overtaken)
    showPicture(requestId, frame, image, false);
}

void VideoPlayer::showPicture(quint64 requestId, qint64 frame, const QImage& image, bool exact,
                              bool proxy)
{
    m_paintRequest = requestId;
    m_paintRequestedAt = m_requestedAt.value(requestId, -1);
    m_paintExact = exact;
    m_paintProxy = proxy;
    m_view->setFrame(image, frame, QSize(m_meta.info.width, m_meta.info.height), proxy);
    setBusy(Busy::FirstFrame, false);
    refreshOverlay();
    refreshLabels();
}

void VideoPlayer::onFramePainted(qint64 frame)
{
    if (m_paintRequestedAt < 0)
        return;
    const double latency = double(m_clock.nsecsElapsed() - m_paintRequestedAt) / 1e6;
    m_paintRequestedAt = -1;
    if (m_paintRequest > m_lastPictureRequest) {
        m_lastPictureRequest = m_paintRequest;
        Q_EMIT pictureDisplayed(frame, latency);
    }
    if (m_paintExact)
        Q_EMIT frameDisplayed(frame, latency, m_paintProxy);
}

void VideoPlayer::setBusy(int what, bool on)
{
    m_busy = on ? (m_busy | what) : (m_busy & ~what);
    const bool busy = m_busy != 0;
    if (property("hpLoading").toBool() != busy)
        setProperty("hpLoading", busy);
}

int VideoPlayer::highlightedTrackIndex() const
{
    if (!m_annotations || m_highlightRow < 0 || m_highlightRow >= int(m_annotations->tracks.size()))
        return -1;
    return m_annotations->tracks[std::size_t(m_highlightRow)].trackIndex;
}

void VideoPlayer::refreshOverlay()
{
    const qint64 frame = m_view->frameIndex();
    if (!m_annotations || frame < 0) {
        m_view->setOverlay({});
        return;
    }
    m_view->setOverlay(overlayFor(*m_annotations, int(frame), highlightedTrackIndex()));
}

void VideoPlayer::highlightTrack(int row)
{
    m_highlightRow = row;
    if (m_timeline)
        m_timeline->setSelectedTrack(row);
    refreshOverlay();
}

void VideoPlayer::selectTrack(int row)
{
    highlightTrack(row);
    if (m_annotations && row >= 0 && row < int(m_annotations->tracks.size()))
        seek(m_annotations->tracks[std::size_t(row)].startFrame);
}

qint64 VideoPlayer::displayedFrame() const noexcept
{
    return m_view->frameIndex();
}

QString VideoPlayer::frameText() const
{
    return m_frameLabel->text();
}

QString VideoPlayer::timeText() const
{
    return m_timeLabel->text();
}

void VideoPlayer::refreshLabels()
{
    const qint64 count = m_meta.info.frameCount;
    const qint64 frame = m_view->frameIndex();
    const int digits = int(QString::number(std::max<qint64>(count, 1)).size());
    if (count <= 0 || frame < 0) {
        m_frameLabel->setText(tr("frame %1 / %2").arg(QStringLiteral("–"), digits).arg(count));
        m_timeLabel->setText(
            QStringLiteral("--:--.--- / %1").arg(clockText(m_meta.info.durationSeconds)));
    } else {
        m_frameLabel->setText(tr("frame %1 / %2").arg(frame, digits).arg(count));
        m_timeLabel->setText(QStringLiteral("%1 / %2").arg(clockText(m_meta.timeOf(frame)),
                                                           clockText(m_meta.info.durationSeconds)));
    }
    m_zoomLabel->setText(m_view->image().isNull()
                             ? QString()
                             : QStringLiteral("%1%").arg(qRound(m_view->scale() * 100)));
}

} // namespace hp::ui
