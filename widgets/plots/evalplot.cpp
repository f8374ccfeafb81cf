// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/plots/evalplot.h"

// qcustomplot.h spells `signals` and `foreach`, which the build's QT_NO_KEYWORDS removes.
#define signals Q_SIGNALS
#define foreach Q_FOREACH
#include <qcustomplot.h>
#undef foreach
#undef signals

#include <QFileInfo>
#include <QSvgGenerator>
#include <QVBoxLayout>

#include <cmath>

namespace hp::ui {
namespace {

QFont smallFont(const QFont& base, int pixels)
{
    QFont f = base;
    f.setPixelSize(pixels);
    return f;
}

/// Puts an axis rect in the next column of the panel row, with its own title and legend.
QCPAxisRect* addPanel(QCustomPlot* plot, const QString& title, const QString& xLabel,
                      const QString& yLabel, QCPLegend** legend)
{
    QCPLayoutGrid* layout = plot->plotLayout();
    // Row 0 holds the figure title (possibly empty); panels go in row 1 as columns, each a
    // small grid of its own title over its axis rect.
    const int column = layout->elementCount() > 1 ? layout->columnCount() : 0;
    auto* cell = new QCPLayoutGrid;
    layout->addElement(1, column, cell);
    cell->addElement(0, 0, new QCPTextElement(plot, title, smallFont(plot->font(), 13)));
    auto* rect = new QCPAxisRect(plot);
    cell->addElement(1, 0, rect);
    cell->setRowStretchFactor(0, 0.01);
    for (QCPAxis* axis : {rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft)}) {
        axis->setTickLabelFont(smallFont(plot->font(), 10));
        axis->setLabelFont(smallFont(plot->font(), 11));
        axis->grid()->setSubGridVisible(false);
    }
    rect->axis(QCPAxis::atBottom)->setLabel(xLabel);
    rect->axis(QCPAxis::atLeft)->setLabel(yLabel);
    *legend = new QCPLegend;
    rect->insetLayout()->addElement(*legend, Qt::AlignBottom | Qt::AlignLeft);
    (*legend)->setLayer(QStringLiteral("legend"));
    (*legend)->setFont(smallFont(plot->font(), 10));
    (*legend)->setBrush(QColor(255, 255, 255, 220));
    (*legend)->setRowSpacing(-2);
    return rect;
}

} // namespace

EvalPlot::EvalPlot(QWidget* parent)
    : QWidget(parent)
    , m_plot(new QCustomPlot(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_plot);
    // The first panel's legend becomes the plot's main legend; every series picks its own.
    m_plot->setAutoAddPlottableToLegend(false);
    clear();
}

void EvalPlot::clear()
{
    m_plot->clearPlottables();
    m_plot->plotLayout()->clear();
    m_plot->plotLayout()->addElement(
        0, 0, new QCPTextElement(m_plot, QString(), smallFont(m_plot->font(), 15)));
    m_plot->plotLayout()->setRowStretchFactor(0, 0.01);
    m_series.clear();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void EvalPlot::setTitle(const QString& title)
{
    if (auto* text = qobject_cast<QCPTextElement*>(m_plot->plotLayout()->element(0, 0)))
        text->setText(title);
}

void EvalPlot::addCurvePanel(const QString& title, const QString& xLabel, const QString& yLabel,
                             const QVector<PlotCurve>& curves)
{
    QCPLegend* legend = nullptr;
    QCPAxisRect* rect = addPanel(m_plot, title, xLabel, yLabel, &legend);
    for (const PlotCurve& c : curves) {
        QCPGraph* graph =
            m_plot->addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
        graph->setData(c.x, c.y, /*alreadySorted=*/true);
        graph->setName(c.name);
        graph->setPen(QPen(c.colour, 2, c.dashed ? Qt::DashLine : Qt::SolidLine));
        graph->addToLegend(legend);
    }
    rect->axis(QCPAxis::atBottom)->setRange(0, 1);
    rect->axis(QCPAxis::atLeft)->setRange(0, 1.02);
    m_series.append(int(curves.size()));
    m_plot->replot(QCustomPlot::rpQueuedReplot); // on screen; save() draws by itself
}

void EvalPlot::addBarPanel(const QString& title, const QString& yLabel,
                           const QStringList& categories, const QVector<BarSeries>& series,
                           double maximum)
{
    QCPLegend* legend = nullptr;
    QCPAxisRect* rect = addPanel(m_plot, title, QString(), yLabel, &legend);
    legend->setVisible(series.size() > 1);
    rect->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignRight);
    QVector<double> ticks;
    for (int i = 0; i < categories.size(); ++i)
        ticks.append(i + 1);
    auto ticker = QSharedPointer<QCPAxisTickerText>::create();
    ticker->addTicks(ticks, categories);
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    x->setTicker(ticker);
    x->setTickLabelRotation(categories.size() > 5 ? 30 : 0);
    x->setRange(0.4, categories.size() + 0.6);
    x->grid()->setVisible(false);
    auto* group = new QCPBarsGroup(m_plot);
    double largest = 0;
    const double width = 0.8 / std::max<qsizetype>(series.size(), 1);
    for (const BarSeries& s : series) {
        auto* bars = new QCPBars(x, rect->axis(QCPAxis::atLeft));
        QVector<double> keys, values;
        for (int i = 0; i < s.values.size() && i < ticks.size(); ++i)
            if (std::isfinite(s.values[i])) {
                keys.append(ticks[i]);
                values.append(s.values[i]);
                largest = std::max(largest, s.values[i]);
            }
        bars->setData(keys, values, /*alreadySorted=*/true);
        bars->setName(s.name);
        bars->setWidth(width);
        bars->setPen(QPen(s.colour.darker(130)));
        bars->setBrush(s.colour);
        bars->setBarsGroup(group);
        bars->addToLegend(legend);
    }
    rect->axis(QCPAxis::atLeft)->setRange(0, maximum > 0 ? maximum : std::max(largest * 1.1, 1e-9));
    m_series.append(int(series.size()));
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

int EvalPlot::panelCount() const
{
    return int(m_series.size());
}

int EvalPlot::seriesCount(int index) const
{
    return m_series.value(index, 0);
}

bool EvalPlot::save(const QString& path, QSize size, QString* error) const
{
    const QString suffix = QFileInfo(path).suffix().toLower();
    bool ok = false;
    if (suffix == QLatin1String("png")) {
        ok = m_plot->savePng(path, size.width(), size.height());
    } else if (suffix == QLatin1String("pdf")) {
        ok = m_plot->savePdf(path, size.width(), size.height());
    } else if (suffix == QLatin1String("svg")) {
        ok = saveSvg(path, size);
    } else {
        if (error)
            *error = path + QStringLiteral(": the plot file must end in .png, .svg or .pdf");
        return false;
    }
    if (!ok && error)
        *error = path + QStringLiteral(": cannot write the plot");
    return ok;
}

bool EvalPlot::saveSvg(const QString& path, QSize size) const
{
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    QCPPainter painter;
    if (!painter.begin(&svg))
        return false;
    m_plot->toPainter(&painter, size.width(), size.height());
    return painter.end();
}

} // namespace hp::ui
