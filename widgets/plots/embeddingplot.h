// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QPolygonF>
#include <QStringList>
#include <QVector>
#include <QWidget>

class QCustomPlot;
class QCPCurve;

namespace hp::ui {

/// A 2-D embedding map: one dot per item, coloured by a category (state label, object
/// category, participant, track), with a legend. Drag with the left button to lasso points
/// (the selection is drawn in black and reported); hovering near a dot reports its index (the
/// view shows a thumbnail); the wheel zooms. Up to ~50k points
/// (one scatter graph per category, so a redraw is a few ms). GUI thread only.
class EmbeddingPlot : public QWidget {
    Q_OBJECT
public:
    explicit EmbeddingPlot(QWidget* parent = nullptr);

    /// Points as interleaved (x, y), `category` per point (index into `names`; -1: none).
    void setPoints(const QVector<float>& xy, const QVector<int>& category,
                   const QStringList& names);
    int pointCount() const noexcept { return int(m_xy.size() / 2); }
    /// The points as given to setPoints (interleaved x, y).
    const QVector<float>& coordinates() const noexcept { return m_xy; }
    /// Scatter graphs drawn (one per category with points, plus the selection).
    int graphCount() const;

    /// Selects the points inside `polygon` (plot coordinates) and reports them.
    QVector<int> selectInPolygon(const QPolygonF& polygon);
    const QVector<int>& selection() const noexcept { return m_selection; }
    /// The point nearest widget position `pos` within `radius` pixels, or -1.
    int pointAt(QPointF pos, double radius = 8) const;
    /// Widget position of point `index` (tests).
    QPointF pointPosition(int index) const;

    bool savePng(const QString& path, QSize size, QString* error) const;

Q_SIGNALS:
    void selectionChanged(const QVector<int>& indices);
    /// The cursor is over point `index` at widget position `pos`; -1 when it left the points.
    void hovered(int index, QPoint globalPos);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuild();

    QCustomPlot* m_plot;
    QCPCurve* m_lasso;
    QVector<float> m_xy;
    QVector<int> m_category;
    QStringList m_names;
    QVector<int> m_selection;
    QPolygonF m_lassoPoints;
    bool m_lassoActive = false;
    int m_hovered = -1;
};

/// A colour per category: a 10-colour qualitative palette, then evenly spaced hues.
QColor categoryColour(int category);

} // namespace hp::ui
