// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSlider;
class QTableView;
class QTimer;

namespace hp::ui {

class JobHistoryModel;
class LossPlot;
class ProjectSession;

/// The training view: every job of the project (GUI-started, headless, from earlier
/// sessions) with status, stage, progress, rate and ETA; the metric curves of the selected
/// jobs overlaid (raw and smoothed; PNG/CSV export); the log of the current job; New job
/// (the launcher), Clone, Resume and Cancel. Headless jobs are re-attached by polling the
/// project file once a second while the view is visible (short read queries, no stall).
class TrainingView : public QWidget {
    Q_OBJECT
public:
    explicit TrainingView(ProjectSession& session, QWidget* parent = nullptr);

    JobHistoryModel* model() const noexcept { return m_model; }
    LossPlot* plot() const noexcept { return m_plot; }
    QTableView* table() const noexcept { return m_table; }
    QComboBox* seriesBox() const noexcept { return m_series; }

    /// Re-reads jobs, the selected jobs' metric series and the current job's log.
    void refresh();
    /// The `handprobe` executable that started jobs run (default: this application's file);
    /// a driver that is not handprobe itself (bench_gui_tour) points it at the real one.
    void setExecutable(const QString& path) { m_executable = path; }

protected:
    void showEvent(QShowEvent* event) override;
    void hideEvent(QHideEvent* event) override;

private:
    void refreshPlot();
    void refreshDetails();
    void updateButtons();
    void newJob();
    void cloneJob(bool resume);
    void cancelJob();
    void startJob(const QString& kind, const QJsonObject& config);
    void exportPlot(bool csv);
    QList<qint64> selectedJobs() const;

    ProjectSession& m_session;
    JobHistoryModel* m_model;
    QTableView* m_table;
    LossPlot* m_plot;
    QComboBox* m_series;
    QSlider* m_smoothing;
    QPlainTextEdit* m_log;
    QProgressBar* m_progress;
    QLabel* m_detail;
    QPushButton* m_clone;
    QPushButton* m_resume;
    QPushButton* m_cancel;
    QTimer* m_timer;
    QString m_executable;
    qint64 m_logJob = 0;
    std::size_t m_logLines = 0;
};

} // namespace hp::ui
