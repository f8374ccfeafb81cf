// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QImage>
#include <QWidget>

class QComboBox;
class QLabel;

namespace hp::ui {

class ProjectSession;
class VideoPlayer;

/// The researcher's first screen: one project video at a time in the VideoPlayer, with the
/// detection and track overlays and the timeline lanes (contact state per hand, object tracks,
/// narrations, annotated frames). A combo box picks the video; the project dock and the track
/// inspector open videos here too (openVideo). Reloads on projectOpened/projectClosed and when
/// "videos", "detections", "tracks", "narrations" or "labels" change. GUI thread only.
class BrowserView : public QWidget {
    Q_OBJECT
public:
    explicit BrowserView(ProjectSession& session, QWidget* parent = nullptr);
    ~BrowserView() override;

    /// Opens video `videoId` of the project at `frame`, highlighting track `trackId` (0:
    /// none) once the annotations are in. False when there is no such video.
    bool openVideo(qint64 videoId, qint64 frame = 0, qint64 trackId = 0);
    VideoPlayer* player() const noexcept { return m_player; }
    /// The videos.id shown, 0 when none.
    qint64 currentVideoId() const;
    /// Asks for the heatmaps of the frame on screen ("Heatmap of this frame", key H):
    /// emits heatmapRequested. False when no frame is shown.
    bool requestHeatmap();

Q_SIGNALS:
    /// The user wants heatmaps of frame `frame` (0-based) of video `videoCode`, whose
    /// full-resolution picture is `image`.
    void heatmapRequested(const QImage& image, const QString& videoCode, qint64 frame);

protected:
    void showEvent(QShowEvent* event) override;

private:
    void reloadVideos();
    void onVideoChosen(int index);
    void refreshInfo();

    ProjectSession& m_session;
    QComboBox* m_videos;
    QLabel* m_info;
    VideoPlayer* m_player;
    qint64 m_pendingTrack = 0;
};

} // namespace hp::ui
