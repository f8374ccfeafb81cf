// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/neighbours/cosineindex.h"
#include "widgets/embedding/embeddingset.h"

#include <QHash>
#include <QString>
#include <QVector>

#include <memory>
#include <vector>

namespace hp::ui {

/// A crop of a project strip: the segment ('P01_01_01_0_0') and the sample within it.
struct CropKey {
    QString track;
    int sample = 0;

    friend bool operator==(const CropKey&, const CropKey&) = default;
};

/// Embeddings searchable by cosine similarity (engine/core/neighbours) with what the panel
/// needs per row: its video (the one-per-video rule), its crop (track + sample, from the
/// `embed` index columns "track" and "sample", or "id" = "track/sample"), and its label
/// columns. Owns the features (the index borrows them). Read-only after construction, so
/// searches may run on any thread.
class NeighbourSet {
public:
    /// Takes `set`; rows without a "video" column all count as one video.
    explicit NeighbourSet(EmbeddingSet set);

    const EmbeddingSet& embeddings() const noexcept { return m_set; }
    qint64 rows() const noexcept { return m_set.rows; }
    int dim() const noexcept { return m_set.dim; }
    /// Group (video) of each row and the video codes by group.
    const std::vector<std::int32_t>& groups() const noexcept { return m_groups; }
    QString video(qint64 row) const { return m_videos.value(m_groups[std::size_t(row)]); }
    /// The crop of `row`; an empty track when the index names none.
    CropKey crop(qint64 row) const;
    /// The row of `crop`, -1 when the set has none.
    qint64 rowOf(const CropKey& crop) const { return m_rowByCrop.value(key(crop), -1); }
    /// The row whose "id" column is `id` (an image file name for `embed --images`), or -1.
    qint64 rowOfId(const QString& id) const { return m_rowById.value(id, -1); }
    std::span<const float> vector(qint64 row) const { return m_index->row(row); }

    /// The top `k` rows by cosine similarity to `query` (dim() values). With `onePerVideo`,
    /// the best row of each video only and none of `queryVideo` (reference.md §8); rows equal
    /// to `excludeRow` are skipped (the query itself when it is in this set; -1: none).
    /// Throws core::InvalidArgument for a query of the wrong length.
    std::vector<core::NeighbourHit> search(std::span<const float> query, int k, bool onePerVideo,
                                           const QString& queryVideo, qint64 excludeRow) const;

private:
    static QString key(const CropKey& crop)
    {
        return crop.track + QLatin1Char('/') + QString::number(crop.sample);
    }

    EmbeddingSet m_set;
    std::unique_ptr<core::CosineIndex> m_index;
    std::vector<std::int32_t> m_groups;
    QStringList m_videos;
    int m_trackColumn = -1;
    int m_sampleColumn = -1;
    int m_idColumn = -1;
    QHash<QString, qint64> m_rowByCrop;
    QHash<QString, qint64> m_rowById;
};

} // namespace hp::ui
