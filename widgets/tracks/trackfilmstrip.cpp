// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/tracks/trackfilmstrip.h"

#include "widgets/video/loaderpool.h"
#include "widgets/video/overlaypainter.h"

#include <QFontMetrics>
#include <QFutureWatcher>
#include <QHelpEvent>
#include <QImageReader>
#include <QMouseEvent>
#include <QPainter>
#include <QScrollBar>
#include <QToolTip>
#include <QWheelEvent>
#include <QtConcurrent>

#include <algorithm>

namespace hp::ui {
namespace {

constexpr int kGap = 4;
constexpr int kHeader = 14;
constexpr int kMinTile = 40;
constexpr int kMaxTile = 128;

/// Reads a strip image for drawing (RGB32, the raster engine's fastest source), or a null
/// image when it is missing or unreadable.
QImage readStrip(const QString& path)
{
    if (path.isEmpty())
        return {};
    QImageReader reader(path);
    QImage image = reader.read();
    return image.isNull() ? image : image.convertToFormat(QImage::Format_RGB32);
}

QString boxText(const core::Box& b)
{
    return QStringLiteral("(%1, %2, %3, %4)")
        .arg(b.left, 0, 'f', 3)
        .arg(b.top, 0, 'f', 3)
        .arg(b.right, 0, 'f', 3)
        .arg(b.bottom, 0, 'f', 3);
}

} // namespace

TrackFilmstrip::TrackFilmstrip(QWidget* parent)
    : QAbstractScrollArea(parent)
{
    setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    viewport()->setMouseTracking(true);
    viewport()->setAttribute(Qt::WA_OpaquePaintEvent);
    setMinimumHeight(2 * kMinTile + kGap + kHeader + 24);
    clear();
}

TrackFilmstrip::~TrackFilmstrip() = default;

void TrackFilmstrip::clear(const QString& message)
{
    setTrack({}, {}, message.isEmpty() ? tr("Select a track to see its crops") : message);
}

void TrackFilmstrip::setTrack(std::vector<FilmstripSample> samples, std::vector<TrackStrip> strips,
                              const QString& message)
{
    ++m_generation;
    m_samples = std::move(samples);
    m_strips = std::move(strips);
    m_loaded.assign(m_strips.size(), {});
    m_message = message;
    m_hover = -1;
    m_current = -1;
    horizontalScrollBar()->setValue(0);
    updateScrollBars();
    startLoads();
    viewport()->update();
}

void TrackFilmstrip::startLoads()
{
    const quint64 generation = m_generation;
    setProperty("hpLoading", !m_strips.empty());
    if (m_strips.empty()) {
        Q_EMIT stripsLoaded();
        return;
    }
    for (std::size_t i = 0; i < m_strips.size(); ++i) {
        using Pair = std::pair<QImage, QImage>;
        auto* watcher = new QFutureWatcher<Pair>(this);
        connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, generation, i] {
            watcher->deleteLater();
            if (generation != m_generation)
                return; // another track was selected meanwhile
            const Pair images = watcher->result();
            setStripImages(int(i), images.first, images.second);
        });
        watcher->setFuture(
            runLoader([objects = m_strips[i].objectPath, hands = m_strips[i].handPath] {
                return Pair(readStrip(objects), readStrip(hands));
            }));
    }
}

void TrackFilmstrip::setStripImages(int strip, const QImage& objects, const QImage& hands)
{
    if (strip < 0 || strip >= int(m_loaded.size()))
        return;
    m_loaded[std::size_t(strip)] = {objects, hands, true};
    viewport()->update();
    if (loadedStrips() == int(m_loaded.size())) {
        setProperty("hpLoading", false);
        Q_EMIT stripsLoaded();
    }
}

int TrackFilmstrip::loadedStrips() const
{
    return int(
        std::count_if(m_loaded.begin(), m_loaded.end(), [](const Loaded& l) { return l.done; }));
}

int TrackFilmstrip::tileSize() const
{
    const int available = (viewport()->height() - kHeader - kGap) / 2;
    return std::clamp(available, kMinTile, kMaxTile);
}

void TrackFilmstrip::updateScrollBars()
{
    const int pitch = tileSize() + kGap;
    const int content = int(m_samples.size()) * pitch;
    horizontalScrollBar()->setRange(0, std::max(0, content - viewport()->width()));
    horizontalScrollBar()->setPageStep(viewport()->width());
    horizontalScrollBar()->setSingleStep(pitch);
}

void TrackFilmstrip::resizeEvent(QResizeEvent* event)
{
    QAbstractScrollArea::resizeEvent(event);
    updateScrollBars();
}

std::pair<int, int> TrackFilmstrip::stripOf(int sample) const
{
    for (std::size_t i = 0; i < m_strips.size(); ++i) {
        const TrackStrip& s = m_strips[i];
        if (sample >= s.firstSample && sample < s.firstSample + s.sampleCount)
            return {int(i), sample - s.firstSample};
    }
    return {-1, 0};
}

int TrackFilmstrip::sampleAt(const QPoint& point) const
{
    const int pitch = tileSize() + kGap;
    const int x = point.x() + horizontalScrollBar()->value();
    if (x < 0 || point.y() < 0)
        return -1;
    const int sample = x / pitch;
    if (sample >= int(m_samples.size()) || x % pitch >= tileSize())
        return -1;
    return sample;
}

void TrackFilmstrip::setCurrentFrame(qint64 frame)
{
    // Samples are in frame order: the last one at or before `frame`.
    const auto it =
        std::upper_bound(m_samples.begin(), m_samples.end(), frame,
                         [](qint64 f, const FilmstripSample& s) { return f < s.frame; });
    const int current = it == m_samples.begin() ? -1 : int(it - m_samples.begin()) - 1;
    if (current == m_current)
        return;
    m_current = current;
    if (current >= 0)
        ensureVisible(current);
    viewport()->update();
}

void TrackFilmstrip::ensureVisible(int sample)
{
    const int pitch = tileSize() + kGap;
    const int left = sample * pitch;
    QScrollBar* bar = horizontalScrollBar();
    if (left < bar->value())
        bar->setValue(left);
    else if (left + pitch > bar->value() + viewport()->width())
        bar->setValue(left + pitch - viewport()->width());
}

void TrackFilmstrip::paintEvent(QPaintEvent*)
{
    QPainter painter(viewport());
    painter.fillRect(viewport()->rect(), QColor(0x26, 0x28, 0x2c));
    m_painted = {0, 0};
    if (m_samples.empty()) {
        painter.setPen(QColor(0xd1, 0xd5, 0xdb));
        painter.drawText(viewport()->rect(), Qt::AlignCenter, m_message);
        return;
    }
    const int tile = tileSize();
    const int pitch = tile + kGap;
    const int scroll = horizontalScrollBar()->value();
    const int first = std::max(0, scroll / pitch);
    const int last = std::min(int(m_samples.size()), (scroll + viewport()->width()) / pitch + 1);
    m_painted = {first, last};
    painter.setRenderHint(QPainter::SmoothPixmapTransform, true);
    QFont font = painter.font();
    font.setPixelSize(10);
    painter.setFont(font);
    const QColor blank(0x18, 0x19, 0x1b);
    for (int k = first; k < last; ++k) {
        const int x = k * pitch - scroll;
        const QRect objectTile(x, kHeader, tile, tile);
        const QRect handTile(x, kHeader + tile + kGap, tile, tile);
        const FilmstripSample& sample = m_samples[std::size_t(k)];
        painter.setPen(QColor(0x9c, 0xa3, 0xaf));
        painter.drawText(QRect(x, 0, tile, kHeader), Qt::AlignLeft | Qt::AlignVCenter,
                         QString::number(sample.frame));
        const auto [strip, crop] = stripOf(k);
        const Loaded* loaded = strip >= 0 ? &m_loaded[std::size_t(strip)] : nullptr;
        const auto source = [&](const QImage& image) {
            const int side = image.height();
            return QRect(crop * side, 0, side, side);
        };
        if (loaded && !loaded->objects.isNull())
            painter.drawImage(objectTile, loaded->objects, source(loaded->objects));
        else
            painter.fillRect(objectTile, blank);
        if (sample.hand && loaded && !loaded->hands.isNull())
            painter.drawImage(handTile, loaded->hands, source(loaded->hands));
        else
            painter.fillRect(handTile, blank);
        if (sample.hand)
            painter.fillRect(QRect(handTile.left(), handTile.bottom() - 2, tile, 3),
                             sideColor(sample.hand->side));
        if (k == m_current || k == m_hover) {
            painter.setPen(QPen(k == m_current ? QColor(0xdc, 0x26, 0x26) : Qt::white, 2));
            painter.setBrush(Qt::NoBrush);
            painter.drawRect(
                QRect(objectTile.topLeft(), handTile.bottomRight()).adjusted(1, 1, -1, -1));
        }
    }
    if (const QRect box = messageRect(); !box.isEmpty()) {
        painter.setFont(messageFont());
        painter.fillRect(box, QColor(0x26, 0x28, 0x2c, 230));
        painter.setPen(QColor(0xd1, 0xd5, 0xdb));
        painter.drawText(box, Qt::AlignCenter | Qt::TextWordWrap, m_message);
    }
}

QFont TrackFilmstrip::messageFont() const
{
    QFont f = font();
    f.setPixelSize(12);
    return f;
}

QRect TrackFilmstrip::labelRow() const
{
    return QRect(0, 0, viewport()->width(), kHeader);
}

QRect TrackFilmstrip::messageRect() const
{
    if (m_samples.empty() || m_message.isEmpty())
        return {};
    // On the (blank) object tiles: at the top right it ran over the frame labels.
    const QRect band(0, kHeader, viewport()->width(), tileSize());
    const QRect text = QFontMetrics(messageFont())
                           .boundingRect(band.adjusted(8, 0, -8, 0),
                                         Qt::AlignCenter | Qt::TextWordWrap, m_message);
    return text.adjusted(-8, -4, 8, 4) & band & viewport()->rect();
}

QString TrackFilmstrip::toolTipFor(int sample) const
{
    const FilmstripSample& s = m_samples[std::size_t(sample)];
    QString text = tr("Sample %1 · frame %2 (EPIC %3)\nobject %4 score %5")
                       .arg(sample)
                       .arg(s.frame)
                       .arg(s.frame + 1)
                       .arg(boxText(s.object.box))
                       .arg(s.object.score, 0, 'f', 2);
    if (s.hand)
        text += tr("\n%1 hand %2 score %3, %4")
                    .arg(s.hand->side == core::HandSide::Left ? tr("left") : tr("right"))
                    .arg(boxText(s.hand->box))
                    .arg(s.hand->score, 0, 'f', 2)
                    .arg(contactLabel(s.hand->state));
    else
        text += tr("\nno hand");
    return text;
}

bool TrackFilmstrip::viewportEvent(QEvent* event)
{
    if (event->type() == QEvent::ToolTip) {
        auto* help = static_cast<QHelpEvent*>(event);
        const int sample = sampleAt(help->pos());
        if (sample >= 0)
            QToolTip::showText(help->globalPos(), toolTipFor(sample), viewport());
        else
            QToolTip::hideText();
        return true;
    }
    return QAbstractScrollArea::viewportEvent(event);
}

void TrackFilmstrip::mouseMoveEvent(QMouseEvent* event)
{
    const int hover = sampleAt(event->position().toPoint());
    if (hover != m_hover) {
        m_hover = hover;
        viewport()->update();
        if (hover >= 0 && QToolTip::isVisible())
            QToolTip::showText(event->globalPosition().toPoint(), toolTipFor(hover), viewport());
    }
}

void TrackFilmstrip::mousePressEvent(QMouseEvent* event)
{
    const int sample = sampleAt(event->position().toPoint());
    if (sample >= 0 && event->button() == Qt::LeftButton)
        Q_EMIT sampleActivated(sample, m_samples[std::size_t(sample)].frame);
    if (sample >= 0 && event->button() == Qt::RightButton)
        if (const auto [strip, crop] = stripOf(sample); strip >= 0)
            Q_EMIT cropRequested(m_strips[std::size_t(strip)].objectPath, crop);
}

void TrackFilmstrip::wheelEvent(QWheelEvent* event)
{
    // The strip is one row: the wheel scrolls it sideways.
    const QPoint delta = event->angleDelta();
    const int d = std::abs(delta.x()) > std::abs(delta.y()) ? delta.x() : delta.y();
    QScrollBar* bar = horizontalScrollBar();
    bar->setValue(bar->value() - d * (tileSize() + kGap) / 120);
    event->accept();
}

void TrackFilmstrip::leaveEvent(QEvent* event)
{
    QAbstractScrollArea::leaveEvent(event);
    if (m_hover >= 0) {
        m_hover = -1;
        viewport()->update();
    }
}

} // namespace hp::ui
