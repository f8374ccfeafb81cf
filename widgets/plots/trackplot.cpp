// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/plots/trackplot.h"

#include "core/tracks/handmotion.h"
#include "core/tracks/medianfilter.h"
#include "widgets/tracks/trackanalysis.h"

// qcustomplot.h spells `signals` and `foreach`, which the build's QT_NO_KEYWORDS removes.
#define signals Q_SIGNALS
#define foreach Q_FOREACH
#include <qcustomplot.h>
#undef foreach
#undef signals

#include <QGridLayout>
#include <QLabel>

#include <algorithm>
#include <cmath>

namespace hp::ui {
namespace {

/// The detector frame the HOA boxes are normalised to (reference §0).
constexpr double kDetectorWidth = 456;
constexpr double kDetectorHeight = 256;
/// The mining's median window (reference §2.1 `filter_and_dilate_track`).
constexpr int kMedianWindow = 10;

QVector<double> medianOf(const QVector<double>& x, bool upperMedian)
{
    const std::vector<double> out =
        core::medianFilter(std::span(x.constData(), std::size_t(x.size())), kMedianWindow,
                           upperMedian ? core::EvenMedian::Upper : core::EvenMedian::Mean);
    return QVector<double>(out.begin(), out.end());
}

QCPGraph* addGraph(QCustomPlot* plot, const QString& name, const QColor& colour,
                   Qt::PenStyle style = Qt::SolidLine, double width = 1.5)
{
    QCPGraph* graph = plot->addGraph();
    graph->setName(name);
    graph->setPen(QPen(colour, width, style));
    return graph;
}

void styleAxes(QCustomPlot* plot, const QString& yLabel)
{
    plot->xAxis->setLabel(QObject::tr("frame"));
    plot->yAxis->setLabel(yLabel);
    QFont small = plot->font();
    small.setPixelSize(10);
    for (QCPAxis* axis : {plot->xAxis, plot->yAxis}) {
        axis->setTickLabelFont(small);
        axis->setLabelFont(small);
    }
    plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    plot->axisRect()->setRangeDrag(Qt::Horizontal);
    plot->axisRect()->setRangeZoom(Qt::Horizontal);
}

/// A legend for `plot`'s graphs as a label beside it: a Qt layout gives it the room its text
/// needs (QCustomPlot's own legend, laid out in the plot, overflowed the widget when the plot
/// was short or narrow), and it never hides a curve.
QLabel* legendFor(const QCustomPlot& plot)
{
    QString rows;
    for (int i = 0; i < plot.graphCount(); ++i) {
        const QCPGraph& graph = *plot.graph(i);
        const QPen pen = graph.pen();
        const QString swatch =
            pen.style() == Qt::SolidLine
                ? (graph.scatterStyle().isNone() ? QStringLiteral("━━") : QStringLiteral("─●─"))
                : QStringLiteral("╍╍");
        rows += QStringLiteral("<tr><td style=\"color:%1\">%2&nbsp;</td><td>%3</td></tr>")
                    .arg(pen.color().name(), swatch, graph.name().toHtmlEscaped());
    }
    auto* label = new QLabel(
        QStringLiteral("<table cellspacing=\"0\" cellpadding=\"0\">%1</table>").arg(rows));
    QFont small = label->font();
    small.setPixelSize(10);
    label->setFont(small);
    label->setTextFormat(Qt::RichText);
    label->setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
    label->setContentsMargins(4, 0, 4, 0);
    label->setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Minimum);
    return label;
}

QCPItemStraightLine* addCursor(QCustomPlot* plot)
{
    auto* line = new QCPItemStraightLine(plot);
    line->setPen(QPen(QColor(0xdc, 0x26, 0x26), 1.5));
    line->point1->setCoords(0, 0);
    line->point2->setCoords(0, 1);
    line->setVisible(false);
    return line;
}

} // namespace

TrackPlotSeries trackPlotSeries(const TrackAnalysis& analysis, bool upperMedian)
{
    TrackPlotSeries s;
    const std::size_t n = analysis.objectBoxes.size();
    for (std::size_t e = 0; e < n; ++e) {
        const core::Box& b = analysis.objectBoxes[e];
        s.frames.push_back(analysis.entryFrames[e]);
        s.rawWidth.push_back(b.width() * kDetectorWidth);
        s.rawHeight.push_back(b.height() * kDetectorHeight);
        // The square is clipped to the frame, so its side is the larger clipped extent.
        const core::Box& q = analysis.objectSquares[e];
        s.squareSide.push_back(std::max(q.width() * kDetectorWidth, q.height() * kDetectorHeight));
    }
    s.medianWidth = medianOf(s.rawWidth, upperMedian);
    s.medianHeight = medianOf(s.rawHeight, upperMedian);
    for (const core::ObjectTrackSample& sample : analysis.mined.samples) {
        if (!sample.hand)
            continue;
        const std::optional<core::HandMotion> m =
            core::handMotion(sample.object.box, sample.hand->box);
        if (!m)
            continue;
        s.handFrames.push_back(sample.frame);
        for (std::size_t j = 0; j < 4; ++j)
            s.motion[j].push_back((*m)[j]);
    }
    return s;
}

TrackPlot::TrackPlot(QWidget* parent)
    : QWidget(parent)
    , m_size(new QCustomPlot(this))
    , m_motion(new QCustomPlot(this))
{
    styleAxes(m_size, tr("box size (px)"));
    styleAxes(m_motion, tr("h^m"));
    addGraph(m_size, tr("width"), QColor(0x93, 0xc5, 0xfd), Qt::SolidLine, 1);
    addGraph(m_size, tr("height"), QColor(0xfd, 0xba, 0x74), Qt::SolidLine, 1);
    addGraph(m_size, tr("width, median 10"), QColor(0x1d, 0x4e, 0xd8), Qt::SolidLine, 2);
    addGraph(m_size, tr("height, median 10"), QColor(0xc2, 0x41, 0x0c), Qt::SolidLine, 2);
    addGraph(m_size, tr("dilated square"), QColor(0x15, 0x80, 0x3d), Qt::DashLine, 2);
    const QColor motionColours[] = {QColor(0x25, 0x63, 0xeb), QColor(0xea, 0x58, 0x0c),
                                    QColor(0x16, 0xa3, 0x4a), QColor(0x93, 0x33, 0xea)};
    const QString motionNames[] = {tr("Δx / W_o"), tr("Δy / H_o"), tr("W_h / W_o"),
                                   tr("H_h / H_o")};
    for (int j = 0; j < 4; ++j) {
        QCPGraph* g = addGraph(m_motion, motionNames[j], motionColours[j]);
        g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 4));
    }
    m_sizeCursor = addCursor(m_size);
    m_motionCursor = addCursor(m_motion);
    m_sizeLegend = legendFor(*m_size);
    m_motionLegend = legendFor(*m_motion);
    auto* layout = new QGridLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(m_size, 0, 0);
    layout->addWidget(m_sizeLegend, 0, 1);
    layout->addWidget(m_motion, 1, 0);
    layout->addWidget(m_motionLegend, 1, 1);
    layout->setColumnStretch(0, 1);
    // One frame axis for both plots.
    connect(m_size->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
            [this](const QCPRange& range) {
                if (m_motion->xAxis->range() != range) {
                    m_motion->xAxis->setRange(range);
                    m_motion->replot(QCustomPlot::rpQueuedReplot);
                }
            });
    connect(m_motion->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
            [this](const QCPRange& range) {
                if (m_size->xAxis->range() != range) {
                    m_size->xAxis->setRange(range);
                    m_size->replot(QCustomPlot::rpQueuedReplot);
                }
            });
    for (QCustomPlot* plot : {m_size, m_motion})
        connect(plot, &QCustomPlot::mouseDoubleClick, this, [this, plot](QMouseEvent* event) {
            Q_EMIT frameClicked(
                qint64(std::llround(plot->xAxis->pixelToCoord(event->position().x()))));
        });
    setMinimumHeight(220);
    setToolTip(tr("Wheel: zoom frames · drag: pan · double-click: show that frame"));
    clear();
}

void TrackPlot::setSeries(const TrackPlotSeries& s)
{
    m_size->graph(0)->setData(s.frames, s.rawWidth, true);
    m_size->graph(1)->setData(s.frames, s.rawHeight, true);
    m_size->graph(2)->setData(s.frames, s.medianWidth, true);
    m_size->graph(3)->setData(s.frames, s.medianHeight, true);
    m_size->graph(4)->setData(s.frames, s.squareSide, true);
    for (int j = 0; j < 4; ++j)
        m_motion->graph(j)->setData(s.handFrames, s.motion[std::size_t(j)], true);
    m_size->rescaleAxes();
    m_motion->yAxis->rescale();
    if (s.handFrames.isEmpty())
        m_motion->yAxis->setRange(-1, 2);
    m_size->yAxis->setRangeLower(0);
    m_size->yAxis->scaleRange(1.1, m_size->yAxis->range().center());
    m_size->yAxis->setRangeLower(0);
    m_motion->yAxis->scaleRange(1.15, m_motion->yAxis->range().center());
    if (!s.frames.isEmpty())
        m_size->xAxis->setRange(s.frames.front() - 2, s.frames.back() + 2);
    m_size->replot();
    m_motion->replot();
}

void TrackPlot::clear()
{
    setSeries({});
    m_size->xAxis->setRange(0, 1);
    m_size->yAxis->setRange(0, 1);
    m_sizeCursor->setVisible(false);
    m_motionCursor->setVisible(false);
    m_size->replot();
    m_motion->replot();
}

void TrackPlot::setCurrentFrame(double frame)
{
    for (QCPItemStraightLine* line : {m_sizeCursor, m_motionCursor}) {
        line->point1->setCoords(frame, 0);
        line->point2->setCoords(frame, 1);
        line->setVisible(true);
    }
    m_size->replot(QCustomPlot::rpQueuedReplot);
    m_motion->replot(QCustomPlot::rpQueuedReplot);
}

std::pair<int, int> TrackPlot::graphCounts() const
{
    return {m_size->graphCount(), m_motion->graphCount()};
}

int TrackPlot::sizePointCount() const
{
    return m_size->graph(0)->dataCount();
}

} // namespace hp::ui
