// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/overlaypainter.h"

#include "core/tracks/association.h"
#include "widgets/video/videoannotations.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>

#include <cmath>

namespace hp::ui {
namespace {

QRectF toRect(const core::Box& box, const QRectF& image)
{
    return QRectF(
        QPointF(image.left() + box.left * image.width(), image.top() + box.top * image.height()),
        QPointF(image.left() + box.right * image.width(),
                image.top() + box.bottom * image.height()));
}

QPointF toPoint(double x, double y, const QRectF& image)
{
    return {image.left() + x * image.width(), image.top() + y * image.height()};
}

/// A filled tag with `text` above `box` (below it when there is no room above), kept inside
/// `clip` horizontally.
void drawTag(QPainter& painter, const QRectF& box, const QRectF& clip, const QString& text,
             const QColor& fill, const QColor& chip = {})
{
    const QFontMetricsF metrics(painter.font());
    const double chipWidth = chip.isValid() ? metrics.height() * 0.7 : 0;
    const double pad = 3;
    const QSizeF size(metrics.horizontalAdvance(text) + 2 * pad + (chipWidth ? chipWidth + pad : 0),
                      metrics.height() + 2);
    double x = std::max(box.left(), clip.left());
    x = std::min(x, clip.right() - size.width());
    double y = box.top() - size.height();
    if (y < clip.top())
        y = std::min(box.bottom(), clip.bottom() - size.height());
    const QRectF tag(QPointF(x, y), size);
    painter.fillRect(tag, fill);
    double textLeft = tag.left() + pad;
    if (chip.isValid()) {
        const QRectF chipRect(textLeft, tag.center().y() - chipWidth / 2, chipWidth, chipWidth);
        painter.setPen(QPen(Qt::white, 1));
        painter.setBrush(chip);
        painter.drawRect(chipRect);
        painter.setBrush(Qt::NoBrush);
        textLeft += chipWidth + pad;
    }
    painter.setPen(fill.lightnessF() > 0.6 ? Qt::black : Qt::white);
    painter.drawText(QRectF(textLeft, tag.top(), tag.right() - textLeft, tag.height()),
                     Qt::AlignVCenter | Qt::AlignLeft, text);
}

void drawArrowHead(QPainter& painter, const QPointF& from, const QPointF& to, double size)
{
    const QLineF line(to, from);
    if (line.length() < 1e-6)
        return;
    const double angle = std::atan2(-line.dy(), line.dx());
    const QPointF a = to + QPointF(std::cos(angle + 0.45) * size, -std::sin(angle + 0.45) * size);
    const QPointF b = to + QPointF(std::cos(angle - 0.45) * size, -std::sin(angle - 0.45) * size);
    QPainterPath head(to);
    head.lineTo(a);
    head.lineTo(b);
    head.closeSubpath();
    painter.fillPath(head, painter.pen().color());
}

bool touchesObject(core::HandState state)
{
    return state == core::HandState::PortableObject || state == core::HandState::StationaryObject;
}

} // namespace

QString contactLabel(core::HandState state)
{
    switch (state) {
    case core::HandState::NoContact:
        return QStringLiteral("no contact");
    case core::HandState::SelfContact:
        return QStringLiteral("self");
    case core::HandState::AnotherPerson:
        return QStringLiteral("other person");
    case core::HandState::PortableObject:
        return QStringLiteral("portable");
    case core::HandState::StationaryObject:
        return QStringLiteral("stationary");
    }
    return QStringLiteral("?");
}

QColor contactColor(core::HandState state)
{
    switch (state) {
    case core::HandState::NoContact:
        return QColor(0x9c, 0xa3, 0xaf);
    case core::HandState::SelfContact:
        return QColor(0xa8, 0x55, 0xf7);
    case core::HandState::AnotherPerson:
        return QColor(0x14, 0xb8, 0xa6);
    case core::HandState::PortableObject:
        return QColor(0x22, 0xc5, 0x5e);
    case core::HandState::StationaryObject:
        return QColor(0xea, 0x58, 0x0c);
    }
    return Qt::gray;
}

QColor sideColor(core::HandSide side)
{
    return side == core::HandSide::Left ? QColor(0x3b, 0x82, 0xf6) : QColor(0xf5, 0x9e, 0x0b);
}

QColor objectColor()
{
    return QColor(0xfa, 0xcc, 0x15);
}

QColor trackColor()
{
    return QColor(0xec, 0x48, 0x99);
}

FrameOverlay overlayFor(const VideoAnnotations& annotations, int frame, int highlightedTrack)
{
    FrameOverlay overlay;
    overlay.detections = annotations.detections.frame(frame);
    overlay.highlightedTrack = highlightedTrack;
    overlay.objectTrack.assign(overlay.detections.objects.size(), -1);
    for (std::size_t o = 0; o < overlay.objectTrack.size(); ++o) {
        const int row = annotations.trackOfObject(frame, int(o));
        if (row >= 0)
            overlay.objectTrack[o] = annotations.tracks[std::size_t(row)].trackIndex;
    }
    return overlay;
}

void paintOverlay(QPainter& painter, const QRectF& imageRect, const QRectF& clip,
                  const FrameOverlay& overlay, const OverlayOptions& options)
{
    const core::FrameDetections& d = overlay.detections;
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, true);
    QFont font = painter.font();
    font.setPixelSize(11);
    painter.setFont(font);

    // Only what passes the threshold is drawn, and links join drawn boxes only.
    core::FrameDetections shown;
    std::vector<int> shownObject; // shown index -> index in d.objects
    std::vector<int> shownHand;
    for (std::size_t o = 0; o < d.objects.size(); ++o)
        if (d.objects[o].score >= options.minScore && d.objects[o].box.isValid()) {
            shown.objects.push_back(d.objects[o]);
            shownObject.push_back(int(o));
        }
    for (std::size_t h = 0; h < d.hands.size(); ++h)
        if (d.hands[h].score >= options.minScore && d.hands[h].box.isValid()) {
            shown.hands.push_back(d.hands[h]);
            shownHand.push_back(int(h));
        }

    if (options.objects || options.trackIds) {
        for (std::size_t i = 0; i < shown.objects.size(); ++i) {
            const core::ObjectDetection& object = shown.objects[i];
            const int track =
                overlay.objectTrack.empty() ? -1 : overlay.objectTrack[std::size_t(shownObject[i])];
            const bool tracked = options.trackIds && track >= 0;
            if (!options.objects && !tracked)
                continue;
            const bool highlighted = tracked && track == overlay.highlightedTrack;
            const QRectF r = toRect(object.box, imageRect);
            const QColor colour = tracked ? trackColor() : objectColor();
            painter.setPen(
                QPen(colour, highlighted ? 4 : 2, tracked ? Qt::SolidLine : Qt::DashLine));
            painter.setBrush(highlighted ? QColor(colour.red(), colour.green(), colour.blue(), 50)
                                         : QColor(Qt::transparent));
            painter.drawRect(r);
            painter.setBrush(Qt::NoBrush);
            QString text = options.objects ? QString::number(object.score, 'f', 2) : QString();
            if (tracked)
                text = text.isEmpty() ? QStringLiteral("#%1").arg(track)
                                      : QStringLiteral("#%1 · %2").arg(track).arg(text);
            drawTag(painter, r, clip, text, colour);
        }
    }

    if (options.links && !shown.hands.empty() && !shown.objects.empty()) {
        const std::vector<int> match = core::matchHandsToObjects(shown, 0.0, -1.0);
        for (std::size_t h = 0; h < shown.hands.size(); ++h) {
            const core::HandDetection& hand = shown.hands[h];
            if (match[h] < 0 || !touchesObject(hand.state))
                continue;
            const core::Vec2 c = hand.box.center();
            const QPointF from = toPoint(c.x, c.y, imageRect);
            const QPointF aim =
                toPoint(c.x + hand.objectOffset.x, c.y + hand.objectOffset.y, imageRect);
            const core::Vec2 oc = shown.objects[std::size_t(match[h])].box.center();
            const QPointF target = toPoint(oc.x, oc.y, imageRect);
            const QColor colour = sideColor(hand.side);
            painter.setPen(QPen(colour, 2));
            painter.drawLine(from, aim);
            drawArrowHead(painter, from, aim, 8);
            painter.setPen(QPen(colour, 1.5, Qt::DotLine));
            painter.drawLine(aim, target);
            painter.setPen(QPen(Qt::white, 1.5));
            painter.setBrush(colour);
            painter.drawEllipse(target, 4, 4);
            painter.drawEllipse(from, 3, 3);
            painter.setBrush(Qt::NoBrush);
        }
    }

    if (options.hands) {
        for (const core::HandDetection& hand : shown.hands) {
            const QRectF r = toRect(hand.box, imageRect);
            const QColor colour = sideColor(hand.side);
            painter.setPen(QPen(colour, 2.5));
            painter.drawRect(r);
            const QString text =
                QStringLiteral("%1 %2 %3")
                    .arg(hand.side == core::HandSide::Left ? QLatin1Char('L') : QLatin1Char('R'))
                    .arg(contactLabel(hand.state))
                    .arg(hand.score, 0, 'f', 2);
            drawTag(painter, r, clip, text, colour, contactColor(hand.state));
        }
    }
    painter.restore();
}

} // namespace hp::ui
