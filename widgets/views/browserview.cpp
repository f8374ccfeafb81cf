// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/browserview.h"

#include "core/video/scrubproxy.h"
#include "db/project.h"
#include "db/videorepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/video/annotationloader.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/videoannotations.h"
#include "widgets/video/videoplayer.h"
#include "widgets/video/videoview.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QShortcut>
#include <QToolButton>
#include <QVBoxLayout>

namespace hp::ui {

BrowserView::BrowserView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_videos(new QComboBox(this))
    , m_info(new QLabel(this))
    , m_player(new VideoPlayer(/*withTimeline=*/true, this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 6, 6, 4);
    layout->setSpacing(4);
    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Video"), this));
    m_videos->setObjectName(QStringLiteral("browserVideos"));
    m_videos->setMinimumContentsLength(14);
    m_videos->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    m_videos->setFocusPolicy(Qt::NoFocus);
    top->addWidget(m_videos);
    m_info->setStyleSheet(QStringLiteral("color: palette(dark);"));
    m_info->setTextInteractionFlags(Qt::TextSelectableByMouse);
    // Wraps instead of setting the window's minimum width to the whole line.
    m_info->setWordWrap(true);
    top->addWidget(m_info, 1);
    auto* heatmap = new QToolButton(this);
    heatmap->setText(tr("Heatmap of this frame"));
    heatmap->setToolTip(tr("Compute ROI and grasp heatmaps of the frame on screen (H)"));
    heatmap->setFocusPolicy(Qt::NoFocus);
    connect(heatmap, &QToolButton::clicked, this, &BrowserView::requestHeatmap);
    auto* heatmapKey = new QShortcut(Qt::Key_H, this);
    heatmapKey->setContext(Qt::WidgetWithChildrenShortcut);
    connect(heatmapKey, &QShortcut::activated, this, &BrowserView::requestHeatmap);
    top->addWidget(heatmap);
    layout->addLayout(top);
    layout->addWidget(m_player, 1);

    connect(m_videos, &QComboBox::activated, this, &BrowserView::onVideoChosen);
    connect(m_player, &VideoPlayer::videoOpened, this, &BrowserView::refreshInfo);
    connect(m_player, &VideoPlayer::annotationsLoaded, this, [this] {
        refreshInfo();
        if (m_pendingTrack && m_player->annotations()) {
            const int row = m_player->annotations()->rowOfTrackId(m_pendingTrack);
            if (row >= 0)
                m_player->highlightTrack(row);
        }
        m_pendingTrack = 0;
    });
    connect(m_player, &VideoPlayer::videoFailed, this, &BrowserView::refreshInfo);

    connect(&m_session, &ProjectSession::projectOpened, this, [this] {
        reloadVideos();
        if (isVisible() && m_videos->count() > 0)
            onVideoChosen(0);
    });
    connect(&m_session, &ProjectSession::projectAboutToClose, this,
            [this] { m_player->closeVideo(tr("No project open")); });
    connect(&m_session, &ProjectSession::projectClosed, this, [this] {
        m_videos->clear();
        refreshInfo();
    });
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        static const QStringList kRelevant{QStringLiteral("videos"), QStringLiteral("detections"),
                                           QStringLiteral("tracks"), QStringLiteral("narrations"),
                                           QStringLiteral("labels")};
        if (!kRelevant.contains(what) || !m_session.project())
            return;
        reloadVideos();
        const qint64 current = currentVideoId();
        if (current && what != QLatin1String("videos")) {
            const auto video =
                db::VideoRepository(m_session.project()->connection()).findById(current);
            if (video)
                m_player->loadAnnotations(projectAnnotationLoader(m_session.project()->file(),
                                                                  m_session.project()->dataDir(),
                                                                  current, video->frameCount));
        }
    });
    if (m_session.project())
        reloadVideos();
    m_player->closeVideo(tr("No project open"));
    refreshInfo();
}

BrowserView::~BrowserView() = default;

void BrowserView::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    // Opening waits until the view is first shown, so a project opens at once.
    if (!m_player->source().videoId && m_session.project() && m_videos->count() > 0)
        onVideoChosen(std::max(0, m_videos->currentIndex()));
}

void BrowserView::reloadVideos()
{
    const qint64 current = currentVideoId();
    const QSignalBlocker block(m_videos);
    m_videos->clear();
    db::Project* project = m_session.project();
    if (!project)
        return;
    for (const db::VideoRecord& v : db::VideoRepository(project->connection()).list()) {
        m_videos->addItem(QStringLiteral("%1  (%2 frames)")
                              .arg(QString::fromStdString(v.code))
                              .arg(QLocale().toString(qint64(v.frameCount))),
                          qint64(v.id));
    }
    const int keep = m_videos->findData(current);
    if (keep >= 0)
        m_videos->setCurrentIndex(keep);
}

qint64 BrowserView::currentVideoId() const
{
    return m_player->source().videoId;
}

bool BrowserView::requestHeatmap()
{
    const qint64 frame = m_player->displayedFrame();
    const QImage& image = m_player->view()->image();
    if (frame < 0 || image.isNull())
        return false;
    Q_EMIT heatmapRequested(image, m_player->source().code, frame);
    return true;
}

void BrowserView::onVideoChosen(int index)
{
    const qint64 id = m_videos->itemData(index).toLongLong();
    if (id)
        openVideo(id);
}

bool BrowserView::openVideo(qint64 videoId, qint64 frame, qint64 trackId)
{
    db::Project* project = m_session.project();
    if (!project)
        return false;
    const std::optional<db::VideoRecord> video =
        db::VideoRepository(project->connection()).findById(videoId);
    if (!video)
        return false;
    const int index = m_videos->findData(videoId);
    if (index >= 0)
        m_videos->setCurrentIndex(index);
    const bool same = m_player->source().videoId == videoId && m_player->hasVideo();
    VideoSource source;
    source.videoId = videoId;
    source.code = QString::fromStdString(video->code);
    source.path = QString::fromStdString(project->resolvePath(video->path).string());
    source.indexCacheDir = QString::fromStdString((project->dataDir() / "video-index").string());
    source.proxyDir = QString::fromStdString(core::scrubProxyDir(project->dataDir()).string());
    m_pendingTrack = same ? 0 : trackId;
    m_player->openVideo(source, frame,
                        same ? AnnotationLoader{}
                             : projectAnnotationLoader(project->file(), project->dataDir(), videoId,
                                                       video->frameCount));
    if (same && trackId && m_player->annotations())
        m_player->highlightTrack(m_player->annotations()->rowOfTrackId(trackId));
    m_player->view()->setFocus();
    refreshInfo();
    return true;
}

void BrowserView::refreshInfo()
{
    if (!m_session.project()) {
        m_info->setText(tr("Open a project to browse its videos."));
        return;
    }
    if (m_videos->count() == 0) {
        m_info->setText(tr("No videos yet: handprobe import videos DIR --project FILE"));
        return;
    }
    QStringList parts;
    if (m_player->hasVideo()) {
        const core::VideoInfo& info = m_player->meta().info;
        parts << QStringLiteral("%1×%2").arg(info.width).arg(info.height)
              << tr("%1 fps").arg(info.fps, 0, 'f', 2) << QString::fromStdString(info.codec);
    }
    if (const auto& a = m_player->annotations()) {
        parts << (a->detections.empty()
                      ? tr("no detections")
                      : tr("%1 hands, %2 objects")
                            .arg(QLocale().toString(qint64(a->detections.handTotal())),
                                 QLocale().toString(qint64(a->detections.objectTotal()))))
              << tr("%n track(s)", nullptr, int(a->tracks.size()))
              << tr("%n narration(s)", nullptr, int(a->narrations.size()));
    }
    m_info->setText(parts.join(QStringLiteral(" · ")));
}

} // namespace hp::ui
