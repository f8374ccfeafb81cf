// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/labelrepository.h"

#include <QAbstractListModel>
#include <QHash>
#include <QImage>

#include <functional>
#include <vector>

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// The EPIC-STATES work queue: the crops matching a filter (db::CropFilter) with their
/// current labels, one row each, for a list (file, category, states, review) or a grid of
/// thumbnails. Rows are read in one query (LabelRepository::queue); after an edit only the
/// touched rows are re-read (refreshCrops). Thumbnails come from `thumbnail(crop)` on first
/// display and are cached. GUI thread only; the connection must outlive the model.
class CropQueueModel : public QAbstractListModel {
    Q_OBJECT
public:
    enum Role {
        CropIdRole = Qt::UserRole + 1, ///< qint64
        StatesRole,                    ///< QString, the current label ("" when none)
        ReviewRole,                    ///< QString: pending/accepted/rejected, "" when none
        LabelIdRole,                   ///< qint64 of the current label, 0 when none
        CategoryRole,
        TrackRole,
    };

    /// `thumbnail` returns the pixels of a crop (null: a placeholder is drawn).
    CropQueueModel(db::Connection& connection,
                   std::function<QImage(const db::StateCropRecord&)> thumbnail,
                   QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;

    const db::CropFilter& filter() const noexcept { return m_filter; }
    /// Re-reads the queue with `filter`.
    void setFilter(db::CropFilter filter);
    /// Re-reads the queue with the current filter.
    void reload();
    /// Re-reads the rows of `cropIds` (rows that no longer match the filter stay until the
    /// next reload, so the annotator's place does not jump).
    void refreshCrops(const QList<qint64>& cropIds);

    const db::CropQueueRow& row(int r) const { return m_rows[std::size_t(r)]; }
    /// The row of crop `cropId`, or -1.
    int rowOf(qint64 cropId) const;
    /// The first row after `from` (wrapping) whose crop has no current label, or -1.
    int nextUnlabelled(int from) const;
    /// The first row after `from` (wrapping) whose label is pending review, or -1.
    int nextPending(int from) const;

private:
    QImage thumbnailOf(const db::StateCropRecord& crop) const;

    db::Connection& m_connection;
    std::function<QImage(const db::StateCropRecord&)> m_thumbnail;
    db::CropFilter m_filter;
    std::vector<db::CropQueueRow> m_rows;
    QHash<qint64, int> m_rowOf;
    mutable QHash<qint64, QImage> m_thumbnails;
};

} // namespace hp::ui
