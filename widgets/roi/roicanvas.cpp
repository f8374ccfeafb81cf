// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/roi/roicanvas.h"

#include "core/roi/roiediting.h"
#include "core/roi/roiraster.h"

#include <opencv2/core.hpp>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include <algorithm>
#include <array>
#include <cmath>

namespace hp::ui {
namespace {

constexpr double kMinZoom = 0.05;
constexpr double kMaxZoom = 32;
/// A brush stroke keeps a point when the cursor moved this far (frame pixels).
constexpr double kStrokeStep = 2;

QColor categoryColor(const core::RoiRegion& r, double alpha)
{
    const std::uint32_t rgb = core::roiCategoryColor(r.category, r.shape == core::RoiShape::Hand);
    QColor c(int(rgb >> 16 & 0xff), int(rgb >> 8 & 0xff), int(rgb & 0xff));
    c.setAlphaF(float(alpha));
    return c;
}

QPointF qpoint(core::Vec2 v)
{
    return {v.x, v.y};
}

} // namespace

QImage importedRasterOverlay(const cv::Mat& flags)
{
    if (flags.empty() || flags.type() != CV_8UC1)
        return {};
    // One colour per flag combination: the lowest category wins, then hands.
    std::array<QRgb, 256> colour{};
    for (int f = 0; f < 256; ++f) {
        std::uint32_t rgb = 0;
        bool shown = false;
        for (int c = 1; c <= 4 && !shown; ++c)
            if (f & core::roiCategoryBit(c)) {
                rgb = core::roiCategoryColor(c);
                shown = true;
            }
        if (!shown && (f & core::kRoiHandBit)) {
            rgb = core::roiCategoryColor(0, true);
            shown = true;
        }
        colour[std::size_t(f)] =
            shown ? qRgba(int(rgb >> 16 & 0xff), int(rgb >> 8 & 0xff), int(rgb & 0xff), 255)
                  : qRgba(0, 0, 0, 0);
    }
    QImage out(flags.cols, flags.rows, QImage::Format_ARGB32);
    for (int y = 0; y < flags.rows; ++y) {
        const std::uint8_t* in = flags.ptr<std::uint8_t>(y);
        auto* line = reinterpret_cast<QRgb*>(out.scanLine(y));
        for (int x = 0; x < flags.cols; ++x)
            line[x] = colour[in[x]];
    }
    return out;
}

RoiCanvas::RoiCanvas(QWidget* parent)
    : QWidget(parent)
{
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(320, 180);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void RoiCanvas::setFrame(const QImage& image, QSize size)
{
    m_image = image;
    m_imported = QImage();
    m_size = image.isNull() ? size : image.size();
    m_pending.clear();
    m_drag.reset();
    m_selected = -1;
    fit();
}

void RoiCanvas::setImportedMasks(const QImage& overlay)
{
    m_imported = overlay;
    update();
}

void RoiCanvas::setRegions(std::vector<core::RoiRegion> regions)
{
    m_regions = std::move(regions);
    if (m_selected >= int(m_regions.size()))
        m_selected = -1;
    update();
}

void RoiCanvas::setTool(Tool tool)
{
    m_tool = tool;
    m_pending.clear();
    m_drag.reset();
    setCursor(tool == Tool::Select ? Qt::ArrowCursor : Qt::CrossCursor);
    update();
}

void RoiCanvas::setCategory(int category)
{
    m_category = std::clamp(category, 1, core::kRoiCategoryCount);
    update();
}

void RoiCanvas::setAction(const QString& action)
{
    m_action = action.toStdString();
}

void RoiCanvas::setStrokeWidth(double width)
{
    m_width = std::clamp(width, 1.0, core::kRoiMaxWidth);
    update();
}

void RoiCanvas::setOpacity(double opacity)
{
    m_opacity = std::clamp(opacity, 0.0, 1.0);
    update();
}

void RoiCanvas::setLayer(const QString& action)
{
    m_layer = action.toStdString();
    update();
}

void RoiCanvas::setSelectedRegion(int index)
{
    m_selected = index >= 0 && index < int(m_regions.size()) ? index : -1;
    update();
}

QPointF RoiCanvas::toFrame(QPointF p) const
{
    return (p - m_offset) / m_zoom;
}

QPointF RoiCanvas::toWidget(QPointF frame) const
{
    return frame * m_zoom + m_offset;
}

void RoiCanvas::setZoom(double zoom, QPointF anchor)
{
    const QPointF at = toFrame(anchor);
    m_zoom = std::clamp(zoom, kMinZoom, kMaxZoom);
    m_offset = anchor - at * m_zoom;
    m_fitted = false;
    update();
}

void RoiCanvas::fit()
{
    if (m_size.isEmpty() || width() <= 0 || height() <= 0)
        return;
    m_zoom = std::min(double(width()) / m_size.width(), double(height()) / m_size.height());
    m_offset =
        QPointF((width() - m_size.width() * m_zoom) / 2, (height() - m_size.height() * m_zoom) / 2);
    m_fitted = true;
    update();
}

core::Vec2 RoiCanvas::framePoint(QPointF widget) const
{
    const QPointF f = toFrame(widget);
    return {f.x(), f.y()};
}

double RoiCanvas::frameRadius() const
{
    return kSnapPixels / m_zoom;
}

bool RoiCanvas::visible(const core::RoiRegion& r) const
{
    return m_layer.empty() || r.shape == core::RoiShape::Hand || r.action == m_layer;
}

std::vector<core::RoiRegion> RoiCanvas::visibleRegions(std::vector<int>& indices) const
{
    std::vector<core::RoiRegion> out;
    indices.clear();
    for (std::size_t k = 0; k < m_regions.size(); ++k)
        if (visible(m_regions[k])) {
            out.push_back(m_regions[k]);
            indices.push_back(int(k));
        }
    return out;
}

core::Vec2 RoiCanvas::snapped(QPointF widget) const
{
    std::vector<int> indices;
    std::vector<core::RoiRegion> shown = visibleRegions(indices);
    if (!m_pending.empty()) {
        // The outline in progress attracts too (its first vertex closes it).
        core::RoiRegion pending;
        pending.shape = core::RoiShape::Polyline;
        pending.points = m_pending;
        shown.push_back(pending);
    }
    return core::snapToVertex(shown, framePoint(widget), frameRadius());
}

core::RoiRegion RoiCanvas::pendingRegion() const
{
    core::RoiRegion r;
    switch (m_tool) {
    case Tool::Polyline:
        r.shape = core::RoiShape::Polyline;
        break;
    case Tool::Hand:
        r.shape = core::RoiShape::Hand;
        break;
    case Tool::Brush:
    case Tool::Eraser:
        r.shape = core::RoiShape::Brush;
        r.erase = m_tool == Tool::Eraser;
        break;
    default:
        r.shape = core::RoiShape::Polygon;
        break;
    }
    r.category = r.shape == core::RoiShape::Hand ? core::kRoiNoCategory : m_category;
    r.action = r.shape == core::RoiShape::Hand ? std::string() : m_action;
    r.width = m_width;
    r.points = m_pending;
    return r;
}

bool RoiCanvas::finishPending()
{
    if (m_tool != Tool::Polygon && m_tool != Tool::Polyline && m_tool != Tool::Hand)
        return false;
    const core::RoiRegion r = pendingRegion();
    if (r.points.size() < core::minimumPoints(r.shape))
        return false;
    m_pending.clear();
    update();
    Q_EMIT regionDrawn(r);
    return true;
}

void RoiCanvas::cancelPending()
{
    m_pending.clear();
    m_stroking = false;
    update();
}

void RoiCanvas::mousePressEvent(QMouseEvent* event)
{
    const QPointF pos = event->position();
    m_hover = pos;
    if (event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && m_space)) {
        m_panFrom = pos;
        return;
    }
    if (event->button() != Qt::LeftButton)
        return;
    switch (m_tool) {
    case Tool::Polygon:
    case Tool::Hand:
    case Tool::Polyline: {
        const core::Vec2 p = snapped(pos);
        // A click on the first vertex closes an outline.
        if (m_tool != Tool::Polyline && m_pending.size() >= 3 && p == m_pending.front()) {
            finishPending();
            return;
        }
        if (m_pending.empty() || !(p == m_pending.back()))
            m_pending.push_back(p);
        break;
    }
    case Tool::Brush:
    case Tool::Eraser:
        m_stroking = true;
        m_pending = {framePoint(pos)};
        break;
    case Tool::Select: {
        std::vector<int> indices;
        const auto shown = visibleRegions(indices);
        if (const auto hit = core::nearestVertex(shown, framePoint(pos), frameRadius())) {
            const int region = indices[hit->region];
            m_drag = Drag{region, hit->vertex, m_regions[std::size_t(region)]};
            setSelectedRegion(region);
        } else {
            const auto at = core::regionAt(shown, framePoint(pos));
            setSelectedRegion(at ? indices[*at] : -1);
        }
        Q_EMIT selectionChanged(m_selected);
        break;
    }
    }
    update();
}

void RoiCanvas::mouseMoveEvent(QMouseEvent* event)
{
    const QPointF pos = event->position();
    if (m_panFrom) {
        m_offset += pos - *m_panFrom;
        m_panFrom = pos;
        m_fitted = false;
    } else if (m_drag) {
        std::vector<int> indices;
        const auto shown = visibleRegions(indices);
        const auto self = std::find(indices.begin(), indices.end(), m_drag->region);
        const core::Vec2 p = core::snapToVertex(
            shown, framePoint(pos), frameRadius(),
            self == indices.end() ? std::nullopt
                                  : std::optional(std::size_t(self - indices.begin())));
        m_regions[std::size_t(m_drag->region)].points[m_drag->vertex] = p;
    } else if (m_stroking) {
        const core::Vec2 p = framePoint(pos);
        const core::Vec2 last = m_pending.back();
        if (std::hypot(p.x - last.x, p.y - last.y) >= kStrokeStep)
            m_pending.push_back(p);
    }
    m_hover = pos;
    update();
}

void RoiCanvas::mouseReleaseEvent(QMouseEvent* event)
{
    if (m_panFrom && (event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton)) {
        m_panFrom.reset();
        return;
    }
    if (event->button() != Qt::LeftButton)
        return;
    if (m_drag) {
        const Drag drag = *m_drag;
        m_drag.reset();
        const core::RoiRegion after = m_regions[std::size_t(drag.region)];
        if (!(after == drag.before)) {
            // The stored version comes back through setRegions once the edit is written.
            m_regions[std::size_t(drag.region)] = drag.before;
            Q_EMIT regionEdited(drag.region, after);
        }
    } else if (m_stroking) {
        m_stroking = false;
        const core::RoiRegion r = pendingRegion();
        m_pending.clear();
        Q_EMIT regionDrawn(r);
    }
    update();
}

void RoiCanvas::mouseDoubleClickEvent(QMouseEvent* event)
{
    if (event->button() != Qt::LeftButton)
        return;
    if (m_tool == Tool::Select) {
        std::vector<int> indices;
        const auto shown = visibleRegions(indices);
        if (const auto hit =
                core::nearestEdge(shown, framePoint(event->position()), frameRadius())) {
            const int region = indices[hit->region];
            Q_EMIT regionEdited(
                region, core::insertVertex(m_regions[std::size_t(region)], hit->edge, hit->point));
        }
        return;
    }
    // The first press of a double click usually added the vertex already; add it when not.
    if (m_tool == Tool::Polygon || m_tool == Tool::Polyline || m_tool == Tool::Hand) {
        const core::Vec2 p = snapped(event->position());
        if (m_pending.empty() || !(p == m_pending.back()))
            m_pending.push_back(p);
    }
    finishPending();
}

void RoiCanvas::wheelEvent(QWheelEvent* event)
{
    const double steps = event->angleDelta().y() / 120.0;
    setZoom(m_zoom * std::pow(1.25, steps), event->position());
}

void RoiCanvas::keyPressEvent(QKeyEvent* event)
{
    switch (event->key()) {
    case Qt::Key_Space:
        m_space = true;
        return;
    case Qt::Key_Return:
    case Qt::Key_Enter:
        finishPending();
        return;
    case Qt::Key_Escape:
        cancelPending();
        return;
    case Qt::Key_Backspace:
        if (!m_pending.empty()) {
            m_pending.pop_back();
            update();
        }
        return;
    case Qt::Key_Delete: {
        if (m_tool != Tool::Select)
            break;
        std::vector<int> indices;
        const auto shown = visibleRegions(indices);
        if (const auto hit = core::nearestVertex(shown, framePoint(m_hover), frameRadius())) {
            const int region = indices[hit->region];
            if (const auto fewer = core::removeVertex(m_regions[std::size_t(region)], hit->vertex))
                Q_EMIT regionEdited(region, *fewer);
            else
                Q_EMIT regionDeleted(region);
        } else if (m_selected >= 0) {
            Q_EMIT regionDeleted(m_selected);
        }
        return;
    }
    case Qt::Key_F:
        fit();
        return;
    case Qt::Key_0:
        setZoom(1, m_hover);
        return;
    default:
        break;
    }
    QWidget::keyPressEvent(event);
}

void RoiCanvas::keyReleaseEvent(QKeyEvent* event)
{
    if (event->key() == Qt::Key_Space && !event->isAutoRepeat())
        m_space = false;
    QWidget::keyReleaseEvent(event);
}

void RoiCanvas::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    if (m_fitted || m_zoom == 1)
        fit();
}

void RoiCanvas::paintRegion(QPainter& p, const core::RoiRegion& r, bool selected) const
{
    const QColor fill = categoryColor(r, m_opacity);
    const QColor line = categoryColor(r, 1);
    const double cosmetic = 1.5 / m_zoom;
    if (core::isClosedShape(r.shape)) {
        QPolygonF poly;
        for (const core::Vec2& v : r.points)
            poly << qpoint(v);
        p.setPen(QPen(line, selected ? 2 * cosmetic : cosmetic));
        p.setBrush(r.shape == core::RoiShape::Hand ? QBrush(fill, Qt::BDiagPattern) : QBrush(fill));
        p.drawPolygon(poly);
    } else {
        QPainterPath path;
        path.moveTo(qpoint(r.points.front()));
        for (std::size_t k = 1; k < r.points.size(); ++k)
            path.lineTo(qpoint(r.points[k]));
        if (r.points.size() == 1)
            path.lineTo(qpoint(r.points.front()) + QPointF(1e-3, 0));
        QColor c = r.erase ? QColor(255, 255, 255, int(m_opacity * 160)) : fill;
        QPen stroke(c, r.width, r.erase ? Qt::DashLine : Qt::SolidLine, Qt::RoundCap,
                    Qt::RoundJoin);
        p.setBrush(Qt::NoBrush);
        p.setPen(stroke);
        p.drawPath(path);
        if (selected) {
            p.setPen(QPen(line, cosmetic));
            p.drawPath(path);
        }
    }
    if (selected || m_tool == Tool::Select) {
        const double s = (selected ? 4 : 2.5) / m_zoom;
        p.setPen(QPen(Qt::white, cosmetic));
        p.setBrush(selected ? line : QColor(255, 255, 255, 120));
        for (const core::Vec2& v : r.points)
            p.drawRect(QRectF(v.x - s, v.y - s, 2 * s, 2 * s));
    }
}

void RoiCanvas::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    p.fillRect(rect(), QColor(40, 40, 44));
    p.setRenderHint(QPainter::Antialiasing);
    p.translate(m_offset);
    p.scale(m_zoom, m_zoom);
    const QRectF frameRect(0, 0, m_size.width(), m_size.height());
    if (m_image.isNull())
        p.fillRect(frameRect, QColor(96, 96, 100));
    else
        p.drawImage(frameRect, m_image);
    if (!m_imported.isNull()) {
        p.setOpacity(m_opacity);
        p.drawImage(frameRect, m_imported);
        p.setOpacity(1);
    }
    for (std::size_t k = 0; k < m_regions.size(); ++k)
        if (visible(m_regions[k]))
            paintRegion(p, m_regions[k], int(k) == m_selected);
    if (!m_pending.empty()) {
        const core::RoiRegion r = pendingRegion();
        if (m_tool == Tool::Polyline || m_tool == Tool::Brush || m_tool == Tool::Eraser) {
            paintRegion(p, r, true);
        } else {
            QPolygonF poly;
            for (const core::Vec2& v : r.points)
                poly << qpoint(v);
            p.setPen(QPen(categoryColor(r, 1), 1.5 / m_zoom, Qt::DashLine));
            p.setBrush(Qt::NoBrush);
            p.drawPolyline(poly);
        }
        if (m_tool != Tool::Brush && m_tool != Tool::Eraser) {
            // The rubber band to the (snapped) cursor.
            const core::Vec2 c = snapped(m_hover);
            p.setPen(QPen(Qt::white, 1 / m_zoom, Qt::DotLine));
            p.drawLine(qpoint(m_pending.back()), qpoint(c));
        }
    }
    p.resetTransform();
    if (m_tool == Tool::Brush || m_tool == Tool::Eraser || m_tool == Tool::Polyline) {
        // The stroke width under the cursor.
        p.setPen(QPen(Qt::white, 1, Qt::DotLine));
        p.setBrush(Qt::NoBrush);
        const double r = m_width / 2 * m_zoom;
        p.drawEllipse(m_hover, r, r);
    }
}

} // namespace hp::ui
