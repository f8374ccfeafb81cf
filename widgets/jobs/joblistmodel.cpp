// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/jobs/joblistmodel.h"

#include <QBrush>
#include <QColor>

namespace hp::ui {

JobListModel::JobListModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

int JobListModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : int(m_rows.size());
}

int JobListModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant JobListModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= int(m_rows.size()))
        return {};
    const Row& r = m_rows[std::size_t(index.row())];
    switch (role) {
    case JobIdRole:
        return r.id;
    case ProgressRole:
        return r.progress;
    case StatusRole:
        return r.status;
    case ErrorRole:
        return r.error;
    case Qt::ToolTipRole:
        return r.error.isEmpty() ? r.stage : r.error;
    case Qt::ForegroundRole:
        if (index.column() == StatusColumn && r.status == QLatin1String("failed"))
            return QBrush(QColor(0xc0, 0x20, 0x20));
        return {};
    case Qt::DisplayRole:
        switch (index.column()) {
        case TitleColumn:
            return r.title;
        case StatusColumn:
            return r.status;
        case ProgressColumn:
            return QStringLiteral("%1 %").arg(r.progress * 100.0, 0, 'f', 0);
        case StageColumn:
            if (!r.error.isEmpty())
                return r.error;
            return r.rateText.isEmpty()
                       ? r.stage
                       : r.stage + QStringLiteral(" (") + r.rateText + QStringLiteral(")");
        }
        return {};
    default:
        return {};
    }
}

QVariant JobListModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
    case TitleColumn:
        return tr("Job");
    case StatusColumn:
        return tr("Status");
    case ProgressColumn:
        return tr("Progress");
    case StageColumn:
        return tr("Stage");
    }
    return {};
}

int JobListModel::rowOf(int jobId) const
{
    for (std::size_t i = 0; i < m_rows.size(); ++i) {
        if (m_rows[i].id == jobId)
            return int(i);
    }
    return -1;
}

void JobListModel::addJob(int jobId, const QString& title)
{
    beginInsertRows({}, 0, 0);
    Row added;
    added.id = jobId;
    added.title = title;
    m_rows.insert(m_rows.begin(), std::move(added));
    endInsertRows();
}

void JobListModel::setRunning(int jobId)
{
    if (const int row = rowOf(jobId); row >= 0) {
        m_rows[std::size_t(row)].status = QStringLiteral("running");
        changed(row);
    }
}

void JobListModel::setProgress(int jobId, double fraction, const QString& stage,
                               const QString& rateText)
{
    if (const int row = rowOf(jobId); row >= 0) {
        Row& r = m_rows[std::size_t(row)];
        r.progress = fraction;
        r.stage = stage;
        r.rateText = rateText;
        changed(row);
    }
}

void JobListModel::setFinished(int jobId, const QString& status, const QString& message)
{
    if (const int row = rowOf(jobId); row >= 0) {
        Row& r = m_rows[std::size_t(row)];
        r.status = status;
        r.rateText.clear();
        if (status == QLatin1String("succeeded"))
            r.progress = 1.0;
        else
            r.error = message;
        changed(row);
    }
}

void JobListModel::clearFinished()
{
    for (int row = int(m_rows.size()) - 1; row >= 0; --row) {
        const QString& s = m_rows[std::size_t(row)].status;
        if (s == QLatin1String("running") || s == QLatin1String("queued"))
            continue;
        beginRemoveRows({}, row, row);
        m_rows.erase(m_rows.begin() + row);
        endRemoveRows();
    }
}

void JobListModel::changed(int row)
{
    Q_EMIT dataChanged(index(row, 0), index(row, ColumnCount - 1));
}

} // namespace hp::ui
