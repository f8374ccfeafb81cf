// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/plots/benchmarkplots.h"

#include "core/eval/gaobenchmark.h"
#include "core/eval/roibenchmark.h"
#include "core/eval/statesbenchmark.h"
#include "widgets/plots/evalplot.h"

#include <cmath>

namespace hp::ui {
namespace {

/// Distinct, print-friendly colours (Tableau 10).
QColor paletteColour(int i)
{
    static const QColor colours[] = {
        QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
        QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
        QColor(188, 189, 34),  QColor(23, 190, 207)};
    return colours[i % 10];
}

QString percent(double ap)
{
    return std::isfinite(ap) ? QString::number(100 * ap, 'f', 1) : QStringLiteral("n/a");
}

} // namespace

void showRoiReport(EvalPlot& plot, const core::RoiReport& report, const QString& method)
{
    plot.clear();
    plot.setTitle(
        QStringLiteral("EPIC-ROI %1: %2").arg(QString::fromStdString(report.split), method));
    QVector<PlotCurve> curves;
    QStringList categories;
    QVector<BarSeries> bars = {{QStringLiteral("0% slack"), {}, paletteColour(0)},
                               {QStringLiteral("1% slack"), {}, paletteColour(1)}};
    for (std::size_t c = 0; c < core::kRoiCategories.size(); ++c) {
        const QString name = QString::fromUtf8(core::kRoiCategories[c].name.data(),
                                               qsizetype(core::kRoiCategories[c].name.size()));
        categories.append(name);
        for (std::size_t d = 0; d < core::kRoiDilations.size(); ++d) {
            const core::RoiCurve& r = report.at(core::kRoiCategories[c].id, core::kRoiDilations[d]);
            PlotCurve curve;
            curve.name = QStringLiteral("%1 %2% (%3)").arg(name).arg(d).arg(percent(r.ap));
            for (const core::PrPoint& p : core::sortedByRecall(r.curve)) {
                curve.x.append(p.recall);
                curve.y.append(p.precision);
            }
            curve.colour = paletteColour(int(c) + 2);
            curve.dashed = d == 1;
            curves.append(curve);
            bars[int(d)].values.append(100 * r.ap);
        }
    }
    plot.addCurvePanel(QStringLiteral("Precision-recall"), QStringLiteral("recall"),
                       QStringLiteral("precision"), curves);
    plot.addBarPanel(QStringLiteral("Average precision (%)"), QStringLiteral("AP (%)"), categories,
                     bars, 100);
}

void showGaoReport(EvalPlot& plot, const core::GaoReport& report, const QString& method)
{
    plot.clear();
    plot.setTitle(QStringLiteral("GAO %1: %2, mAP %3%")
                      .arg(QString::fromStdString(report.split), method, percent(report.mAP)));
    QStringList categories;
    BarSeries ap{report.chance ? QStringLiteral("chance") : method, {}, paletteColour(0)};
    BarSeries chance{QStringLiteral("chance"), {}, paletteColour(7)};
    for (const core::GaoGraspAp& g : report.grasps) {
        const std::string_view name = core::gaoGraspName(g.grasp);
        categories.append(QString::fromUtf8(name.data(), qsizetype(name.size())));
        ap.values.append(100 * g.ap);
        chance.values.append(100 * g.chance);
    }
    QVector<BarSeries> series{ap};
    if (!report.chance)
        series.append(chance);
    plot.addBarPanel(QStringLiteral("AP per grasp (%)"), QStringLiteral("AP (%)"), categories,
                     series, 100);
}

void showStatesReport(EvalPlot& plot, const core::StatesReport& report, const QString& method)
{
    plot.clear();
    plot.setTitle(QStringLiteral("EPIC-STATES %1: %2, mAP %3%")
                      .arg(QString::fromStdString(report.split), method,
                           percent(report.result.mAP.value_or(NAN))));
    QStringList categories;
    BarSeries ap{method, {}, paletteColour(0)};
    for (std::size_t k = 0; k < core::kObjectStateCount; ++k) {
        const std::string_view name = core::stateName(core::ObjectState(k));
        categories.append(QString::fromUtf8(name.data(), qsizetype(name.size())));
        const auto& value = report.result.states[k].ap;
        ap.values.append(value ? 100 * *value : NAN);
    }
    plot.addBarPanel(QStringLiteral("AP per state (%)"), QStringLiteral("AP (%)"), categories, {ap},
                     100);
}

} // namespace hp::ui
