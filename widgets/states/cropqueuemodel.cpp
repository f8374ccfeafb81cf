// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/states/cropqueuemodel.h"

#include <QColor>
#include <QFont>
#include <QPainter>

namespace hp::ui {
namespace {

constexpr int kThumbSize = 96;

} // namespace

CropQueueModel::CropQueueModel(db::Connection& connection,
                               std::function<QImage(const db::StateCropRecord&)> thumbnail,
                               QObject* parent)
    : QAbstractListModel(parent)
    , m_connection(connection)
    , m_thumbnail(std::move(thumbnail))
{
}

int CropQueueModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : int(m_rows.size());
}

QVariant CropQueueModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= int(m_rows.size()))
        return {};
    const db::CropQueueRow& r = m_rows[std::size_t(index.row())];
    const QString states = r.label ? QString::fromStdString(r.label->states) : QString();
    switch (role) {
    case Qt::DisplayRole:
        return QStringLiteral("%1\n%2").arg(QString::fromStdString(r.crop.category),
                                            states.isEmpty() ? tr("(unlabelled)") : states);
    case Qt::ToolTipRole:
        return QStringLiteral("%1\n%2 %3 %4")
            .arg(QString::fromStdString(r.crop.file), QString::fromStdString(r.crop.participant),
                 QString::fromStdString(r.crop.split), QString::fromStdString(r.crop.trackKey));
    case Qt::DecorationRole:
        return thumbnailOf(r.crop);
    case CropIdRole:
        return qint64(r.crop.id);
    case StatesRole:
        return states;
    case ReviewRole:
        return r.label ? QString::fromStdString(std::string(db::reviewStatusName(r.label->review)))
                       : QString();
    case LabelIdRole:
        return qint64(r.label ? r.label->id : 0);
    case CategoryRole:
        return QString::fromStdString(r.crop.category);
    case TrackRole:
        return QString::fromStdString(r.crop.trackKey);
    case Qt::ForegroundRole:
        if (r.label && r.label->review == db::ReviewStatus::Rejected)
            return QColor(200, 40, 40);
        if (r.label && r.label->review == db::ReviewStatus::Accepted)
            return QColor(30, 130, 50);
        return {};
    default:
        return {};
    }
}

QImage CropQueueModel::thumbnailOf(const db::StateCropRecord& crop) const
{
    if (const auto it = m_thumbnails.constFind(crop.id); it != m_thumbnails.constEnd())
        return *it;
    QImage image = m_thumbnail ? m_thumbnail(crop) : QImage();
    if (image.isNull()) {
        // Placeholder: the category's initial on grey, so the grid still reads.
        image = QImage(kThumbSize, kThumbSize, QImage::Format_RGB32);
        image.fill(QColor(90, 90, 96));
        QPainter p(&image);
        p.setPen(Qt::white);
        QFont f = p.font();
        f.setPixelSize(kThumbSize / 3);
        p.setFont(f);
        p.drawText(image.rect(), Qt::AlignCenter,
                   QString::fromStdString(crop.category.substr(0, 2)).toUpper());
    } else {
        image = image.scaled(kThumbSize, kThumbSize, Qt::KeepAspectRatio, Qt::SmoothTransformation);
    }
    m_thumbnails.insert(crop.id, image);
    return image;
}

void CropQueueModel::setFilter(db::CropFilter filter)
{
    m_filter = std::move(filter);
    reload();
}

void CropQueueModel::reload()
{
    beginResetModel();
    m_rows = db::LabelRepository(m_connection).queue(m_filter);
    m_rowOf.clear();
    for (std::size_t k = 0; k < m_rows.size(); ++k)
        m_rowOf.insert(m_rows[k].crop.id, int(k));
    endResetModel();
}

void CropQueueModel::refreshCrops(const QList<qint64>& cropIds)
{
    db::LabelRepository repo(m_connection);
    for (const qint64 id : cropIds) {
        const int r = rowOf(id);
        if (r < 0)
            continue;
        const auto labels = repo.labelsOf(id);
        db::CropQueueRow& row = m_rows[std::size_t(r)];
        row.labelCount = int(labels.size());
        row.label = labels.empty() ? std::nullopt : std::optional(labels.back());
        Q_EMIT dataChanged(index(r), index(r));
    }
}

int CropQueueModel::rowOf(qint64 cropId) const
{
    return m_rowOf.value(cropId, -1);
}

namespace {

template <typename Pred>
int nextRow(const std::vector<db::CropQueueRow>& rows, int from, Pred pred)
{
    const int n = int(rows.size());
    for (int k = 1; k <= n; ++k) {
        const int r = ((from < 0 ? -1 : from) + k) % n;
        if (pred(rows[std::size_t(r)]))
            return r;
    }
    return -1;
}

} // namespace

int CropQueueModel::nextUnlabelled(int from) const
{
    return nextRow(m_rows, from,
                   [](const db::CropQueueRow& r) { return !r.label || r.label->states.empty(); });
}

int CropQueueModel::nextPending(int from) const
{
    return nextRow(m_rows, from, [](const db::CropQueueRow& r) {
        return r.label && !r.label->states.empty() && r.label->review == db::ReviewStatus::Pending;
    });
}

} // namespace hp::ui
