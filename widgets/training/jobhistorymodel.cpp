// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/training/jobhistorymodel.h"

#include "widgets/launcher/headlessjob.h"

#include <QBrush>
#include <QColor>

#include <cmath>

namespace hp::ui {

QString formatDuration(double seconds)
{
    if (!(seconds >= 0) || !std::isfinite(seconds))
        return {};
    const auto s = qint64(std::llround(seconds));
    if (s < 60)
        return QStringLiteral("%1 s").arg(s);
    if (s < 3600)
        return QStringLiteral("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QLatin1Char('0'));
    return QStringLiteral("%1 h %2 min")
        .arg(s / 3600)
        .arg((s % 3600) / 60, 2, 10, QLatin1Char('0'));
}

JobHistoryModel::JobHistoryModel(QObject* parent)
    : QAbstractTableModel(parent)
    , m_alive(processAlive)
{
}

int JobHistoryModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : int(m_jobs.size());
}

int JobHistoryModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QString JobHistoryModel::status(const db::JobRecord& job) const
{
    if (job.status == db::JobStatus::Running && job.pid && !m_alive(*job.pid))
        return QStringLiteral("lost");
    const std::string_view name = db::jobStatusName(job.status);
    return QString::fromLatin1(name.data(), qsizetype(name.size()));
}

QVariant JobHistoryModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= int(m_jobs.size()))
        return {};
    const db::JobRecord& j = m_jobs[std::size_t(index.row())];
    switch (role) {
    case JobIdRole:
        return qint64(j.id);
    case StatusRole:
        return status(j);
    case ProgressRole:
        return j.progress;
    case ConfigRole:
        return QString::fromStdString(j.config);
    case KindRole:
        return QString::fromStdString(j.kind);
    case PidRole:
        return qint64(j.pid.value_or(0));
    case Qt::ToolTipRole:
        if (!j.error.empty())
            return QString::fromStdString(j.error);
        return QString::fromStdString(j.title);
    case Qt::ForegroundRole:
        if (index.column() == StatusColumn || index.column() == ErrorColumn) {
            const QString s = status(j);
            if (s == QLatin1String("failed") || s == QLatin1String("lost"))
                return QBrush(QColor(176, 0, 32));
            if (s == QLatin1String("succeeded"))
                return QBrush(QColor(30, 120, 50));
        }
        return {};
    case Qt::TextAlignmentRole:
        if (index.column() == IdColumn || index.column() == ProgressColumn)
            return int(Qt::AlignRight | Qt::AlignVCenter);
        return {};
    case Qt::DisplayRole:
        break;
    default:
        return {};
    }
    switch (index.column()) {
    case IdColumn:
        return qint64(j.id);
    case KindColumn:
        return QString::fromStdString(j.kind);
    case TitleColumn:
        return QString::fromStdString(j.title);
    case StatusColumn:
        return status(j);
    case ProgressColumn:
        return QStringLiteral("%1 %").arg(j.progress * 100, 0, 'f', 1);
    case StageColumn:
        return QString::fromStdString(j.stage);
    case RateColumn: {
        QString text;
        if (j.rate)
            text = QStringLiteral("%1 %2/s")
                       .arg(*j.rate, 0, 'g', 3)
                       .arg(QString::fromStdString(j.unit));
        if (j.etaSeconds && j.status == db::JobStatus::Running)
            text += tr(", ETA %1").arg(formatDuration(*j.etaSeconds));
        return text;
    }
    case CreatedColumn:
        return QString::fromStdString(j.createdAt)
            .left(19)
            .replace(QLatin1Char('T'), QLatin1Char(' '));
    case ErrorColumn:
        return QString::fromStdString(j.error).section(QLatin1Char('\n'), 0, 0);
    default:
        return {};
    }
}

QVariant JobHistoryModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    static const char* const names[] = {"#",     "Kind", "Title",   "Status", "Progress",
                                        "Stage", "Rate", "Created", "Error"};
    return section >= 0 && section < ColumnCount ? tr(names[section]) : QVariant();
}

void JobHistoryModel::setJobs(std::vector<db::JobRecord> jobs)
{
    bool sameIds = jobs.size() == m_jobs.size();
    for (std::size_t i = 0; sameIds && i < jobs.size(); ++i)
        sameIds = jobs[i].id == m_jobs[i].id;
    if (!sameIds) {
        beginResetModel();
        m_jobs = std::move(jobs);
        endResetModel();
        return;
    }
    m_jobs = std::move(jobs);
    if (!m_jobs.empty())
        Q_EMIT dataChanged(index(0, 0), index(int(m_jobs.size()) - 1, ColumnCount - 1));
}

const db::JobRecord* JobHistoryModel::job(int row) const
{
    return row >= 0 && row < int(m_jobs.size()) ? &m_jobs[std::size_t(row)] : nullptr;
}

int JobHistoryModel::rowOf(qint64 jobId) const
{
    for (std::size_t i = 0; i < m_jobs.size(); ++i)
        if (m_jobs[i].id == jobId)
            return int(i);
    return -1;
}

} // namespace hp::ui
