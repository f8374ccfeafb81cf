// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/videoview.h"

#include <QFontMetrics>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace hp::ui {
namespace {

constexpr double kMinScale = 1.0 / 16;
constexpr double kMaxScale = 32;

} // namespace

VideoView::VideoView(QWidget* parent)
    : QWidget(parent)
{
    setAttribute(Qt::WA_OpaquePaintEvent);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(160, 90);
    setMouseTracking(false);
    setToolTip(tr("Wheel: zoom · drag: pan · double-click: fit"));
}

void VideoView::setFrame(const QImage& image, qint64 frameIndex, const QSize& frameSize, bool proxy)
{
    const QSize size = frameSize.isEmpty() ? image.size() : frameSize;
    const bool newSize = size != m_frameSize;
    m_image = image;
    m_frameSize = size;
    m_proxy = proxy;
    m_frameIndex = frameIndex;
    m_unpainted = true;
    m_message.clear();
    if (newSize && !m_fit)
        clampCenter();
    update();
}

void VideoView::clear(const QString& message)
{
    m_image = QImage();
    m_frameSize = {};
    m_proxy = false;
    m_frameIndex = -1;
    m_unpainted = false;
    m_overlay = {};
    m_message = message;
    update();
}

void VideoView::setMessage(const QString& message)
{
    m_message = message;
    update();
}

void VideoView::setOverlay(const FrameOverlay& overlay)
{
    m_overlay = overlay;
    update();
}

void VideoView::setOverlayOptions(const OverlayOptions& options)
{
    if (options == m_options)
        return;
    m_options = options;
    update();
}

double VideoView::scale() const
{
    if (!m_fit || m_image.isNull())
        return m_scale;
    return std::min(double(width()) / m_frameSize.width(), double(height()) / m_frameSize.height());
}

QRectF VideoView::imageRect() const
{
    if (m_image.isNull())
        return {};
    const double s = scale();
    const QSizeF size(m_frameSize.width() * s, m_frameSize.height() * s);
    if (m_fit)
        return QRectF(QPointF((width() - size.width()) / 2, (height() - size.height()) / 2), size);
    return QRectF(QPointF(width() / 2.0 - m_center.x() * s, height() / 2.0 - m_center.y() * s),
                  size);
}

void VideoView::zoomFit()
{
    m_fit = true;
    update();
    Q_EMIT zoomChanged();
}

void VideoView::zoomActual()
{
    zoomBy(1.0 / scale(), QPointF(width() / 2.0, height() / 2.0));
}

void VideoView::zoomBy(double factor, const QPointF& anchor)
{
    if (m_image.isNull())
        return;
    const QRectF before = imageRect();
    const double s = scale();
    const double next = std::clamp(s * factor, kMinScale, kMaxScale);
    // The video point under the anchor stays under it.
    const QPointF videoPoint((anchor.x() - before.left()) / s, (anchor.y() - before.top()) / s);
    m_fit = false;
    m_scale = next;
    m_center = QPointF(videoPoint.x() - (anchor.x() - width() / 2.0) / next,
                       videoPoint.y() - (anchor.y() - height() / 2.0) / next);
    clampCenter();
    update();
    Q_EMIT zoomChanged();
}

void VideoView::clampCenter()
{
    if (m_image.isNull())
        return;
    m_center.setX(std::clamp(m_center.x(), 0.0, double(m_frameSize.width())));
    m_center.setY(std::clamp(m_center.y(), 0.0, double(m_frameSize.height())));
}

void VideoView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.fillRect(rect(), QColor(0x1f, 0x21, 0x24));
    if (!m_image.isNull()) {
        const QRectF target = imageRect();
        // Smooth when shrinking; sharp pixels when zoomed in, as a frame inspector should be
        // (a proxy is smooth always: its pixels are not the video's).
        painter.setRenderHint(QPainter::SmoothPixmapTransform, m_proxy || scale() < 1);
        painter.drawImage(target, m_image);
        if (m_overlay.detections.frameNumber == m_frameIndex + 1)
            paintOverlay(painter, target, QRectF(rect()).intersected(target), m_overlay, m_options);
    }
    if (m_proxy && !m_image.isNull()) {
        // Discreet: the picture is the exact frame, only its quality is lower.
        const QString text = tr("proxy");
        const QFontMetrics metrics(font());
        const QRect box(width() - metrics.horizontalAdvance(text) - 14, 6,
                        metrics.horizontalAdvance(text) + 8, metrics.height() + 2);
        painter.fillRect(box, QColor(0, 0, 0, 140));
        painter.setPen(QColor(0xd1, 0xd5, 0xdb));
        painter.drawText(box, Qt::AlignCenter, text);
    }
    if (!m_message.isEmpty()) {
        painter.setPen(QColor(0xe5, 0xe7, 0xeb));
        painter.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap,
                         m_message);
    }
    if (m_frameIndex >= 0 && m_unpainted) {
        m_unpainted = false;
        Q_EMIT framePainted(m_frameIndex);
    }
}

void VideoView::wheelEvent(QWheelEvent* event)
{
    const double steps = event->angleDelta().y() / 120.0;
    if (steps != 0)
        zoomBy(std::pow(1.25, steps), event->position());
    event->accept();
}

void VideoView::mousePressEvent(QMouseEvent* event)
{
    setFocus(Qt::MouseFocusReason);
    if (event->button() == Qt::LeftButton || event->button() == Qt::MiddleButton) {
        if (m_fit) {
            // Panning starts from what is shown, so the first drag does not jump.
            m_scale = scale();
            m_center = QPointF(m_frameSize.width() / 2.0, m_frameSize.height() / 2.0);
        }
        m_panning = true;
        m_panStart = event->position();
        m_panCenterStart = m_center;
        setCursor(Qt::ClosedHandCursor);
    }
}

void VideoView::mouseMoveEvent(QMouseEvent* event)
{
    if (!m_panning || m_image.isNull())
        return;
    const QPointF delta = event->position() - m_panStart;
    if (m_fit && delta.manhattanLength() < 4)
        return;
    m_fit = false;
    m_center = m_panCenterStart - delta / m_scale;
    clampCenter();
    update();
}

void VideoView::mouseReleaseEvent(QMouseEvent*)
{
    m_panning = false;
    unsetCursor();
}

void VideoView::mouseDoubleClickEvent(QMouseEvent*)
{
    zoomFit();
}

} // namespace hp::ui
