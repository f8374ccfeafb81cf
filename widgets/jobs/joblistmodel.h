// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractTableModel>
#include <QString>

#include <vector>

namespace hp::ui {

/// The jobs of this session, newest first (row 0), so a short dock shows the job just
/// started rather than the oldest ones; rows are inserted, never reordered, so a view's
/// selection (persistent indexes) stays on its job. Failed and cancelled jobs stay listed
/// (with their error) until dismissed, so a failure is never silent.
class JobListModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { TitleColumn, StatusColumn, ProgressColumn, StageColumn, ColumnCount };
    enum Role {
        JobIdRole = Qt::UserRole + 1, ///< int: the JobRunner id
        ProgressRole,                 ///< double in [0,1]
        StatusRole,                   ///< QString: queued, running, succeeded, failed, canceled
        ErrorRole,                    ///< QString: one-line failure message, empty otherwise
    };

    explicit JobListModel(QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

    /// Inserts job `jobId` as row 0, queued.
    void addJob(int jobId, const QString& title);
    void setRunning(int jobId);
    void setProgress(int jobId, double fraction, const QString& stage, const QString& rateText);
    void setFinished(int jobId, const QString& status, const QString& message);
    /// Removes finished jobs (the "Clear finished" action).
    void clearFinished();
    int rowOf(int jobId) const;

private:
    struct Row {
        int id = 0;
        QString title;
        QString status = QStringLiteral("queued");
        double progress = 0;
        QString stage;
        QString rateText;
        QString error;
    };
    void changed(int row);

    std::vector<Row> m_rows;
};

} // namespace hp::ui
