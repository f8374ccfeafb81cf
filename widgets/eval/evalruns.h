// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>
#include <QVector>

#include <cstdint>

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// One column of a benchmark's table: a state, a grasp, or an EPIC-ROI category at one slack.
struct EvalColumn {
    QString category; ///< key in the result's "ap" ('open', 'G01', ROI id '1234')
    QString variant;  ///< ROI dilation ('0', '20'); empty otherwise
    QString title;    ///< header text ('open', 'Overall 0%')

    friend bool operator==(const EvalColumn&, const EvalColumn&) = default;
};

/// A stored evaluation run as the dashboard shows it (from db::evalRunValues).
struct EvalRunView {
    qint64 id = 0;
    QString benchmark; ///< 'states', 'roi', 'gao'
    QString split;
    QString method;
    QString createdAt;
    double mAP = qQNaN(); ///< NaN: none (ROI)
    QVector<EvalColumn> columns;
    QVector<double> ap; ///< one per column, NaN: no positives
    /// (input name, path) of every file the numbers came from.
    QVector<QPair<QString, QString>> sources;
    QString curvesFile; ///< ROI precision-recall curves, empty when not stored
    QString error;      ///< set when the stored JSON could not be read (the run has no values)

    /// AP of `column`, NaN when the run does not have it.
    double value(const EvalColumn& column) const;
    /// The source paths, one per line ("name: path"), for tooltips.
    QString sourceText() const;
};

/// The benchmarks in the order of the paper's tables: 'states', 'roi', 'gao'.
QStringList evalBenchmarks();
/// "EPIC-STATES mAP", "EPIC-ROI AP", "GAO mAP".
QString evalBenchmarkTitle(const QString& benchmark);

/// Every run of `benchmark` in the project, in id order. A run whose JSON is damaged is kept
/// with `error` set. Throws db::Error on a read failure. GUI thread or any one thread per
/// connection.
QVector<EvalRunView> loadEvalRuns(db::Connection& connection, const QString& benchmark);

/// The table's columns for `runs` of one benchmark: ROI in the paper's order (Overall, COCO
/// objects, ..., each at 0 % then 1 % slack), states and grasps sorted by name; only columns
/// that some run has.
QVector<EvalColumn> evalColumns(const QVector<EvalRunView>& runs);

/// One row of a run-vs-run comparison.
struct EvalDelta {
    EvalColumn column;
    double a = qQNaN();
    double b = qQNaN();
    double delta = qQNaN(); ///< b - a; NaN when either is missing
};

/// Per column of either run (evalColumns order), b's AP minus a's, with the mAP first when
/// both runs have one (column title "mAP"). Pure.
QVector<EvalDelta> compareEvalRuns(const EvalRunView& a, const EvalRunView& b);

/// One precision-recall curve of an EPIC-ROI run.
struct RoiCurveData {
    QString category; ///< ROI id ('1234')
    QString name;     ///< 'Overall'
    int dilation = 0; ///< 0 or 20 px
    QVector<double> recall;
    QVector<double> precision;
};

/// Reads the curves file of `eval roi --curves` ({"curves": [{category, name, dilation,
/// recall, precision}]}). Returns false with `error` ("path: reason") when it is missing or
/// malformed; files over 256 MiB are refused.
bool readRoiCurves(const QString& path, QVector<RoiCurveData>* curves, QString* error);

} // namespace hp::ui
