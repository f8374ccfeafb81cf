// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/models/projectbrowsermodel.h"

#include "db/connection.h"

namespace hp::ui {

ProjectBrowserModel::ProjectBrowserModel(QObject* parent)
    : QAbstractItemModel(parent)
{
}

void ProjectBrowserModel::reload(db::Connection& connection)
{
    std::vector<Participant> participants;
    db::Statement st = connection.prepare(
        "SELECT p.code, v.id, v.code, v.frame_count, v.fps, v.width, v.height FROM participants p "
        "LEFT JOIN videos v ON v.participant_id = p.id ORDER BY p.code, v.code");
    while (st.step()) {
        const QString pcode = QString::fromStdString(st.columnText(0));
        if (participants.empty() || participants.back().code != pcode)
            participants.push_back({pcode, {}});
        if (st.isNull(1))
            continue;
        participants.back().videos.push_back(
            {st.columnInt(1), QString::fromStdString(st.columnText(2)), st.columnInt(3),
             st.columnDouble(4),
             QStringLiteral("%1x%2").arg(st.columnInt(5)).arg(st.columnInt(6))});
    }
    beginResetModel();
    m_participants = std::move(participants);
    endResetModel();
}

void ProjectBrowserModel::clear()
{
    beginResetModel();
    m_participants.clear();
    endResetModel();
}

QModelIndex ProjectBrowserModel::index(int row, int column, const QModelIndex& parent) const
{
    if (!hasIndex(row, column, parent))
        return {};
    if (!parent.isValid())
        return createIndex(row, column, quintptr(0));
    return createIndex(row, column, quintptr(parent.row() + 1));
}

QModelIndex ProjectBrowserModel::parent(const QModelIndex& child) const
{
    if (!child.isValid() || child.internalId() == 0)
        return {};
    return createIndex(int(child.internalId() - 1), 0, quintptr(0));
}

int ProjectBrowserModel::rowCount(const QModelIndex& parent) const
{
    if (!parent.isValid())
        return int(m_participants.size());
    if (parent.internalId() == 0 && parent.column() == 0)
        return int(m_participants[std::size_t(parent.row())].videos.size());
    return 0;
}

int ProjectBrowserModel::columnCount(const QModelIndex&) const
{
    return 2;
}

QVariant ProjectBrowserModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid())
        return {};
    if (index.internalId() == 0) {
        const Participant& p = m_participants[std::size_t(index.row())];
        switch (role) {
        case Qt::DisplayRole:
            return index.column() == 0 ? p.code : tr("%n video(s)", nullptr, int(p.videos.size()));
        case KindRole:
            return QStringLiteral("participant");
        case CodeRole:
            return p.code;
        }
        return {};
    }
    const Participant& p = m_participants[std::size_t(index.internalId() - 1)];
    const Video& v = p.videos[std::size_t(index.row())];
    switch (role) {
    case Qt::DisplayRole:
        if (index.column() == 0)
            return v.code;
        return tr("%1 frames, %2 fps, %3").arg(v.frames).arg(v.fps, 0, 'g', 4).arg(v.size);
    case Qt::ToolTipRole:
        return tr("%1: %2 frames at %3 fps (%4)").arg(v.code).arg(v.frames).arg(v.fps).arg(v.size);
    case KindRole:
        return QStringLiteral("video");
    case VideoIdRole:
        return v.id;
    case CodeRole:
        return v.code;
    }
    return {};
}

QVariant ProjectBrowserModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    return section == 0 ? tr("Participant / video") : tr("Details");
}

QModelIndex ProjectBrowserModel::findVideo(qint64 videoId) const
{
    for (std::size_t p = 0; p < m_participants.size(); ++p) {
        const auto& videos = m_participants[p].videos;
        for (std::size_t v = 0; v < videos.size(); ++v) {
            if (videos[v].id == videoId)
                return index(int(v), 0, index(int(p), 0));
        }
    }
    return {};
}

} // namespace hp::ui
