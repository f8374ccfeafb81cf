// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/tracks/tracktablemodel.h"

#include <QLocale>

#include <algorithm>
#include <numeric>

namespace hp::ui {
namespace {

/// Orders two rows by `column`; ties keep the (video, track) order so sorting is total.
/// `videoRank` is each video's position in code order.
bool lessBy(const std::vector<int>& videoRank, int column, const TrackRow& a, const TrackRow& b)
{
    switch (column) {
    case TrackTableModel::VideoColumn:
    case TrackTableModel::TrackColumn:
        break;
    case TrackTableModel::StartColumn:
        if (a.startFrame != b.startFrame)
            return a.startFrame < b.startFrame;
        break;
    case TrackTableModel::EndColumn:
        if (a.endFrame != b.endFrame)
            return a.endFrame < b.endFrame;
        break;
    case TrackTableModel::LengthColumn:
        if (a.length != b.length)
            return a.length < b.length;
        break;
    case TrackTableModel::CropsColumn:
        if (a.sampleCount != b.sampleCount)
            return a.sampleCount < b.sampleCount;
        break;
    case TrackTableModel::HandColumn:
        if (a.handSampleCount != b.handSampleCount)
            return a.handSampleCount < b.handSampleCount;
        break;
    case TrackTableModel::ScoreColumn: {
        // Unknown scores sort first.
        const bool an = std::isnan(a.meanScore);
        const bool bn = std::isnan(b.meanScore);
        if (an != bn)
            return an;
        if (!an && a.meanScore != b.meanScore)
            return a.meanScore < b.meanScore;
        break;
    }
    default:
        break;
    }
    const int ra = videoRank[std::size_t(a.videoRow)];
    const int rb = videoRank[std::size_t(b.videoRow)];
    if (ra != rb)
        return ra < rb;
    return a.trackIndex < b.trackIndex;
}

} // namespace

std::vector<int> sortTrackRows(TrackTable& table, int column, Qt::SortOrder order)
{
    if (column < 0 || column >= TrackTableModel::ColumnCount)
        return {};
    const std::size_t n = table.rows.size();
    // Codes compared once, not per row comparison.
    std::vector<int> byCode(std::size_t(table.videoCodes.size()));
    std::iota(byCode.begin(), byCode.end(), 0);
    std::sort(byCode.begin(), byCode.end(),
              [&](int a, int b) { return table.videoCodes[a] < table.videoCodes[b]; });
    std::vector<int> rank(byCode.size());
    for (std::size_t i = 0; i < byCode.size(); ++i)
        rank[std::size_t(byCode[i])] = int(i);
    std::vector<int> permutation(n);
    std::iota(permutation.begin(), permutation.end(), 0);
    const auto& rows = table.rows;
    if (order == Qt::AscendingOrder)
        std::stable_sort(permutation.begin(), permutation.end(), [&](int a, int b) {
            return lessBy(rank, column, rows[std::size_t(a)], rows[std::size_t(b)]);
        });
    else
        std::stable_sort(permutation.begin(), permutation.end(), [&](int a, int b) {
            return lessBy(rank, column, rows[std::size_t(b)], rows[std::size_t(a)]);
        });
    std::vector<TrackRow> sorted;
    sorted.reserve(n);
    std::vector<int> newRowOf(n);
    for (std::size_t i = 0; i < n; ++i) {
        sorted.push_back(rows[std::size_t(permutation[i])]);
        newRowOf[std::size_t(permutation[i])] = int(i);
    }
    table.rows = std::move(sorted);
    table.sortColumn = column;
    table.sortOrder = order;
    return newRowOf;
}

TrackTableModel::TrackTableModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

void TrackTableModel::setTable(TrackTable table)
{
    beginResetModel();
    m_table = std::move(table);
    endResetModel();
}

void TrackTableModel::clear()
{
    setTable({});
}

int TrackTableModel::rowOfTrack(std::int64_t trackId) const
{
    for (std::size_t i = 0; i < m_table.rows.size(); ++i)
        if (m_table.rows[i].trackId == trackId)
            return int(i);
    return -1;
}

int TrackTableModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : int(m_table.rows.size());
}

int TrackTableModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant TrackTableModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= rowCount())
        return {};
    const TrackRow& t = m_table.rows[std::size_t(index.row())];
    switch (role) {
    case TrackIdRole:
        return qint64(t.trackId);
    case VideoIdRole:
        return qint64(t.videoId);
    case VideoCodeRole:
        return m_table.videoCodes.value(t.videoRow);
    case TrackIndexRole:
        return t.trackIndex;
    case StartFrameRole:
        return t.startFrame;
    case EndFrameRole:
        return t.endFrame;
    case Qt::TextAlignmentRole:
        return index.column() == VideoColumn ? QVariant(Qt::AlignLeft | Qt::AlignVCenter)
                                             : QVariant(Qt::AlignRight | Qt::AlignVCenter);
    case Qt::DisplayRole:
    case SortRole:
        break;
    default:
        return {};
    }
    const bool display = role == Qt::DisplayRole;
    switch (index.column()) {
    case VideoColumn:
        return m_table.videoCodes.value(t.videoRow);
    case TrackColumn:
        return display ? QVariant(QStringLiteral("#%1").arg(t.trackIndex)) : QVariant(t.trackIndex);
    case StartColumn:
        return t.startFrame;
    case EndColumn:
        return t.endFrame;
    case LengthColumn:
        return t.length;
    case CropsColumn:
        return t.sampleCount;
    case HandColumn:
        return t.handSampleCount;
    case ScoreColumn:
        if (std::isnan(t.meanScore))
            return display ? QVariant(QStringLiteral("–")) : QVariant(-1.0);
        return display ? QVariant(QString::number(t.meanScore, 'f', 3)) : QVariant(t.meanScore);
    default:
        return {};
    }
}

QVariant TrackTableModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal)
        return {};
    if (role == Qt::DisplayRole) {
        switch (section) {
        case VideoColumn:
            return tr("Video");
        case TrackColumn:
            return tr("Track");
        case StartColumn:
            return tr("Start");
        case EndColumn:
            return tr("End");
        case LengthColumn:
            return tr("Length");
        case CropsColumn:
            return tr("Crops");
        case HandColumn:
            return tr("With hand");
        case ScoreColumn:
            return tr("Mean score");
        default:
            return {};
        }
    }
    if (role == Qt::ToolTipRole) {
        switch (section) {
        case StartColumn:
        case EndColumn:
            return tr("0-based frame index (EPIC frame number - 1), inclusive");
        case LengthColumn:
            return tr("Matched frames (entries) of the raw track");
        case CropsColumn:
            return tr("Sampled crops (every 5th or 6th entry)");
        case HandColumn:
            return tr("Sampled crops with an associated hand");
        case ScoreColumn:
            return tr("Mean object score over the entries");
        default:
            return {};
        }
    }
    return {};
}

void TrackTableModel::sort(int column, Qt::SortOrder order)
{
    if (column < 0 || column >= ColumnCount ||
        (column == m_table.sortColumn && order == m_table.sortOrder))
        return;
    Q_EMIT layoutAboutToBeChanged({}, QAbstractItemModel::VerticalSortHint);
    const std::vector<int> newRowOf = sortTrackRows(m_table, column, order);
    const QModelIndexList before = persistentIndexList();
    QModelIndexList after;
    after.reserve(before.size());
    for (const QModelIndex& old : before)
        after.push_back(index(newRowOf[std::size_t(old.row())], old.column()));
    changePersistentIndexList(before, after);
    Q_EMIT layoutChanged({}, QAbstractItemModel::VerticalSortHint);
}

TrackFilterProxy::TrackFilterProxy(QObject* parent)
    : QSortFilterProxyModel(parent)
{
    setDynamicSortFilter(false);
}

void TrackFilterProxy::refilter()
{
    // One layout change: invalidateFilter() would announce every removed or re-inserted
    // interval separately, and the table's header does linear work per announcement (a
    // "with hand" filter over 50k tracks is thousands of intervals).
    invalidate();
}

void TrackFilterProxy::setVideoFilter(std::int64_t videoId)
{
    if (videoId == m_videoId)
        return;
    m_videoId = videoId;
    refilter();
}

void TrackFilterProxy::setMinLength(int entries)
{
    if (entries == m_minLength)
        return;
    m_minLength = entries;
    refilter();
}

void TrackFilterProxy::setHandsOnly(bool handsOnly)
{
    if (handsOnly == m_handsOnly)
        return;
    m_handsOnly = handsOnly;
    refilter();
}

void TrackFilterProxy::setSearchText(const QString& text)
{
    const QString trimmed = text.trimmed();
    if (trimmed == m_search)
        return;
    m_search = trimmed;
    QString number = trimmed;
    if (number.startsWith(QLatin1Char('#')))
        number.remove(0, 1);
    bool ok = false;
    const int track = number.toInt(&ok);
    m_searchTrack = ok ? track : -1;
    refilter();
}

void TrackFilterProxy::setSourceModel(QAbstractItemModel* model)
{
    m_tracks = qobject_cast<TrackTableModel*>(model);
    QSortFilterProxyModel::setSourceModel(model);
}

void TrackFilterProxy::sort(int column, Qt::SortOrder order)
{
    if (m_tracks)
        m_tracks->sort(column, order);
}

bool TrackFilterProxy::filterAcceptsRow(int sourceRow, const QModelIndex&) const
{
    if (!m_tracks)
        return true;
    const TrackTableModel* tracks = m_tracks;
    const TrackRow& t = tracks->trackAt(sourceRow);
    if (m_videoId != 0 && t.videoId != m_videoId)
        return false;
    if (t.length < m_minLength)
        return false;
    if (m_handsOnly && t.handSampleCount <= 0)
        return false;
    if (m_search.isEmpty())
        return true;
    if (m_searchTrack >= 0 && t.trackIndex == m_searchTrack)
        return true;
    return tracks->table().videoCodes.value(t.videoRow).contains(m_search, Qt::CaseInsensitive);
}

} // namespace hp::ui
