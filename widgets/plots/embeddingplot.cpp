// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/plots/embeddingplot.h"

// qcustomplot.h spells `signals` and `foreach`, which the build's QT_NO_KEYWORDS removes.
#define signals Q_SIGNALS
#define foreach Q_FOREACH
#include <qcustomplot.h>
#undef foreach
#undef signals

#include <QMouseEvent>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

namespace hp::ui {

QColor categoryColour(int category)
{
    static const QColor palette[] = {
        QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
        QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
        QColor(188, 189, 34),  QColor(23, 190, 207)};
    if (category < 0)
        return QColor(160, 160, 160);
    if (category < 10)
        return palette[category];
    return QColor::fromHsvF(std::fmod(category * 0.618034, 1.0), 0.65, 0.85);
}

EmbeddingPlot::EmbeddingPlot(QWidget* parent)
    : QWidget(parent)
    , m_plot(new QCustomPlot(this))
    , m_lasso(nullptr)
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_plot);
    m_plot->setInteractions(QCP::iRangeZoom); // the left drag is the lasso
    m_plot->setMouseTracking(true);
    m_plot->installEventFilter(this);
    m_plot->legend->setVisible(true);
    m_plot->legend->setBrush(QColor(255, 255, 255, 220));
    m_plot->xAxis->setTickLabels(false);
    m_plot->yAxis->setTickLabels(false);
    setMinimumSize(300, 240);
    rebuild();
}

void EmbeddingPlot::setPoints(const QVector<float>& xy, const QVector<int>& category,
                              const QStringList& names)
{
    m_xy = xy;
    m_category = category;
    m_category.resize(xy.size() / 2, -1);
    m_names = names;
    m_selection.clear();
    rebuild();
    m_plot->rescaleAxes();
    for (QCPAxis* axis : {m_plot->xAxis, m_plot->yAxis})
        axis->scaleRange(1.08, axis->range().center());
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

int EmbeddingPlot::graphCount() const
{
    return m_plot->graphCount();
}

void EmbeddingPlot::rebuild()
{
    m_plot->clearGraphs();
    m_plot->clearPlottables();
    int categories = int(m_names.size());
    for (int c : m_category)
        categories = std::max(categories, c + 1);
    QVector<QVector<double>> xs(categories + 1), ys(categories + 1);
    for (int i = 0; i < pointCount(); ++i) {
        const int c = m_category[i] < 0 ? categories : m_category[i];
        xs[c] << m_xy[2 * i];
        ys[c] << m_xy[2 * i + 1];
    }
    const double dot = pointCount() > 5000 ? 3 : 5;
    for (int c = 0; c <= categories; ++c) {
        if (xs[c].isEmpty())
            continue;
        QCPGraph* g = m_plot->addGraph();
        g->setLineStyle(QCPGraph::lsNone);
        g->setScatterStyle(
            QCPScatterStyle(QCPScatterStyle::ssDisc, categoryColour(c < categories ? c : -1), dot));
        g->setName(c < categories ? m_names.value(c, QStringLiteral("%1").arg(c)) : tr("(none)"));
        g->setData(xs[c], ys[c]);
    }
    if (!m_selection.isEmpty()) {
        QVector<double> sx, sy;
        for (int i : m_selection) {
            sx << m_xy[2 * i];
            sy << m_xy[2 * i + 1];
        }
        QCPGraph* g = m_plot->addGraph();
        g->setLineStyle(QCPGraph::lsNone);
        g->setScatterStyle(
            QCPScatterStyle(QCPScatterStyle::ssCircle, QPen(Qt::black, 1.5), Qt::NoBrush, dot + 3));
        g->setName(tr("selected (%1)").arg(m_selection.size()));
        g->setData(sx, sy);
    }
    m_lasso = new QCPCurve(m_plot->xAxis, m_plot->yAxis);
    m_lasso->setPen(QPen(Qt::black, 1, Qt::DashLine));
    m_lasso->removeFromLegend();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

QVector<int> EmbeddingPlot::selectInPolygon(const QPolygonF& polygon)
{
    m_selection.clear();
    const QRectF bounds = polygon.boundingRect();
    for (int i = 0; i < pointCount(); ++i) {
        const QPointF p(m_xy[2 * i], m_xy[2 * i + 1]);
        if (bounds.contains(p) && polygon.containsPoint(p, Qt::OddEvenFill))
            m_selection << i;
    }
    rebuild();
    Q_EMIT selectionChanged(m_selection);
    return m_selection;
}

QPointF EmbeddingPlot::pointPosition(int index) const
{
    return QPointF(m_plot->xAxis->coordToPixel(m_xy[2 * index]),
                   m_plot->yAxis->coordToPixel(m_xy[2 * index + 1])) +
           m_plot->pos();
}

int EmbeddingPlot::pointAt(QPointF pos, double radius) const
{
    const QPointF local = pos - m_plot->pos();
    int best = -1;
    double bestD2 = radius * radius;
    for (int i = 0; i < pointCount(); ++i) {
        const double dx = m_plot->xAxis->coordToPixel(m_xy[2 * i]) - local.x();
        const double dy = m_plot->yAxis->coordToPixel(m_xy[2 * i + 1]) - local.y();
        const double d2 = dx * dx + dy * dy;
        if (d2 <= bestD2) {
            bestD2 = d2;
            best = i;
        }
    }
    return best;
}

bool EmbeddingPlot::eventFilter(QObject* watched, QEvent* event)
{
    if (watched != m_plot)
        return QWidget::eventFilter(watched, event);
    auto* mouse = dynamic_cast<QMouseEvent*>(event);
    if (!mouse)
        return false;
    const QPointF pos = mouse->position();
    const QPointF coord(m_plot->xAxis->pixelToCoord(pos.x()), m_plot->yAxis->pixelToCoord(pos.y()));
    switch (event->type()) {
    case QEvent::MouseButtonPress:
        if (mouse->button() != Qt::LeftButton)
            return false;
        m_lassoActive = true;
        m_lassoPoints = {coord};
        return true;
    case QEvent::MouseMove:
        if (m_lassoActive) {
            m_lassoPoints << coord;
            QVector<double> xs, ys;
            for (const QPointF& p : m_lassoPoints) {
                xs << p.x();
                ys << p.y();
            }
            m_lasso->setData(xs, ys);
            m_plot->replot(QCustomPlot::rpQueuedReplot);
            return true;
        }
        if (const int index = pointAt(pos + m_plot->pos()); index != m_hovered || index >= 0) {
            m_hovered = index;
            Q_EMIT hovered(index, mouse->globalPosition().toPoint());
        }
        return false;
    case QEvent::MouseButtonRelease:
        if (!m_lassoActive || mouse->button() != Qt::LeftButton)
            return false;
        m_lassoActive = false;
        if (m_lassoPoints.size() >= 3)
            selectInPolygon(m_lassoPoints);
        else
            m_lasso->data()->clear();
        m_plot->replot(QCustomPlot::rpQueuedReplot);
        return true;
    default:
        return false;
    }
}

bool EmbeddingPlot::savePng(const QString& path, QSize size, QString* error) const
{
    if (m_plot->savePng(path, size.width(), size.height()))
        return true;
    if (error)
        *error = tr("%1: cannot write the PNG").arg(path);
    return false;
}

} // namespace hp::ui
