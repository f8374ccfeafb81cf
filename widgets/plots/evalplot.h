// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QColor>
#include <QSize>
#include <QStringList>
#include <QVector>
#include <QWidget>

class QCustomPlot;

namespace hp::ui {

/// One line of a chart.
struct PlotCurve {
    QString name;
    QVector<double> x;
    QVector<double> y;
    QColor colour;
    bool dashed = false;
};

/// One series of a grouped bar chart: a value per category (NaN: no bar).
struct BarSeries {
    QString name;
    QVector<double> values;
    QColor colour;
};

/// A figure of panels side by side (curves, grouped bars) drawn with QCustomPlot: the
/// `handprobe eval ... --plot` images and the evaluation dashboard's charts. GUI thread only;
/// needs a QApplication, which may run on the offscreen platform.
class EvalPlot : public QWidget {
    Q_OBJECT
public:
    explicit EvalPlot(QWidget* parent = nullptr);

    /// Removes every panel and the title.
    void clear();
    /// A title row above the panels.
    void setTitle(const QString& title);
    /// A panel of curves on fixed [0, 1] x [0, 1] axes (precision-recall curves).
    void addCurvePanel(const QString& title, const QString& xLabel, const QString& yLabel,
                       const QVector<PlotCurve>& curves);
    /// A panel of grouped bars, one group per category, one bar per series; the value axis
    /// starts at 0 and ends at `maximum` (or the largest value when `maximum` <= 0).
    void addBarPanel(const QString& title, const QString& yLabel, const QStringList& categories,
                     const QVector<BarSeries>& series, double maximum = 0);

    int panelCount() const;
    /// Curves (or bar series) in panel `index`, for tests.
    int seriesCount(int index) const;

    /// Writes the figure at `size` pixels as PNG (".png"), SVG (".svg") or PDF (".pdf"), chosen
    /// by the extension. Returns false with `error` set ("path: reason") on failure.
    bool save(const QString& path, QSize size, QString* error) const;

private:
    bool saveSvg(const QString& path, QSize size) const;

    QCustomPlot* m_plot;
    QVector<int> m_series;
};

} // namespace hp::ui
