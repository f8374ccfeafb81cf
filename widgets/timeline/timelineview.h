// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/timeline/timelinelanes.h"

#include <QWidget>

#include <memory>

class QScrollBar;

namespace hp::ui {

class VideoAnnotations;

/// The timeline under the video: a time ruler, the playhead and the lanes of TimelineLanes
/// (contact state per hand, object tracks, narrations, annotated frames). It scales from the
/// whole video down to ~24 pixels a frame (wheel about the cursor; Shift+wheel or the scroll
/// bar pans) and stays smooth on hour-long videos because each paint draws only the spans in
/// view (binary search per lane row; spans thinner than a pixel collapse into one column).
///
/// Click or drag on the ruler or a lane scrubs (seekRequested for each position); a click on a
/// track span selects it (trackClicked). During playback the view follows the playhead.
/// GUI thread only.
class TimelineView : public QWidget {
    Q_OBJECT
public:
    explicit TimelineView(QWidget* parent = nullptr);
    ~TimelineView() override;

    /// Shows `lanes` (for a video of lanes.frameCount frames, at `fps` for the ruler's times)
    /// and the whole video. `annotations` supplies the texts of tracks and narrations and must
    /// outlive the view's use of it (until the next setLanes/clear).
    void setLanes(TimelineLanes lanes, double fps,
                  std::shared_ptr<const VideoAnnotations> annotations);
    /// Replaces the spans, keeping the visible range (a new contact threshold).
    void updateLanes(TimelineLanes lanes);
    void clear();
    const TimelineLanes& lanes() const noexcept { return m_lanes; }

    void setPosition(qint64 frame);
    qint64 position() const noexcept { return m_position; }
    /// The highlighted track, by row in VideoAnnotations::tracks (-1: none).
    void setSelectedTrack(int row);
    int selectedTrack() const noexcept { return m_selectedTrack; }
    /// Keeps the playhead in view when it moves (on during playback).
    void setFollowPlayhead(bool follow) { m_follow = follow; }

    /// Visible frame range [first, first + count).
    double visibleStart() const noexcept { return m_viewStart; }
    double visibleFrames() const noexcept { return m_viewFrames; }
    /// Shows frames [first, first + count) (clamped to the video and the zoom limits).
    void setVisibleRange(double first, double count);
    /// Zooms by `factor` (> 1 zooms in) keeping the frame under widget x `anchorX` in place.
    void zoomBy(double factor, double anchorX);
    void showAll();

    /// The frame under widget x, clamped to the video.
    qint64 frameAt(double x) const;
    /// Widget x of the left edge of frame `frame`.
    double xOf(double frame) const;
    /// The widget rectangle of lane `lane` row `row` (for tests and hit tests).
    QRectF rowRect(int lane, int row) const;
    int laneCount() const noexcept { return int(m_lanes.lanes.size()); }

    /// Spans drawn by the last paint (after culling and pixel merging), for tests and benches.
    int lastPaintedSpans() const noexcept { return m_paintedSpans; }

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

Q_SIGNALS:
    void seekRequested(qint64 frame);
    /// A click on a track span: its row in VideoAnnotations::tracks.
    void trackClicked(int row);
    /// A scrub drag started / ended (the browser pauses playback while scrubbing).
    void scrubStarted();
    void scrubFinished();

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    bool event(QEvent* event) override;

private:
    struct Hit {
        int lane = -1;
        int row = -1;
        const LaneSpan* span = nullptr;
    };
    Hit hitTest(const QPointF& point) const;
    QString toolTipAt(const QPointF& point) const;
    int rowHeight(const TimelineLane& lane) const;
    double laneLeft() const;
    double laneWidth() const;
    double minVisibleFrames() const;
    void paintRuler(QPainter& painter, const QRectF& area);
    void paintLane(QPainter& painter, const TimelineLane& lane, int laneIndex);
    void syncScrollBar();
    void layoutScrollBar();
    int contentHeight() const;

    TimelineLanes m_lanes;
    std::shared_ptr<const VideoAnnotations> m_annotations;
    double m_fps = 30;
    qint64 m_position = 0;
    int m_selectedTrack = -1;
    double m_viewStart = 0;
    double m_viewFrames = 1;
    bool m_follow = false;
    bool m_scrubbing = false;
    int m_paintedSpans = 0;
    QScrollBar* m_scroll;
};

} // namespace hp::ui
