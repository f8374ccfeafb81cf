// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/eval/evalruns.h"

#include <QMap>
#include <QWidget>

class QComboBox;
class QLabel;
class QTabWidget;
class QTableWidget;

namespace hp::ui {

class EvalPlot;
class ProjectSession;

/// The evaluation dashboard: the project's stored runs (`handprobe eval ... --project`) as the
/// paper's tables, one tab per benchmark (EPIC-STATES mAP, EPIC-ROI AP at 0 % / 1 % slack,
/// GAO mAP), one row per run, AP in percent; every cell's tooltip names the files the number
/// came from and its context menu opens their folder or copies their path. The selected run
/// (A) is drawn below: AP per category, and for EPIC-ROI its precision-recall curves when the
/// run stored a curves file. "Compare with" picks a second run (B) of the same benchmark: the
/// per-category deltas B - A are listed and both runs' bars are drawn side by side.
/// Reloads when a project opens or "eval" data changes. GUI thread only.
class EvalView : public QWidget {
    Q_OBJECT
public:
    explicit EvalView(ProjectSession& session, QWidget* parent = nullptr);

    /// Re-reads the runs of the open project.
    void reload();
    /// Shows run `a` (selected in its table) compared with run `b` (0: none). False when a run
    /// is not listed or they are of different benchmarks.
    bool compare(qint64 a, qint64 b);

    /// The table of `benchmark` ('states', 'roi', 'gao'), or nullptr.
    QTableWidget* table(const QString& benchmark) const { return m_tables.value(benchmark); }
    QTableWidget* deltaTable() const noexcept { return m_deltas; }
    EvalPlot* plot() const noexcept { return m_plot; }
    QTabWidget* tabs() const noexcept { return m_tabs; }
    /// The runs listed for `benchmark`, in table row order.
    QVector<EvalRunView> runs(const QString& benchmark) const { return m_runs.value(benchmark); }

private:
    void fillTable(const QString& benchmark);
    void showRun(const QString& benchmark, int row);
    void refillCompareChoices();
    void showComparison();
    void showSourceMenu(QTableWidget* table, const QPoint& pos);
    const EvalRunView* findRun(qint64 id) const;

    ProjectSession& m_session;
    QMap<QString, QVector<EvalRunView>> m_runs;
    QMap<QString, QTableWidget*> m_tables;
    QTabWidget* m_tabs;
    QComboBox* m_compare;
    QTableWidget* m_deltas;
    EvalPlot* m_plot;
    QLabel* m_status;
    qint64 m_current = 0; ///< run A
};

} // namespace hp::ui
