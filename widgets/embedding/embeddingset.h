// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>
#include <QVector>

#include <vector>

namespace hp::ui {

/// Embeddings to map: rows x dim float32 features (from `handprobe embed`, a .npy) and, from
/// an optional CSV beside it (same name, .csv, else embed's .index.csv; a header row, one row per
/// embedding), label columns to colour by (state, category, participant, track, ...) and the crop
/// image of each row (column "image" or "file", relative to the CSV's folder) for thumbnails.
struct EmbeddingSet {
    QString source;
    std::vector<float> features;
    qint64 rows = 0;
    int dim = 0;
    QStringList columns;         ///< label columns (without the image column)
    QVector<QStringList> labels; ///< per column, one value per row
    QStringList images;          ///< absolute image path per row, or empty

    /// Categories of `column`: each row's index into `names` (sorted distinct values).
    QVector<int> categories(int column, QStringList* names) const;
    /// The column to colour by when the user has not chosen: the first that groups rows (at
    /// most 64 distinct values and fewer than the rows), so a per-row id such as `row` or
    /// `id` is passed over; -1 when no column groups.
    int defaultColourColumn() const;
};

/// Reads `npyPath` (2-D float32 or float64) and its optional sidecar CSV. Throws core::Error
/// ("path: reason") for a bad .npy, a non-2-D array, or a CSV whose row count differs.
EmbeddingSet loadEmbeddingSet(const QString& npyPath);

} // namespace hp::ui
