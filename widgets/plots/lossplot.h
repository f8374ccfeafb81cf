// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QColor>
#include <QSize>
#include <QString>
#include <QVector>
#include <QWidget>

class QCPItemText;
class QCustomPlot;

namespace hp::ui {

/// One run's values of one metric series (training loss, learning rate, img/s, val/...).
struct MetricRun {
    QString name;          ///< legend text, e.g. "#12 train tsc+ohc"
    QVector<double> steps; ///< x: optimiser step (or epoch)
    QVector<double> values;
    QColor colour;
};

/// Exponential moving average with bias correction (as TensorBoard's smoothing slider):
/// s_t = w·s_{t-1} + (1 - w)·x_t, s_0 = 0, shown as s_t / (1 - w^t). `weight` in [0, 1)
/// (0: the raw values); NaN or infinite inputs are skipped (their output repeats the last
/// smoothed value, NaN before the first finite one).
QVector<double> smoothSeries(const QVector<double>& values, double weight);

/// Live curves of several runs of one metric series, overlaid for comparison: each run's raw
/// values drawn faint and its smoothed values solid in the run's colour. QCustomPlot, GUI
/// thread only. Redraws are queued (replot on the next frame), so calling setRuns() every
/// second costs one paint.
class LossPlot : public QWidget {
    Q_OBJECT
public:
    explicit LossPlot(QWidget* parent = nullptr);

    /// Axis labels: x ("step") and the series name for y.
    void setLabels(const QString& xLabel, const QString& yLabel);
    void setRuns(const QVector<MetricRun>& runs);
    const QVector<MetricRun>& runs() const noexcept { return m_runs; }
    /// Smoothing weight in [0, 1) applied to every run.
    void setSmoothing(double weight);
    double smoothing() const noexcept { return m_smoothing; }
    /// Logarithmic value axis (loss curves); non-positive values are then not drawn.
    void setLogarithmic(bool on);
    /// What the empty plot says (why there are no curves and what draws some), shown in place
    /// of the legend while there are no runs.
    void setPlaceholderText(const QString& text);
    /// The text shown now: the placeholder while there are no runs, else empty.
    QString shownPlaceholder() const;

    /// Graphs drawn: two per run (raw, smoothed).
    int graphCount() const;

    /// Writes the figure at `size` pixels as PNG. Returns false with `error` ("path: reason").
    bool savePng(const QString& path, QSize size, QString* error) const;
    /// Writes `run,step,value,smoothed` rows (RFC 4180 quoting of the run name).
    bool saveCsv(const QString& path, QString* error) const;

private:
    void rebuild();
    void showPlaceholderIfEmpty();

    QCustomPlot* m_plot;
    QCPItemText* m_placeholder;
    QVector<MetricRun> m_runs;
    double m_smoothing = 0.6;
    bool m_logarithmic = false;
};

} // namespace hp::ui
