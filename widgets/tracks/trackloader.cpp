// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/tracks/trackloader.h"

#include "core/base/feedback.h"
#include "db/connection.h"

#include <unordered_map>

namespace hp::ui {

const char* trackTableQuery()
{
    return "SELECT id, video_id, track_index, start_frame, end_frame, entry_count, sample_count, "
           "hand_sample_count, mean_score FROM tracks WHERE kind = 'object'";
}

TrackTable loadTrackTable(db::Connection& connection, core::Feedback& feedback, int sortColumn,
                          Qt::SortOrder order)
{
    TrackTable table;
    std::unordered_map<std::int64_t, int> videoRow;
    db::Statement videos = connection.prepare(
        "SELECT v.id, v.code FROM videos v WHERE EXISTS (SELECT 1 FROM tracks t WHERE t.video_id = "
        "v.id AND t.kind = 'object') ORDER BY v.code");
    while (videos.step()) {
        videoRow.emplace(videos.columnInt(0), int(table.videoIds.size()));
        table.videoIds.push_back(videos.columnInt(0));
        table.videoCodes.push_back(QString::fromStdString(videos.columnText(1)));
    }
    const std::int64_t total =
        connection.queryInt("SELECT count(*) FROM tracks WHERE kind = 'object'");
    table.rows.reserve(std::size_t(total));
    db::Statement tracks = connection.prepare(trackTableQuery());
    while (tracks.step()) {
        if (table.rows.size() % 8192 == 0) {
            feedback.throwIfCanceled();
            feedback.setProgress(double(table.rows.size()), double(total), "tracks");
        }
        const auto video = videoRow.find(tracks.columnInt(1));
        if (video == videoRow.end())
            continue; // written after the video list was read
        TrackRow row;
        row.trackId = tracks.columnInt(0);
        row.videoId = tracks.columnInt(1);
        row.videoRow = video->second;
        row.trackIndex = int(tracks.columnInt(2));
        row.startFrame = int(tracks.columnInt(3));
        row.endFrame = int(tracks.columnInt(4));
        row.length = int(tracks.columnInt(5));
        row.sampleCount = int(tracks.columnInt(6));
        row.handSampleCount = int(tracks.columnInt(7));
        row.meanScore = tracks.columnOptionalDouble(8).value_or(NAN);
        table.rows.push_back(row);
    }
    feedback.throwIfCanceled();
    sortTrackRows(table, sortColumn, order);
    return table;
}

} // namespace hp::ui
