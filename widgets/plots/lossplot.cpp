// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/plots/lossplot.h"

// qcustomplot.h spells `signals` and `foreach`, which the build's QT_NO_KEYWORDS removes.
#define signals Q_SIGNALS
#define foreach Q_FOREACH
#include <qcustomplot.h>
#undef foreach
#undef signals

#include <QSaveFile>
#include <QTextStream>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hp::ui {

QVector<double> smoothSeries(const QVector<double>& values, double weight)
{
    const double w = std::clamp(std::isfinite(weight) ? weight : 0.0, 0.0, 0.999999);
    QVector<double> out;
    out.reserve(values.size());
    double state = 0, last = std::numeric_limits<double>::quiet_NaN();
    int seen = 0;
    for (double v : values) {
        if (std::isfinite(v)) {
            state = w * state + (1 - w) * v;
            ++seen;
            last = state / (1 - std::pow(w, seen));
        }
        out.push_back(last);
    }
    return out;
}

LossPlot::LossPlot(QWidget* parent)
    : QWidget(parent)
    , m_plot(new QCustomPlot(this))
    , m_placeholder(new QCPItemText(m_plot))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_plot);
    m_plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    m_plot->legend->setVisible(true);
    QFont legendFont = font();
    legendFont.setPointSizeF(legendFont.pointSizeF() * 0.85);
    m_plot->legend->setFont(legendFont);
    m_plot->legend->setBrush(QColor(255, 255, 255, 220));
    m_plot->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignRight);
    m_plot->xAxis->setLabel(tr("step"));
    m_placeholder->position->setType(QCPItemPosition::ptAxisRectRatio);
    m_placeholder->position->setCoords(0.5, 0.5);
    m_placeholder->setColor(palette().color(QPalette::PlaceholderText));
    m_placeholder->setClipToAxisRect(true);
    m_placeholder->setVisible(false);
    setMinimumSize(320, 200);
}

void LossPlot::setPlaceholderText(const QString& text)
{
    m_placeholder->setText(text);
    showPlaceholderIfEmpty();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void LossPlot::showPlaceholderIfEmpty()
{
    const bool empty = m_runs.isEmpty();
    m_plot->legend->setVisible(!empty);
    m_placeholder->setVisible(empty && !m_placeholder->text().isEmpty());
}

QString LossPlot::shownPlaceholder() const
{
    return m_placeholder->visible() ? m_placeholder->text() : QString();
}

void LossPlot::setLabels(const QString& xLabel, const QString& yLabel)
{
    m_plot->xAxis->setLabel(xLabel);
    m_plot->yAxis->setLabel(yLabel);
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void LossPlot::setRuns(const QVector<MetricRun>& runs)
{
    m_runs = runs;
    rebuild();
}

void LossPlot::setSmoothing(double weight)
{
    m_smoothing = std::clamp(weight, 0.0, 0.999);
    rebuild();
}

void LossPlot::setLogarithmic(bool on)
{
    m_logarithmic = on;
    m_plot->yAxis->setScaleType(on ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
    if (on)
        m_plot->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    else
        m_plot->yAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
    rebuild();
}

int LossPlot::graphCount() const
{
    return m_plot->graphCount();
}

void LossPlot::rebuild()
{
    m_plot->clearGraphs();
    for (const MetricRun& run : m_runs) {
        QColor faint = run.colour;
        faint.setAlpha(70);
        QCPGraph* raw = m_plot->addGraph();
        raw->setPen(QPen(faint, 1));
        raw->setData(run.steps, run.values, true);
        raw->removeFromLegend();
        QCPGraph* smooth = m_plot->addGraph();
        smooth->setPen(QPen(run.colour, 2));
        smooth->setName(run.name);
        smooth->setData(run.steps, smoothSeries(run.values, m_smoothing), true);
        // A line needs two points: a run's first value is drawn as a dot until the second.
        if (run.steps.size() == 1)
            smooth->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 6));
    }
    showPlaceholderIfEmpty();
    m_plot->rescaleAxes();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

bool LossPlot::savePng(const QString& path, QSize size, QString* error) const
{
    if (m_plot->savePng(path, size.width(), size.height()))
        return true;
    if (error)
        *error = tr("%1: cannot write the PNG").arg(path);
    return false;
}

bool LossPlot::saveCsv(const QString& path, QString* error) const
{
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Text)) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, file.errorString());
        return false;
    }
    QTextStream out(&file);
    out << "run,step,value,smoothed\n";
    for (const MetricRun& run : m_runs) {
        QString name = run.name;
        if (name.contains(QLatin1Char(',')) || name.contains(QLatin1Char('"')) ||
            name.contains(QLatin1Char('\n')))
            name = QLatin1Char('"') + name.replace(QLatin1String("\""), QLatin1String("\"\"")) +
                   QLatin1Char('"');
        const QVector<double> smooth = smoothSeries(run.values, m_smoothing);
        for (qsizetype i = 0; i < run.values.size() && i < run.steps.size(); ++i)
            out << name << ',' << QString::number(run.steps[i], 'g', 12) << ','
                << QString::number(run.values[i], 'g', 9) << ','
                << QString::number(smooth[i], 'g', 9) << '\n';
    }
    out.flush();
    if (!file.commit()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, file.errorString());
        return false;
    }
    return true;
}

} // namespace hp::ui
