// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/roi/roiregion.h"

#include <QImage>
#include <QPointF>
#include <QWidget>

#include <optional>
#include <vector>

namespace cv {
class Mat;
}

namespace hp::ui {

/// An imported ROI raster (core/roi flags, CV_8UC1) as an ARGB32 image of the same size: each
/// positive pixel in the colour of its lowest category (red, green, blue, magenta), hands in
/// the hand colour, everything else transparent. Null for an empty raster.
QImage importedRasterOverlay(const cv::Mat& flags);

/// The EPIC-ROI drawing surface: a full-resolution frame (zoom with the wheel about the
/// cursor, pan with the middle button or Space+drag, F fits, 0 is 1:1) with its regions in
/// the paper's category colours (red, green, blue, magenta; hands grey) at an adjustable
/// opacity, optionally only one action layer.
///
/// Tools (docs/annotation.md "Drawing"): Polygon and Hand click vertices and close with a
/// click on the first vertex, a double click or Return; Polyline clicks vertices and ends
/// with a double click or Return, drawn `width` pixels wide; Brush and Eraser paint a stroke
/// while the button is held; Select drags vertices, double-click on an edge inserts one,
/// Delete removes the vertex under the cursor (or the selected region). New vertices snap to
/// existing ones within kSnapPixels screen pixels. Backspace drops the last vertex of the
/// outline in progress, Esc cancels it.
///
/// The canvas edits nothing itself: it emits regionDrawn / regionEdited / regionDeleted and
/// the view turns them into undo commands, then calls setRegions with what is stored.
/// Coordinates are frame pixels (x right, y down, pixel centres at +0.5). GUI thread only.
class RoiCanvas : public QWidget {
    Q_OBJECT
public:
    enum class Tool { Select, Polygon, Polyline, Brush, Eraser, Hand };
    static constexpr double kSnapPixels = 8;

    explicit RoiCanvas(QWidget* parent = nullptr);

    /// The frame's pixels (a null image: a grey frame of `size`).
    void setFrame(const QImage& image, QSize size);
    /// The frame's imported masks (importedRasterOverlay; null: none), drawn under the
    /// regions at the canvas opacity. setFrame() clears it.
    void setImportedMasks(const QImage& overlay);
    bool hasImportedMasks() const noexcept { return !m_imported.isNull(); }
    QSize frameSize() const noexcept { return m_size; }
    /// The regions shown, in drawing order; the selection is kept when the count allows.
    void setRegions(std::vector<core::RoiRegion> regions);
    const std::vector<core::RoiRegion>& regions() const noexcept { return m_regions; }

    void setTool(Tool tool);
    Tool tool() const noexcept { return m_tool; }
    /// Attributes of the next region drawn: category 1..4, action (one of core::kRoiActions or
    /// ""), stroke width in pixels.
    void setCategory(int category);
    int category() const noexcept { return m_category; }
    void setAction(const QString& action);
    void setStrokeWidth(double width);
    double strokeWidth() const noexcept { return m_width; }
    void setOpacity(double opacity);
    /// Shows only regions of `action` (and hands); "" shows every layer.
    void setLayer(const QString& action);

    /// The selected region (index into regions()), or -1.
    int selectedRegion() const noexcept { return m_selected; }
    void setSelectedRegion(int index);

    /// Frame pixel under widget point `p` and back.
    QPointF toFrame(QPointF p) const;
    QPointF toWidget(QPointF frame) const;
    /// Zoom (widget pixels per frame pixel) and the fit-to-window zoom.
    double zoom() const noexcept { return m_zoom; }
    void setZoom(double zoom, QPointF anchorWidget);
    void fit();

    /// The vertices of the outline or line being drawn.
    const std::vector<core::Vec2>& pending() const noexcept { return m_pending; }
    /// Closes/ends the outline or line in progress (Return); false when it has too few points.
    bool finishPending();
    void cancelPending();

Q_SIGNALS:
    void regionDrawn(const core::RoiRegion& region);
    void regionEdited(int index, const core::RoiRegion& region);
    void regionDeleted(int index);
    void selectionChanged(int index);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    core::Vec2 framePoint(QPointF widget) const;
    /// `p` snapped to an existing (visible) vertex within kSnapPixels on screen.
    core::Vec2 snapped(QPointF widget) const;
    double frameRadius() const;
    bool visible(const core::RoiRegion& r) const;
    std::vector<core::RoiRegion> visibleRegions(std::vector<int>& indices) const;
    void paintRegion(QPainter& p, const core::RoiRegion& r, bool selected) const;
    core::RoiRegion pendingRegion() const;

    QImage m_image;
    QImage m_imported; ///< importedRasterOverlay of the frame, or null
    QSize m_size{1920, 1080};
    std::vector<core::RoiRegion> m_regions;
    Tool m_tool = Tool::Polygon;
    int m_category = 1;
    std::string m_action;
    double m_width = core::kRoiDefaultStripWidth;
    double m_opacity = 0.45;
    std::string m_layer;
    int m_selected = -1;
    double m_zoom = 1;
    QPointF m_offset;
    bool m_fitted = false;
    std::vector<core::Vec2> m_pending;
    QPointF m_hover;
    bool m_space = false;
    std::optional<QPointF> m_panFrom;
    /// Vertex dragged with Select: region, vertex, the region before the drag.
    struct Drag {
        int region;
        std::size_t vertex;
        core::RoiRegion before;
    };
    std::optional<Drag> m_drag;
    bool m_stroking = false;
};

} // namespace hp::ui
