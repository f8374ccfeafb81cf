// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/neighbours/neighbourset.h"

namespace hp::ui {

NeighbourSet::NeighbourSet(EmbeddingSet set)
    : m_set(std::move(set))
{
    m_index = std::make_unique<core::CosineIndex>(m_set.features, m_set.rows, m_set.dim);
    m_trackColumn = int(m_set.columns.indexOf(QStringLiteral("track")));
    m_sampleColumn = int(m_set.columns.indexOf(QStringLiteral("sample")));
    m_idColumn = int(m_set.columns.indexOf(QStringLiteral("id")));
    const int videoColumn = int(m_set.columns.indexOf(QStringLiteral("video")));
    QHash<QString, std::int32_t> groupOf;
    m_groups.resize(std::size_t(m_set.rows), 0);
    for (qint64 r = 0; r < m_set.rows; ++r) {
        const QString v = videoColumn < 0 ? QString() : m_set.labels[videoColumn][r];
        auto it = groupOf.find(v);
        if (it == groupOf.end()) {
            it = groupOf.insert(v, std::int32_t(m_videos.size()));
            m_videos << v;
        }
        m_groups[std::size_t(r)] = *it;
        const CropKey c = crop(r);
        if (!c.track.isEmpty())
            m_rowByCrop.insert(key(c), r);
        if (m_idColumn >= 0)
            m_rowById.insert(m_set.labels[m_idColumn][r], r);
    }
}

CropKey NeighbourSet::crop(qint64 row) const
{
    if (m_trackColumn >= 0 && m_sampleColumn >= 0)
        return {m_set.labels[m_trackColumn][row], m_set.labels[m_sampleColumn][row].toInt()};
    if (m_idColumn >= 0) {
        const QString id = m_set.labels[m_idColumn][row];
        const qsizetype slash = id.lastIndexOf(QLatin1Char('/'));
        if (slash > 0)
            return {id.left(slash), id.mid(slash + 1).toInt()};
    }
    return {};
}

std::vector<core::NeighbourHit> NeighbourSet::search(std::span<const float> query, int k,
                                                     bool onePerVideo, const QString& queryVideo,
                                                     qint64 excludeRow) const
{
    core::NeighbourQuery q;
    q.k = k;
    q.excludeRow = excludeRow;
    if (onePerVideo) {
        q.groups = m_groups;
        q.onePerGroup = true;
        // -1 (none) when the query's video is unknown or not in this set.
        q.excludeGroup = queryVideo.isEmpty() ? -1 : std::int32_t(m_videos.indexOf(queryVideo));
    }
    return m_index->search(query, q);
}

} // namespace hp::ui
