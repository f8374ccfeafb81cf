// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/heatmapcanvas.h"

#include <QLinearGradient>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace hp::ui {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr int kSwipeGrab = 6; ///< pixels either side of the split that start a drag
/// Layers are colour-mapped at most this size (a 1920x1080 map at 1024x576): more than a
/// canvas pane shows, and a style change on a 1080p map stays a few milliseconds.
constexpr int kMaxRenderSide = 1024;

} // namespace

HeatmapCanvas::HeatmapCanvas(QWidget* parent)
    : QWidget(parent)
{
    setMouseTracking(true);
    setMinimumSize(200, 150);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void HeatmapCanvas::setFrame(const QImage& frame)
{
    m_frame = frame;
    update();
}

void HeatmapCanvas::setHeatmap(int layer, const HeatmapImage& heat, const QString& caption)
{
    Layer& l = m_layers[std::size_t(std::clamp(layer, 0, 1))];
    l.heat = heat;
    l.display = shrinkHeatmap(heat, kMaxRenderSide);
    l.caption = caption;
    // A stretched scale follows map A (or B alone); a fixed one re-renders only this layer.
    if (m_stretch != Stretch::Fixed && (layer <= 0 || m_layers[0].display.isNull()))
        restretch();
    else
        renderLayer(std::clamp(layer, 0, 1));
    update();
}

void HeatmapCanvas::setOverlayStyle(const OverlayStyle& style)
{
    m_style = style;
    restretch();
    update();
}

void HeatmapCanvas::setStretch(Stretch stretch)
{
    m_stretch = stretch;
    restretch();
    update();
}

void HeatmapCanvas::restretch()
{
    // The displayed (shrunk) map: what is shown, and at most 1024 px a side to sort.
    const HeatmapImage& shown =
        m_layers[0].display.isNull() ? m_layers[1].display : m_layers[0].display;
    std::tie(m_style.minimum, m_style.maximum) = stretchRange(shown, m_stretch);
    renderLayer(0);
    renderLayer(1);
}

void HeatmapCanvas::setCompare(Compare mode)
{
    m_compare = mode;
    update();
}

void HeatmapCanvas::setSwipePosition(double fraction)
{
    m_swipe = std::clamp(fraction, 0.0, 1.0);
    update();
}

void HeatmapCanvas::renderLayer(int layer)
{
    Layer& l = m_layers[std::size_t(layer)];
    l.rendered = renderHeatmap(l.display, m_style);
}

QSize HeatmapCanvas::frameSize() const
{
    if (!m_frame.isNull())
        return m_frame.size();
    for (const Layer& l : m_layers)
        if (!l.heat.isNull())
            return {l.heat.width, l.heat.height};
    return {};
}

QRectF HeatmapCanvas::paneRect(int pane) const
{
    const QSize frame = frameSize();
    if (frame.isEmpty())
        return {};
    const bool twoPanes = m_compare == Compare::SideBySide;
    const double paneWidth = twoPanes ? width() / 2.0 : width();
    const double scale = std::min(paneWidth / frame.width(), double(height()) / frame.height());
    const QSizeF drawn(frame.width() * scale, frame.height() * scale);
    const double left = (twoPanes && pane == 1 ? paneWidth : 0) + (paneWidth - drawn.width()) / 2;
    return {QPointF(left, (height() - drawn.height()) / 2), drawn};
}

QPointF HeatmapCanvas::framePoint(QPointF pos, int* layer) const
{
    const QSize frame = frameSize();
    const int panes = m_compare == Compare::SideBySide ? 2 : 1;
    for (int pane = 0; pane < panes; ++pane) {
        const QRectF r = paneRect(pane);
        if (!r.contains(pos))
            continue;
        const QPointF p((pos.x() - r.left()) / r.width() * frame.width(),
                        (pos.y() - r.top()) / r.height() * frame.height());
        if (layer) {
            if (m_compare == Compare::SideBySide)
                *layer = pane;
            else if (m_compare == Compare::Swipe)
                *layer = p.x() < m_swipe * frame.width() ? 0 : 1;
            else
                *layer = 0;
        }
        return p;
    }
    if (layer)
        *layer = -1;
    return {};
}

double HeatmapCanvas::valueAt(int layer, QPointF point) const
{
    if (layer < 0 || layer > 1)
        return kNan;
    const HeatmapImage& heat = m_layers[std::size_t(layer)].heat;
    const QSize frame = frameSize();
    if (heat.isNull() || frame.isEmpty() || point.x() < 0 || point.y() < 0 ||
        point.x() >= frame.width() || point.y() >= frame.height())
        return kNan;
    // The heatmap is stretched over the frame: the same relative position.
    const int x = std::min(heat.width - 1, int(point.x() * heat.width / frame.width()));
    const int y = std::min(heat.height - 1, int(point.y() * heat.height / frame.height()));
    return heat.at(x, y);
}

void HeatmapCanvas::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.fillRect(rect(), palette().color(QPalette::Dark));
    const QSize frame = frameSize();
    if (frame.isEmpty()) {
        painter.setPen(palette().color(QPalette::BrightText));
        painter.drawText(rect(), Qt::AlignCenter,
                         tr("Open an image or a frame to overlay heatmaps"));
        return;
    }
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    const auto drawPane = [&](int pane, int layer, const QRectF& clip) {
        const QRectF r = paneRect(pane);
        painter.save();
        painter.setClipRect(clip.isNull() ? r : clip);
        if (m_frame.isNull())
            painter.fillRect(r, Qt::black);
        else
            painter.drawImage(r, m_frame);
        const Layer& l = m_layers[std::size_t(layer)];
        if (!l.rendered.isNull())
            painter.drawImage(r, l.rendered);
        painter.restore();
    };
    const auto caption = [&](const QRectF& r, const QString& text, Qt::Alignment align) {
        if (text.isEmpty())
            return;
        const QRectF box = r.adjusted(6, 6, -6, -6);
        painter.save();
        painter.setPen(Qt::NoPen);
        const QRectF bounds = painter.fontMetrics()
                                  .boundingRect(box.toRect(), int(align), text)
                                  .adjusted(-4, -2, 4, 2);
        painter.setBrush(QColor(0, 0, 0, 160));
        painter.drawRoundedRect(bounds, 3, 3);
        painter.setPen(Qt::white);
        painter.drawText(box, int(align), text);
        painter.restore();
    };
    switch (m_compare) {
    case Compare::Single:
        drawPane(0, 0, {});
        caption(paneRect(0), m_layers[0].caption, Qt::AlignLeft | Qt::AlignTop);
        break;
    case Compare::SideBySide:
        drawPane(0, 0, {});
        drawPane(1, 1, {});
        caption(paneRect(0), m_layers[0].caption, Qt::AlignLeft | Qt::AlignTop);
        caption(paneRect(1), m_layers[1].caption, Qt::AlignLeft | Qt::AlignTop);
        break;
    case Compare::Swipe: {
        const QRectF r = paneRect(0);
        const double split = r.left() + m_swipe * r.width();
        drawPane(0, 0, QRectF(r.topLeft(), QPointF(split, r.bottom())));
        drawPane(0, 1, QRectF(QPointF(split, r.top()), r.bottomRight()));
        painter.setPen(QPen(Qt::white, 2));
        painter.drawLine(QPointF(split, r.top()), QPointF(split, r.bottom()));
        painter.setBrush(Qt::white);
        painter.drawEllipse(QPointF(split, r.center().y()), 5, 5);
        caption(r, m_layers[0].caption, Qt::AlignLeft | Qt::AlignTop);
        caption(r, m_layers[1].caption, Qt::AlignRight | Qt::AlignTop);
        break;
    }
    }
    if (!m_layers[0].rendered.isNull() || !m_layers[1].rendered.isNull())
        paintColourBar(painter);
}

void HeatmapCanvas::paintColourBar(QPainter& painter)
{
    constexpr int kBarWidth = 100, kBarHeight = 8, kMargin = 6, kGap = 4;
    const auto label = [](double v) { return QString::number(v, 'g', 3); };
    const QString lo = label(m_style.minimum), hi = label(m_style.maximum);
    const QFontMetrics metrics = painter.fontMetrics();
    const int loWidth = metrics.horizontalAdvance(lo), hiWidth = metrics.horizontalAdvance(hi);
    const int h = std::max(metrics.height(), kBarHeight) + 4;
    const int w = loWidth + hiWidth + kBarWidth + 2 * kGap + 8;
    const QRect box(width() - kMargin - w, height() - kMargin - h, w, h);
    painter.save();
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(0, 0, 0, 160));
    painter.drawRoundedRect(box, 3, 3);
    QLinearGradient gradient(0, 0, 1, 0);
    gradient.setCoordinateMode(QGradient::ObjectMode);
    const auto& table = colormapTable(m_style.colormap);
    for (int i = 0; i <= 8; ++i)
        gradient.setColorAt(i / 8.0, QColor(table[std::size_t(i * 255 / 8)]));
    const QRect bar(box.left() + 4 + loWidth + kGap, box.center().y() - kBarHeight / 2, kBarWidth,
                    kBarHeight);
    painter.fillRect(bar, gradient);
    painter.setPen(Qt::white);
    painter.drawText(QRect(box.left() + 4, box.top(), loWidth, h), Qt::AlignVCenter, lo);
    painter.drawText(QRect(bar.right() + 1 + kGap, box.top(), hiWidth, h), Qt::AlignVCenter, hi);
    painter.restore();
}

void HeatmapCanvas::mousePressEvent(QMouseEvent* event)
{
    const QRectF r = paneRect(0);
    if (m_compare == Compare::Swipe && event->button() == Qt::LeftButton && !r.isEmpty() &&
        std::abs(event->position().x() - (r.left() + m_swipe * r.width())) <= kSwipeGrab) {
        m_dragging = true;
        return;
    }
    QWidget::mousePressEvent(event);
}

void HeatmapCanvas::mouseReleaseEvent(QMouseEvent* event)
{
    m_dragging = false;
    QWidget::mouseReleaseEvent(event);
}

void HeatmapCanvas::mouseMoveEvent(QMouseEvent* event)
{
    const QRectF r = paneRect(0);
    if (m_dragging && !r.isEmpty()) {
        setSwipePosition((event->position().x() - r.left()) / r.width());
        return;
    }
    int layer = -1;
    const QPointF point = framePoint(event->position(), &layer);
    const double value = valueAt(layer, point);
    if (layer >= 0) {
        QToolTip::showText(
            event->globalPosition().toPoint(),
            std::isnan(value)
                ? tr("(%1, %2): no value").arg(int(point.x())).arg(int(point.y()))
                : tr("(%1, %2): %3").arg(int(point.x())).arg(int(point.y())).arg(value, 0, 'f', 3),
            this);
        Q_EMIT hovered(point, layer, value);
    }
}

} // namespace hp::ui
