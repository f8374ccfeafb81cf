// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/eval/evalruns.h"

#include "core/eval/roibenchmark.h"
#include "db/evalrunrepository.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>

namespace hp::ui {
namespace {

constexpr qint64 kMaxCurvesBytes = qint64(256) << 20;

QString qs(const std::string& text)
{
    return QString::fromStdString(text);
}

/// "Overall 0%" for ROI id '1234' at dilation '0' (GT0 = 0 %, GT20 = 1 % slack).
QString roiTitle(const QString& category, const QString& variant)
{
    QString name = category;
    for (const core::RoiCategory& c : core::kRoiCategories)
        if (category == QLatin1String(c.id.data(), qsizetype(c.id.size())))
            name = QLatin1String(c.name.data(), qsizetype(c.name.size()));
    return name + (variant == QLatin1String("0") ? QStringLiteral(" 0%") : QStringLiteral(" 1%"));
}

/// Position of a ROI category in the paper's table order (unknown ids last).
int roiRank(const QString& category)
{
    for (std::size_t i = 0; i < core::kRoiCategories.size(); ++i)
        if (category == QLatin1String(core::kRoiCategories[i].id.data(),
                                      qsizetype(core::kRoiCategories[i].id.size())))
            return int(i);
    return int(core::kRoiCategories.size());
}

} // namespace

double EvalRunView::value(const EvalColumn& column) const
{
    const qsizetype i = columns.indexOf(column);
    return i < 0 ? qQNaN() : ap[i];
}

QString EvalRunView::sourceText() const
{
    QStringList lines;
    for (const auto& [name, path] : sources)
        lines << name + QStringLiteral(": ") + path;
    return lines.join(QLatin1Char('\n'));
}

QStringList evalBenchmarks()
{
    return {QStringLiteral("states"), QStringLiteral("roi"), QStringLiteral("gao")};
}

QString evalBenchmarkTitle(const QString& benchmark)
{
    if (benchmark == QLatin1String("states"))
        return QStringLiteral("EPIC-STATES mAP");
    if (benchmark == QLatin1String("roi"))
        return QStringLiteral("EPIC-ROI AP");
    return QStringLiteral("GAO mAP");
}

QVector<EvalRunView> loadEvalRuns(db::Connection& connection, const QString& benchmark)
{
    QVector<EvalRunView> runs;
    for (const db::EvalRunRecord& record :
         db::EvalRunRepository(connection).list(benchmark.toStdString())) {
        EvalRunView run;
        run.id = record.id;
        run.benchmark = qs(record.benchmark);
        run.split = qs(record.split);
        run.createdAt = qs(record.createdAt);
        try {
            const db::EvalRunValues values = db::evalRunValues(record);
            run.method = qs(values.method);
            run.mAP = values.mAP.value_or(qQNaN());
            for (const db::EvalApValue& a : values.ap) {
                const QString category = qs(a.category), variant = qs(a.variant);
                run.columns.push_back({category, variant,
                                       run.benchmark == QLatin1String("roi")
                                           ? roiTitle(category, variant)
                                           : category});
                run.ap.push_back(a.ap.value_or(qQNaN()));
            }
            for (const auto& [name, path] : values.sources)
                run.sources.push_back({qs(name), qs(path)});
            run.curvesFile = qs(values.curvesFile);
        } catch (const std::exception& e) {
            run.error = QString::fromUtf8(e.what());
        }
        runs.push_back(std::move(run));
    }
    return runs;
}

QVector<EvalColumn> evalColumns(const QVector<EvalRunView>& runs)
{
    QVector<EvalColumn> columns;
    for (const EvalRunView& run : runs)
        for (const EvalColumn& c : run.columns)
            if (!columns.contains(c))
                columns.push_back(c);
    const bool roi = !runs.isEmpty() && runs.front().benchmark == QLatin1String("roi");
    std::sort(columns.begin(), columns.end(), [roi](const EvalColumn& x, const EvalColumn& y) {
        if (roi) {
            const int rx = roiRank(x.category), ry = roiRank(y.category);
            if (rx != ry)
                return rx < ry;
            return x.variant.toInt() < y.variant.toInt();
        }
        return x.category < y.category;
    });
    return columns;
}

QVector<EvalDelta> compareEvalRuns(const EvalRunView& a, const EvalRunView& b)
{
    QVector<EvalDelta> rows;
    if (!qIsNaN(a.mAP) && !qIsNaN(b.mAP))
        rows.push_back(
            {{QString(), QString(), QStringLiteral("mAP")}, a.mAP, b.mAP, b.mAP - a.mAP});
    for (const EvalColumn& column : evalColumns({a, b})) {
        EvalDelta d{column, a.value(column), b.value(column)};
        d.delta = d.b - d.a; // NaN when either is NaN
        rows.push_back(d);
    }
    return rows;
}

bool readRoiCurves(const QString& path, QVector<RoiCurveData>* curves, QString* error)
{
    const auto fail = [&](const QString& reason) {
        if (error)
            *error = path + QStringLiteral(": ") + reason;
        return false;
    };
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return fail(file.errorString());
    if (file.size() > kMaxCurvesBytes)
        return fail(QStringLiteral("%1 bytes, more than a curves file can be").arg(file.size()));
    QJsonParseError parse;
    const QJsonDocument doc = QJsonDocument::fromJson(file.readAll(), &parse);
    if (doc.isNull())
        return fail(
            QStringLiteral("not JSON at offset %1: %2").arg(parse.offset).arg(parse.errorString()));
    const QJsonValue list = doc.object().value(QStringLiteral("curves"));
    if (!list.isArray())
        return fail(QStringLiteral("no \"curves\" array"));
    curves->clear();
    for (const QJsonValue& item : list.toArray()) {
        const QJsonObject o = item.toObject();
        RoiCurveData c;
        c.category = o.value(QStringLiteral("category")).toString();
        c.name = o.value(QStringLiteral("name")).toString();
        c.dilation = o.value(QStringLiteral("dilation")).toInt();
        const QJsonArray recall = o.value(QStringLiteral("recall")).toArray();
        const QJsonArray precision = o.value(QStringLiteral("precision")).toArray();
        if (recall.size() != precision.size())
            return fail(QStringLiteral("curve %1 (dilation %2): %3 recall values, %4 precision")
                            .arg(c.category)
                            .arg(c.dilation)
                            .arg(recall.size())
                            .arg(precision.size()));
        for (qsizetype i = 0; i < recall.size(); ++i) {
            c.recall.push_back(recall[i].toDouble());
            c.precision.push_back(precision[i].toDouble());
        }
        curves->push_back(std::move(c));
    }
    return true;
}

} // namespace hp::ui
