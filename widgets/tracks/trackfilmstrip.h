// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "widgets/video/videoannotations.h"

#include <QAbstractScrollArea>
#include <QFont>
#include <QImage>
#include <QString>

#include <optional>
#include <vector>

namespace hp::ui {

/// One sampled entry of a track, as the filmstrip labels it.
struct FilmstripSample {
    int frame = 0;                           ///< 0-based frame index
    core::ObjectDetection object;            ///< raw (unsmoothed) object box, normalised
    std::optional<core::HandDetection> hand; ///< the associated hand, raw
};

/// The filmstrip of a track: its object crops in a row with the associated hand crops under
/// them (blank where no hand). Virtualised: a paint draws only the visible tiles straight from
/// the strip images (no per-crop copies), so a 256-crop strip scrolls smoothly; the strips load
/// on a worker thread. Hover shows the sample's frame and boxes; a click asks to show that
/// frame (sampleActivated). Its dynamic property `hpLoading` is true while strips load.
/// GUI thread only.
class TrackFilmstrip : public QAbstractScrollArea {
    Q_OBJECT
public:
    explicit TrackFilmstrip(QWidget* parent = nullptr);
    ~TrackFilmstrip() override;

    /// Shows `samples` with crops from `strips` (loaded in the background; `message` is shown
    /// when there is nothing to show, e.g. "mined with --no-crops").
    void setTrack(std::vector<FilmstripSample> samples, std::vector<TrackStrip> strips,
                  const QString& message = {});
    /// Sets strip `strip`'s images directly (what the background load delivers; tests).
    void setStripImages(int strip, const QImage& objects, const QImage& hands);
    void clear(const QString& message = {});

    int sampleCount() const noexcept { return int(m_samples.size()); }
    /// Tile edge in pixels (follows the height: two tiles, object over hand).
    int tileSize() const;
    /// Samples [first, last) that the last paint drew.
    std::pair<int, int> lastPaintedRange() const noexcept { return m_painted; }
    /// The sample under viewport point `point`, -1 when none.
    int sampleAt(const QPoint& point) const;
    /// Highlights the sample nearest to (at or before) `frame`.
    void setCurrentFrame(qint64 frame);
    int currentSample() const noexcept { return m_current; }
    /// Scrolls so sample `sample` is visible.
    void ensureVisible(int sample);
    /// Strips whose images are loaded.
    int loadedStrips() const;
    /// Viewport rectangle of the frame-number labels above the tiles.
    QRect labelRow() const;
    /// Viewport rectangle the message of setTrack() is drawn in beside samples: centred on
    /// the object tiles' row, never over labelRow(). Empty without samples or message.
    QRect messageRect() const;

Q_SIGNALS:
    void sampleActivated(int sample, int frame);
    /// A right-click on a crop: crop `position` of the object strip `objectPath` (its file is
    /// named after the track segment), e.g. to show its nearest neighbours.
    void cropRequested(const QString& objectPath, int position);
    /// Every strip image of the current track has loaded (or failed).
    void stripsLoaded();

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void leaveEvent(QEvent* event) override;
    bool viewportEvent(QEvent* event) override;

private:
    QFont messageFont() const;
    struct Loaded {
        QImage objects;
        QImage hands;
        bool done = false;
    };
    void updateScrollBars();
    /// The strip and crop position of sample `sample` (-1 when no strip covers it).
    std::pair<int, int> stripOf(int sample) const;
    QString toolTipFor(int sample) const;
    void startLoads();

    std::vector<FilmstripSample> m_samples;
    std::vector<TrackStrip> m_strips;
    std::vector<Loaded> m_loaded;
    QString m_message;
    quint64 m_generation = 0;
    int m_hover = -1;
    int m_current = -1;
    std::pair<int, int> m_painted{0, 0};
};

} // namespace hp::ui
