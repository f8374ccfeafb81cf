// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractTableModel>
#include <QSortFilterProxyModel>
#include <QString>
#include <QStringList>

#include <cmath>
#include <cstdint>
#include <vector>

namespace hp::ui {

/// One object track as the table lists it (no entries: those are loaded per video).
struct TrackRow {
    std::int64_t trackId = 0; ///< tracks.id
    std::int64_t videoId = 0;
    int videoRow = 0;        ///< index into TrackTable::videoCodes
    int trackIndex = 0;      ///< per-video track number
    int startFrame = 0;      ///< 0-based, inclusive
    int endFrame = 0;        ///< 0-based, inclusive
    int length = 0;          ///< entries (matched frames)
    int sampleCount = 0;     ///< sampled crops
    int handSampleCount = 0; ///< sampled crops with an associated hand
    double meanScore = NAN;  ///< NaN when unknown
};

/// Every object track of a project, as loaded in one query (off the GUI thread).
struct TrackTable {
    QStringList videoCodes;             ///< by TrackRow::videoRow
    std::vector<std::int64_t> videoIds; ///< by TrackRow::videoRow
    std::vector<TrackRow> rows;
    int sortColumn = -1; ///< the TrackTableModel::Column `rows` are sorted by; -1: load order
    Qt::SortOrder sortOrder = Qt::AscendingOrder;
};

/// Stable sort of `table.rows` by TrackTableModel column `column` with typed comparisons (the
/// video column by code; unknown scores first; ties in (video code, track number) order), and
/// records the order in table.sortColumn/sortOrder. Returns each old row's new row. 50k rows
/// take a few ms, so the loader sorts before the table reaches the GUI thread. Touches only
/// `table` (any thread); a column outside the model's leaves it as it is and returns {}.
std::vector<int> sortTrackRows(TrackTable& table, int column, Qt::SortOrder order);

/// The project's object tracks: video, track id, start/end frame, length, sampled crops,
/// crops with a hand, mean score. Flat and lazy: the rows are a plain vector filled at once
/// (no per-row queries); sort() reorders that vector with typed comparisons, so 50k rows sort
/// in milliseconds. GUI-thread object.
class TrackTableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column {
        VideoColumn,
        TrackColumn,
        StartColumn,
        EndColumn,
        LengthColumn,
        CropsColumn,
        HandColumn,
        ScoreColumn,
        ColumnCount
    };
    enum Role {
        TrackIdRole = Qt::UserRole + 1, ///< qint64: tracks.id
        VideoIdRole,                    ///< qint64: videos.id
        VideoCodeRole,                  ///< QString: 'P01_11'
        TrackIndexRole,                 ///< int: per-video track number
        StartFrameRole,                 ///< int: first frame, 0-based
        EndFrameRole,                   ///< int: last frame, 0-based, inclusive
        SortRole,                       ///< the typed value a column sorts by
    };

    explicit TrackTableModel(QObject* parent = nullptr);

    /// Replaces every row (one model reset, nothing per row): hand over a table sorted
    /// already (sortTrackRows), so the GUI thread does no sorting.
    void setTable(TrackTable table);
    void clear();
    const TrackTable& table() const noexcept { return m_table; }
    /// The row at model row `row` (valid for 0 <= row < rowCount()).
    const TrackRow& trackAt(int row) const { return m_table.rows[std::size_t(row)]; }
    /// The model row of track `trackId`, -1 when absent. O(rows).
    int rowOfTrack(std::int64_t trackId) const;

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;
    /// Stable sort of the rows by `column` (sortTrackRows; layoutChanged, persistent indexes
    /// kept). Nothing changes and nothing is announced when the rows are in that order already.
    void sort(int column, Qt::SortOrder order = Qt::AscendingOrder) override;

private:
    TrackTable m_table;
};

/// The filter bar's view of a TrackTableModel: one video (or all), a minimum length, only
/// tracks with a hand, and a search text matched against the video code and "#<track>".
/// Sorting is forwarded to the source model (fast typed sort); the proxy only filters, reading
/// the typed rows directly.
class TrackFilterProxy : public QSortFilterProxyModel {
    Q_OBJECT
public:
    explicit TrackFilterProxy(QObject* parent = nullptr);

    /// 0: every video.
    void setVideoFilter(std::int64_t videoId);
    void setMinLength(int entries);
    void setHandsOnly(bool handsOnly);
    /// Case-insensitive substring of the video code, or "#12" / "12" for a track number.
    void setSearchText(const QString& text);

    std::int64_t videoFilter() const noexcept { return m_videoId; }
    int minLength() const noexcept { return m_minLength; }
    bool handsOnly() const noexcept { return m_handsOnly; }

    /// `model` must be a TrackTableModel (anything else is shown unfiltered, unsorted).
    void setSourceModel(QAbstractItemModel* model) override;
    void sort(int column, Qt::SortOrder order = Qt::AscendingOrder) override;

protected:
    bool filterAcceptsRow(int sourceRow, const QModelIndex& sourceParent) const override;

private:
    /// Re-applies the filters to every row.
    void refilter();

    TrackTableModel* m_tracks = nullptr;
    std::int64_t m_videoId = 0;
    int m_minLength = 0;
    bool m_handsOnly = false;
    QString m_search;
    int m_searchTrack = -1;
};

} // namespace hp::ui
