// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/jobrepository.h"

#include <QAbstractTableModel>

#include <functional>
#include <vector>

namespace hp::ui {

/// Every job stored in the project (db jobs table, newest first): those started from this
/// GUI, from earlier sessions and from headless `handprobe` commands. refresh() re-reads the
/// rows and updates in place (no reset while the set of jobs is unchanged, so selection and
/// scroll survive the 1 Hz polling). A "running" job whose process is gone shows as "lost".
class JobHistoryModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column {
        IdColumn,
        KindColumn,
        TitleColumn,
        StatusColumn,
        ProgressColumn,
        StageColumn,
        RateColumn,
        CreatedColumn,
        ErrorColumn,
        ColumnCount
    };
    enum Role {
        JobIdRole = Qt::UserRole + 1, ///< qint64
        StatusRole,   ///< QString: queued, running, succeeded, failed, canceled, lost
        ProgressRole, ///< double in [0, 1]
        ConfigRole,   ///< QString: the job's JSON config
        KindRole,     ///< QString
        PidRole,      ///< qint64 (0: none)
    };
    /// Decides whether a process id is alive (tests replace it).
    using AliveCheck = std::function<bool(qint64)>;

    explicit JobHistoryModel(QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

    /// Replaces the rows with `jobs` (newest first, as JobRepository::list gives them).
    void setJobs(std::vector<db::JobRecord> jobs);
    void setAliveCheck(AliveCheck check) { m_alive = std::move(check); }
    const db::JobRecord* job(int row) const;
    int rowOf(qint64 jobId) const;
    /// The displayed status: the stored one, or "lost" for a running job without a process.
    QString status(const db::JobRecord& job) const;

private:
    std::vector<db::JobRecord> m_jobs;
    AliveCheck m_alive;
};

/// "2 min 05 s" for an ETA in seconds; empty for negative or unknown values.
QString formatDuration(double seconds);

} // namespace hp::ui
