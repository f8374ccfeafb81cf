// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/timeline/timelineview.h"

#include "core/geom/detections.h"
#include "widgets/video/overlaypainter.h"
#include "widgets/video/videoannotations.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollBar>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace hp::ui {
namespace {

constexpr int kRulerHeight = 22;
constexpr int kLabelWidth = 92;
constexpr int kLaneGap = 3;
constexpr int kScrollHeight = 12;
/// The deepest zoom: this many pixels a frame.
constexpr double kMaxPixelsPerFrame = 24;
/// Ruler labels are at least this far apart.
constexpr double kMinLabelSpacing = 90;

QString formatTime(double seconds, bool fine)
{
    const qint64 total = qint64(std::floor(seconds));
    const int h = int(total / 3600);
    const int m = int(total / 60 % 60);
    const double s = seconds - double(total - total % 60);
    QString text = fine ? QStringLiteral("%1").arg(s, 6, 'f', 3, QLatin1Char('0'))
                        : QStringLiteral("%1").arg(int(std::floor(s)), 2, 10, QLatin1Char('0'));
    text = QStringLiteral("%1:%2").arg(m, 2, 10, QLatin1Char('0')).arg(text);
    return h ? QStringLiteral("%1:%2").arg(h).arg(text) : text;
}

QColor narrationColor(int row)
{
    return row % 2 ? QColor(0x0e, 0x74, 0x90) : QColor(0x15, 0x80, 0x3d);
}

QColor markColor(int kind)
{
    return kind == int(FrameMark::Kind::Roi) ? QColor(0x7c, 0x3a, 0xed) : QColor(0x05, 0x96, 0x69);
}

} // namespace

TimelineView::TimelineView(QWidget* parent)
    : QWidget(parent)
    , m_scroll(new QScrollBar(Qt::Horizontal, this))
{
    setMouseTracking(true);
    setFocusPolicy(Qt::NoFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    m_scroll->setFocusPolicy(Qt::NoFocus);
    connect(m_scroll, &QScrollBar::valueChanged, this, [this](int value) {
        if (std::abs(value - m_viewStart) >= 1) {
            m_viewStart = value;
            update();
        }
    });
    clear();
}

TimelineView::~TimelineView() = default;

void TimelineView::setLanes(TimelineLanes lanes, double fps,
                            std::shared_ptr<const VideoAnnotations> annotations)
{
    m_lanes = std::move(lanes);
    m_annotations = std::move(annotations);
    m_fps = fps > 0 ? fps : 30;
    m_selectedTrack = -1;
    m_position = 0;
    showAll();
    updateGeometry();
    layoutScrollBar();
}

void TimelineView::updateLanes(TimelineLanes lanes)
{
    m_lanes = std::move(lanes);
    updateGeometry();
    layoutScrollBar();
    update();
}

void TimelineView::clear()
{
    TimelineLanes empty;
    for (auto kind :
         {TimelineLane::Kind::LeftHand, TimelineLane::Kind::RightHand, TimelineLane::Kind::Tracks,
          TimelineLane::Kind::Narrations, TimelineLane::Kind::Marks})
        empty.lanes.push_back({kind, {}, {{}}});
    setLanes(std::move(empty), 30, nullptr);
}

void TimelineView::setPosition(qint64 frame)
{
    if (frame == m_position)
        return;
    m_position = frame;
    if (m_follow && (frame < m_viewStart || frame >= m_viewStart + m_viewFrames))
        setVisibleRange(frame - m_viewFrames * 0.1, m_viewFrames);
    update();
}

void TimelineView::setSelectedTrack(int row)
{
    if (row == m_selectedTrack)
        return;
    m_selectedTrack = row;
    update();
}

double TimelineView::laneLeft() const
{
    return kLabelWidth;
}

double TimelineView::laneWidth() const
{
    return std::max(1.0, double(width()) - kLabelWidth - 4);
}

double TimelineView::minVisibleFrames() const
{
    return std::min<double>(std::max(1, m_lanes.frameCount), laneWidth() / kMaxPixelsPerFrame);
}

void TimelineView::setVisibleRange(double first, double count)
{
    const double total = std::max(1, m_lanes.frameCount);
    count = std::clamp(count, std::max(1.0, minVisibleFrames()), total);
    first = std::clamp(first, 0.0, total - count);
    m_viewStart = first;
    m_viewFrames = count;
    syncScrollBar();
    update();
}

void TimelineView::zoomBy(double factor, double anchorX)
{
    const double anchorFrame = m_viewStart + (anchorX - laneLeft()) / laneWidth() * m_viewFrames;
    const double count = m_viewFrames / factor;
    const double clamped = std::clamp(count, std::max(1.0, minVisibleFrames()),
                                      double(std::max(1, m_lanes.frameCount)));
    setVisibleRange(anchorFrame - (anchorX - laneLeft()) / laneWidth() * clamped, clamped);
}

void TimelineView::showAll()
{
    setVisibleRange(0, std::max(1, m_lanes.frameCount));
}

qint64 TimelineView::frameAt(double x) const
{
    const double f = m_viewStart + (x - laneLeft()) / laneWidth() * m_viewFrames;
    return std::clamp<qint64>(qint64(std::floor(f)), 0, std::max(0, m_lanes.frameCount - 1));
}

double TimelineView::xOf(double frame) const
{
    return laneLeft() + (frame - m_viewStart) / m_viewFrames * laneWidth();
}

int TimelineView::rowHeight(const TimelineLane& lane) const
{
    switch (lane.kind) {
    case TimelineLane::Kind::LeftHand:
    case TimelineLane::Kind::RightHand:
        return 14;
    case TimelineLane::Kind::Tracks:
        return 13;
    case TimelineLane::Kind::Narrations:
        return 17;
    case TimelineLane::Kind::Marks:
        return 12;
    }
    return 12;
}

QRectF TimelineView::rowRect(int lane, int row) const
{
    double y = kRulerHeight + kLaneGap;
    for (int i = 0; i < lane; ++i)
        y += rowHeight(m_lanes.lanes[std::size_t(i)]) *
                 double(m_lanes.lanes[std::size_t(i)].rows.size()) +
             kLaneGap;
    const double h = rowHeight(m_lanes.lanes[std::size_t(lane)]);
    return QRectF(laneLeft(), y + row * h, laneWidth(), h - 1);
}

int TimelineView::contentHeight() const
{
    int h = kRulerHeight + kLaneGap;
    for (const TimelineLane& lane : m_lanes.lanes)
        h += rowHeight(lane) * int(lane.rows.size()) + kLaneGap;
    return h;
}

QSize TimelineView::sizeHint() const
{
    return {800, contentHeight() + kScrollHeight + 2};
}

QSize TimelineView::minimumSizeHint() const
{
    return {300, contentHeight() + kScrollHeight + 2};
}

void TimelineView::syncScrollBar()
{
    const QSignalBlocker block(m_scroll);
    const int total = std::max(1, m_lanes.frameCount);
    m_scroll->setRange(0, std::max(0, int(std::ceil(total - m_viewFrames))));
    m_scroll->setPageStep(std::max(1, int(m_viewFrames)));
    m_scroll->setSingleStep(std::max(1, int(m_viewFrames / 20)));
    m_scroll->setValue(int(std::lround(m_viewStart)));
}

void TimelineView::layoutScrollBar()
{
    m_scroll->setGeometry(int(laneLeft()), height() - kScrollHeight, int(laneWidth()),
                          kScrollHeight);
}

void TimelineView::resizeEvent(QResizeEvent*)
{
    layoutScrollBar();
    setVisibleRange(m_viewStart, m_viewFrames);
}

void TimelineView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    m_paintedSpans = 0;
    paintRuler(painter, QRectF(0, 0, width(), kRulerHeight));
    for (int i = 0; i < laneCount(); ++i)
        paintLane(painter, m_lanes.lanes[std::size_t(i)], i);

    if (m_lanes.frameCount > 0) {
        // Playhead: a line at the frame's left edge, or a band once frames are wide.
        const double x0 = xOf(double(m_position));
        const double x1 = xOf(double(m_position + 1));
        const QColor red(0xdc, 0x26, 0x26);
        const double bottom = contentHeight();
        if (x1 - x0 >= 4)
            painter.fillRect(QRectF(x0, 0, x1 - x0, bottom), QColor(0xdc, 0x26, 0x26, 60));
        painter.setPen(QPen(red, 2));
        painter.drawLine(QPointF(x0, 0), QPointF(x0, bottom));
    }
}

void TimelineView::paintRuler(QPainter& painter, const QRectF& area)
{
    painter.fillRect(area, palette().base());
    painter.setPen(palette().color(QPalette::Mid));
    painter.drawLine(area.bottomLeft(), area.bottomRight());
    if (m_lanes.frameCount <= 0)
        return;
    const double pixelsPerFrame = laneWidth() / m_viewFrames;
    // Tick step: frames when zoomed in to frames, else a round number of seconds.
    static const double kSteps[] = {0.1, 0.2, 0.5, 1,   2,   5,    10,   15,  30,
                                    60,  120, 300, 600, 900, 1800, 3600, 7200};
    double stepFrames = 0;
    bool inFrames = false;
    for (double frames : {1.0, 2.0, 5.0, 10.0}) {
        if (frames * pixelsPerFrame >= kMinLabelSpacing && frames < m_fps * 0.1) {
            stepFrames = frames;
            inFrames = true;
            break;
        }
    }
    if (!inFrames) {
        stepFrames = kSteps[std::size(kSteps) - 1] * m_fps;
        for (double seconds : kSteps)
            if (seconds * m_fps * pixelsPerFrame >= kMinLabelSpacing) {
                stepFrames = seconds * m_fps;
                break;
            }
    }
    QFont font = painter.font();
    font.setPixelSize(10);
    painter.setFont(font);
    const double first = std::floor(m_viewStart / stepFrames) * stepFrames;
    const double end = m_viewStart + m_viewFrames;
    const bool fine = !inFrames && stepFrames / m_fps < 1;
    painter.save();
    painter.setClipRect(QRectF(laneLeft(), area.top(), laneWidth(), area.height()));
    for (double f = first; f <= end; f += stepFrames) {
        const double x = xOf(std::round(f));
        painter.setPen(palette().color(QPalette::Mid));
        painter.drawLine(QPointF(x, area.bottom() - 6), QPointF(x, area.bottom()));
        // Minor ticks at a fifth of the step.
        for (int k = 1; k < 5; ++k) {
            const double xm = xOf(f + stepFrames * k / 5);
            painter.drawLine(QPointF(xm, area.bottom() - 3), QPointF(xm, area.bottom()));
        }
        painter.setPen(palette().color(QPalette::Text));
        const QString label = inFrames ? QString::number(qint64(std::llround(f)))
                                       : formatTime(std::round(f) / m_fps, fine);
        painter.drawText(QRectF(x + 3, area.top(), kMinLabelSpacing, area.height() - 5),
                         Qt::AlignLeft | Qt::AlignVCenter, label);
    }
    painter.restore();
    painter.setPen(palette().color(QPalette::Text));
    painter.drawText(QRectF(6, area.top(), kLabelWidth - 8, area.height()),
                     Qt::AlignLeft | Qt::AlignVCenter, inFrames ? tr("frame") : tr("time"));
}

void TimelineView::paintLane(QPainter& painter, const TimelineLane& lane, int laneIndex)
{
    if (lane.rows.empty())
        return;
    const QRectF first = rowRect(laneIndex, 0);
    const QRectF whole(first.left(), first.top(), first.width(),
                       rowHeight(lane) * double(lane.rows.size()) - 1);
    painter.fillRect(QRectF(0, whole.top(), width(), whole.height()),
                     laneIndex % 2 ? palette().alternateBase() : palette().base());
    QFont font = painter.font();
    font.setPixelSize(10);
    painter.setFont(font);
    painter.setPen(palette().color(QPalette::Text));
    painter.drawText(QRectF(6, whole.top(), kLabelWidth - 8, std::min(whole.height(), 16.0)),
                     Qt::AlignLeft | Qt::AlignVCenter, lane.title);

    painter.save();
    painter.setClipRect(whole);
    const double viewEnd = m_viewStart + m_viewFrames;
    const QFontMetricsF metrics(font);
    for (std::size_t r = 0; r < lane.rows.size(); ++r) {
        const std::vector<LaneSpan>& spans = lane.rows[r];
        const QRectF row = rowRect(laneIndex, int(r));
        double lastColumn = -1e9; // the last pixel column a sub-pixel span filled
        for (std::size_t i = lane.firstEndingAfter(r, m_viewStart);
             i < spans.size() && spans[i].start < viewEnd; ++i) {
            const LaneSpan& span = spans[i];
            double x0 = xOf(span.start);
            double x1 = xOf(span.end);
            if (x1 - x0 < 1) {
                const double column = std::floor(x0);
                if (column <= lastColumn)
                    continue; // this pixel already shows a span
                lastColumn = column;
                x0 = column;
                x1 = column + 1;
            } else {
                lastColumn = std::floor(x1) - 1;
            }
            x0 = std::max(x0, row.left() - 2);
            x1 = std::min(x1, row.right() + 2);
            const QRectF box(x0, row.top() + 1, x1 - x0, row.height() - 1);
            ++m_paintedSpans;
            switch (lane.kind) {
            case TimelineLane::Kind::LeftHand:
            case TimelineLane::Kind::RightHand:
                painter.fillRect(box, contactColor(core::HandState(span.value)));
                break;
            case TimelineLane::Kind::Tracks: {
                const bool selected = span.ref == m_selectedTrack;
                const QColor c = selected ? trackColor().darker(130) : trackColor().lighter(125);
                painter.fillRect(box, c);
                if (selected) {
                    painter.setPen(QPen(Qt::black, 1));
                    painter.drawRect(box.adjusted(0, 0, -1, -1));
                }
                const QString text = QStringLiteral("#%1").arg(span.value);
                if (box.width() > metrics.horizontalAdvance(text) + 4) {
                    painter.setPen(selected ? Qt::white : Qt::black);
                    painter.drawText(box.adjusted(2, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter,
                                     text);
                }
                break;
            }
            case TimelineLane::Kind::Narrations: {
                painter.fillRect(box, narrationColor(int(r)));
                if (m_annotations && box.width() > 16 && span.ref >= 0 &&
                    span.ref < int(m_annotations->narrations.size())) {
                    const NarrationSpan& n = m_annotations->narrations[std::size_t(span.ref)];
                    const QString text = n.verb.isEmpty() && n.noun.isEmpty()
                                             ? n.narration
                                             : QStringLiteral("%1 %2").arg(n.verb, n.noun);
                    painter.setPen(Qt::white);
                    painter.drawText(box.adjusted(3, 0, -2, 0), Qt::AlignLeft | Qt::AlignVCenter,
                                     metrics.elidedText(text, Qt::ElideRight, box.width() - 5));
                }
                break;
            }
            case TimelineLane::Kind::Marks: {
                QRectF tick = box;
                if (tick.width() < 3)
                    tick = QRectF(box.center().x() - 1.5, box.top(), 3, box.height());
                painter.fillRect(tick, markColor(span.value));
                break;
            }
            }
        }
    }
    painter.restore();
}

TimelineView::Hit TimelineView::hitTest(const QPointF& point) const
{
    Hit hit;
    if (point.x() < laneLeft())
        return hit;
    const double frame = m_viewStart + (point.x() - laneLeft()) / laneWidth() * m_viewFrames;
    // A thin span is hard to hit: accept a couple of pixels around it.
    const double slack = 2.0 * m_viewFrames / laneWidth();
    for (int l = 0; l < laneCount(); ++l) {
        const TimelineLane& lane = m_lanes.lanes[std::size_t(l)];
        for (int r = 0; r < int(lane.rows.size()); ++r) {
            if (!rowRect(l, r).adjusted(-1e9, 0, 1e9, 1).contains(point))
                continue;
            hit.lane = l;
            hit.row = r;
            hit.span = lane.spanAt(std::size_t(r), frame);
            if (!hit.span && slack > 0) {
                hit.span = lane.spanAt(std::size_t(r), frame - slack);
                if (!hit.span)
                    hit.span = lane.spanAt(std::size_t(r), frame + slack);
            }
            return hit;
        }
    }
    return hit;
}

QString TimelineView::toolTipAt(const QPointF& point) const
{
    const Hit hit = hitTest(point);
    if (!hit.span)
        return {};
    const TimelineLane& lane = m_lanes.lanes[std::size_t(hit.lane)];
    const LaneSpan& s = *hit.span;
    const QString range = tr("frames %1–%2 (%3 s)")
                              .arg(s.start)
                              .arg(s.end - 1)
                              .arg((s.end - s.start) / m_fps, 0, 'f', 2);
    switch (lane.kind) {
    case TimelineLane::Kind::LeftHand:
    case TimelineLane::Kind::RightHand:
        return QStringLiteral("%1: %2, %3")
            .arg(lane.title, contactLabel(core::HandState(s.value)), range);
    case TimelineLane::Kind::Tracks:
        if (m_annotations && s.ref >= 0 && s.ref < int(m_annotations->tracks.size())) {
            const TrackSpan& t = m_annotations->tracks[std::size_t(s.ref)];
            return tr("Track #%1: frames %2–%3, %4 entries (click to select)")
                .arg(t.trackIndex)
                .arg(t.startFrame)
                .arg(t.endFrame)
                .arg(t.entries.size());
        }
        return tr("Track #%1, %2").arg(s.value).arg(range);
    case TimelineLane::Kind::Narrations:
        if (m_annotations && s.ref >= 0 && s.ref < int(m_annotations->narrations.size())) {
            const NarrationSpan& n = m_annotations->narrations[std::size_t(s.ref)];
            return QStringLiteral("%1 — %2 / %3, %4").arg(n.narration, n.verb, n.noun, range);
        }
        return range;
    case TimelineLane::Kind::Marks:
        if (m_annotations && s.ref >= 0 && s.ref < int(m_annotations->marks.size()))
            return tr("Frame %1: %2")
                .arg(s.start)
                .arg(m_annotations->marks[std::size_t(s.ref)].label);
        return range;
    }
    return {};
}

bool TimelineView::event(QEvent* event)
{
    if (event->type() == QEvent::ToolTip) {
        auto* help = static_cast<QHelpEvent*>(event);
        const QString text = toolTipAt(help->pos());
        if (text.isEmpty())
            QToolTip::hideText();
        else
            QToolTip::showText(help->globalPos(), text, this);
        return true;
    }
    return QWidget::event(event);
}

void TimelineView::wheelEvent(QWheelEvent* event)
{
    const QPoint delta = event->angleDelta();
    if (event->modifiers() & Qt::ShiftModifier || std::abs(delta.x()) > std::abs(delta.y())) {
        const int d = std::abs(delta.x()) > std::abs(delta.y()) ? delta.x() : delta.y();
        setVisibleRange(m_viewStart - d / 120.0 * m_viewFrames * 0.1, m_viewFrames);
    } else if (delta.y() != 0) {
        zoomBy(std::pow(1.25, delta.y() / 120.0), event->position().x());
    }
    event->accept();
}

void TimelineView::mousePressEvent(QMouseEvent* event)
{
    if (event->button() != Qt::LeftButton || m_lanes.frameCount <= 0 ||
        event->position().x() < laneLeft())
        return;
    const Hit hit = hitTest(event->position());
    if (hit.span && m_lanes.lanes[std::size_t(hit.lane)].kind == TimelineLane::Kind::Tracks &&
        hit.span->ref >= 0) {
        setSelectedTrack(hit.span->ref);
        Q_EMIT trackClicked(hit.span->ref);
        return;
    }
    m_scrubbing = true;
    Q_EMIT scrubStarted();
    Q_EMIT seekRequested(frameAt(event->position().x()));
}

void TimelineView::mouseMoveEvent(QMouseEvent* event)
{
    if (!m_scrubbing)
        return;
    // Past the ends, the view scrolls so a drag can reach every frame of a zoomed-in video.
    const double x = event->position().x();
    if (x < laneLeft())
        setVisibleRange(m_viewStart - m_viewFrames * 0.02, m_viewFrames);
    else if (x > laneLeft() + laneWidth())
        setVisibleRange(m_viewStart + m_viewFrames * 0.02, m_viewFrames);
    Q_EMIT seekRequested(frameAt(x));
}

void TimelineView::mouseReleaseEvent(QMouseEvent* event)
{
    if (!m_scrubbing || event->button() != Qt::LeftButton)
        return;
    m_scrubbing = false;
    Q_EMIT scrubFinished();
}

} // namespace hp::ui
