// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/overlaypainter.h"

#include <QImage>
#include <QPointF>
#include <QWidget>

namespace hp::ui {

/// Shows one decoded video frame with its overlay, zoomed and panned: fit to the widget (the
/// default), 1:1, or any zoom from the wheel (about the cursor, 1/16x to 32x); drag to pan when
/// the frame is larger than the view. It never decodes: it is handed ready images (see
/// FrameProvider) and says which frame it last painted. GUI thread only.
class VideoView : public QWidget {
    Q_OBJECT
public:
    explicit VideoView(QWidget* parent = nullptr);

    /// Shows `image` as frame `frameIndex` (shared, implicitly; the view does not modify it).
    /// `frameSize` is the video's frame size the image stands for (zoom, pan and overlay are
    /// in its pixels; empty: the image's size); `proxy` marks a scrub-proxy picture, labelled
    /// "proxy" in a corner.
    void setFrame(const QImage& image, qint64 frameIndex, const QSize& frameSize = {},
                  bool proxy = false);
    /// Drops the frame and shows `message` instead ("No video", an error, "Indexing… 40%").
    void clear(const QString& message = {});
    void setMessage(const QString& message);
    void setOverlay(const FrameOverlay& overlay);
    void setOverlayOptions(const OverlayOptions& options);
    const OverlayOptions& overlayOptions() const noexcept { return m_options; }

    /// The frame index of the image shown, -1 when none.
    qint64 frameIndex() const noexcept { return m_frameIndex; }
    const QImage& image() const noexcept { return m_image; }
    /// Whether the picture shown is a scrub-proxy frame.
    bool isProxy() const noexcept { return m_proxy; }
    bool isFit() const noexcept { return m_fit; }
    /// Screen pixels per video pixel.
    double scale() const;
    /// Where the frame is drawn, in widget coordinates.
    QRectF imageRect() const;

public Q_SLOTS:
    void zoomFit();
    void zoomActual();
    /// Multiplies the zoom by `factor`, keeping the video point under `anchor` (widget
    /// coordinates) in place.
    void zoomBy(double factor, const QPointF& anchor);

Q_SIGNALS:
    /// A paint put the picture last set (frame `frameIndex`) on screen for the first time
    /// (for latency probes; a full-quality picture replacing a proxy of the same frame counts).
    void framePainted(qint64 frameIndex);
    void zoomChanged();

protected:
    void paintEvent(QPaintEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;

private:
    /// Keeps the pan centre where some of the frame stays visible.
    void clampCenter();

    QImage m_image;
    QSize m_frameSize; ///< video pixels the image stands for
    bool m_proxy = false;
    qint64 m_frameIndex = -1;
    bool m_unpainted = false; ///< the picture set has not been painted yet
    QString m_message;
    FrameOverlay m_overlay;
    OverlayOptions m_options;
    bool m_fit = true;
    double m_scale = 1;
    QPointF m_center; ///< video pixel at the widget centre when not fitting
    bool m_panning = false;
    QPointF m_panStart;
    QPointF m_panCenterStart;
};

} // namespace hp::ui
