// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/heatmaps/heatmapimage.h"
#include "widgets/heatmaps/overlayrenderer.h"

#include <QImage>
#include <QWidget>

#include <array>
#include <utility>

class QPainter;

namespace hp::ui {

/// A frame with one or two heatmaps over it. Layer 0 is "A" (a checkpoint's prediction),
/// layer 1 "B" (a second checkpoint or the EPIC-ROI ground truth). Compare modes: A alone,
/// a swipe (A left of a draggable split, B right of it) or A and B side by side. Heatmaps of
/// any resolution are stretched over the frame, so a coarse preview can be shown first and
/// replaced in place by the refined map. Hovering reports the values under the cursor.
/// Maps larger than 1024 px are colour-mapped shrunk (area average), so a style change or a
/// refined pass costs a few milliseconds on the GUI thread even for a 1080p map. The colour
/// scale is [0, 1] or stretched to the shown map A (min..max or 2nd..98th percentile; B, if
/// any, on the same scale so the two compare), with a colour bar of the mapped range in the
/// bottom-right corner. GUI thread only.
class HeatmapCanvas : public QWidget {
    Q_OBJECT
public:
    enum class Compare { Single, Swipe, SideBySide };

    explicit HeatmapCanvas(QWidget* parent = nullptr);

    /// The picture underneath; a null image leaves a black frame of the heatmap's size.
    void setFrame(const QImage& frame);
    /// Sets layer `layer` (0 or 1); `caption` is drawn in its corner ("ACP epoch 400",
    /// "coarse preview", "EPIC-ROI truth"). An empty heatmap removes the layer.
    void setHeatmap(int layer, const HeatmapImage& heat, const QString& caption = {});
    /// Colour map, opacity and threshold; its minimum and maximum are replaced by the range
    /// of stretch().
    void setOverlayStyle(const OverlayStyle& style);
    const OverlayStyle& overlayStyle() const noexcept { return m_style; }
    /// How values map to colours (recomputed for each new map A).
    void setStretch(Stretch stretch);
    Stretch stretch() const noexcept { return m_stretch; }
    /// The values drawn as the first and last colour (the colour bar's ends).
    std::pair<double, double> mappedRange() const noexcept
    {
        return {m_style.minimum, m_style.maximum};
    }
    void setCompare(Compare mode);
    Compare compare() const noexcept { return m_compare; }
    /// Split of the swipe, as a fraction of the frame width in [0, 1].
    void setSwipePosition(double fraction);
    double swipePosition() const noexcept { return m_swipe; }

    /// Size of the frame in pixels (of the heatmap when there is no frame).
    QSize frameSize() const;
    /// The widget rectangle the frame of `pane` (0; 1 only side by side) is drawn into.
    QRectF paneRect(int pane) const;
    /// The frame pixel under widget point `pos` and the layer shown there (-1: outside).
    QPointF framePoint(QPointF pos, int* layer) const;
    /// The value of `layer` at frame pixel `point` (NaN outside or without a layer).
    double valueAt(int layer, QPointF point) const;

    QSize sizeHint() const override { return {640, 400}; }

Q_SIGNALS:
    /// The cursor moved to frame pixel `point` over `layer` with `value` there (NaN: none).
    void hovered(QPointF point, int layer, double value);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;

private:
    struct Layer {
        HeatmapImage heat;    ///< full resolution: hover values
        HeatmapImage display; ///< shrunk to the render size
        QImage rendered;
        QString caption;
    };
    void renderLayer(int layer);
    /// Updates the style's range from the map of stretch() and renders both layers.
    void restretch();
    void paintColourBar(QPainter& painter);

    QImage m_frame;
    std::array<Layer, 2> m_layers;
    OverlayStyle m_style;
    Stretch m_stretch = Stretch::Fixed;
    Compare m_compare = Compare::Single;
    double m_swipe = 0.5;
    bool m_dragging = false;
};

} // namespace hp::ui
