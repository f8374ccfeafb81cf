// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/timeline/timelinelanes.h"

#include "widgets/video/videoannotations.h"

#include <QCoreApplication>

#include <algorithm>

namespace hp::ui {
namespace {

constexpr int kMaxTrackRows = 6;
constexpr int kMaxNarrationRows = 3;

QString tr(const char* text)
{
    return QCoreApplication::translate("hp::ui::TimelineLanes", text);
}

} // namespace

std::size_t TimelineLane::firstEndingAfter(std::size_t row, double frame) const
{
    const std::vector<LaneSpan>& spans = rows[row];
    return std::size_t(std::upper_bound(spans.begin(), spans.end(), frame,
                                        [](double f, const LaneSpan& s) { return f < s.end; }) -
                       spans.begin());
}

const LaneSpan* TimelineLane::spanAt(std::size_t row, double frame) const
{
    if (row >= rows.size())
        return nullptr;
    const std::size_t i = firstEndingAfter(row, frame);
    if (i < rows[row].size() && rows[row][i].start <= frame)
        return &rows[row][i];
    return nullptr;
}

std::vector<LaneSpan> contactSpans(const VideoAnnotations& annotations, int side, double minScore)
{
    std::vector<LaneSpan> spans;
    const VideoDetections& d = annotations.detections;
    for (std::int64_t f = 0; f < d.frameCount(); ++f) {
        const VideoDetections::Hand* best = nullptr;
        for (const VideoDetections::Hand& h : d.hands(f))
            if (int(h.side) == side && h.score >= minScore && (!best || h.score > best->score))
                best = &h;
        if (!best)
            continue;
        const int state = int(best->state);
        if (!spans.empty() && spans.back().end == f && spans.back().value == state)
            ++spans.back().end;
        else
            spans.push_back({int(f), int(f) + 1, state, -1});
    }
    return spans;
}

std::vector<std::vector<LaneSpan>> packRows(const std::vector<LaneSpan>& sorted, int maxRows)
{
    std::vector<std::vector<LaneSpan>> rows;
    for (LaneSpan span : sorted) {
        std::size_t target = rows.size();
        for (std::size_t r = 0; r < rows.size(); ++r)
            if (rows[r].back().end <= span.start) {
                target = r;
                break;
            }
        if (target == rows.size() && int(rows.size()) >= maxRows) {
            // Full: share the row that frees up first, starting after its last span.
            target = std::size_t(std::min_element(rows.begin(), rows.end(),
                                                  [](const auto& a, const auto& b) {
                                                      return a.back().end < b.back().end;
                                                  }) -
                                 rows.begin());
            span.start = std::max(span.start, rows[target].back().end);
            if (span.start >= span.end)
                continue;
        }
        if (target == rows.size())
            rows.emplace_back();
        rows[target].push_back(span);
    }
    return rows;
}

TimelineLanes buildLanes(const VideoAnnotations& annotations, int frameCount, double minScore)
{
    TimelineLanes lanes;
    lanes.frameCount = frameCount;

    lanes.lanes.push_back(
        {TimelineLane::Kind::LeftHand, tr("Left hand"), {contactSpans(annotations, 0, minScore)}});
    lanes.lanes.push_back({TimelineLane::Kind::RightHand,
                           tr("Right hand"),
                           {contactSpans(annotations, 1, minScore)}});

    std::vector<LaneSpan> tracks;
    for (std::size_t i = 0; i < annotations.tracks.size(); ++i) {
        const TrackSpan& t = annotations.tracks[i];
        tracks.push_back({t.startFrame, t.endFrame + 1, t.trackIndex, int(i)});
    }
    lanes.lanes.push_back(
        {TimelineLane::Kind::Tracks, tr("Tracks"), packRows(tracks, kMaxTrackRows)});

    std::vector<LaneSpan> narrations;
    for (std::size_t i = 0; i < annotations.narrations.size(); ++i) {
        const NarrationSpan& n = annotations.narrations[i];
        if (n.endFrame >= n.startFrame)
            narrations.push_back({n.startFrame, n.endFrame + 1, 0, int(i)});
    }
    lanes.lanes.push_back({TimelineLane::Kind::Narrations, tr("Narrations"),
                           packRows(narrations, kMaxNarrationRows)});

    std::vector<LaneSpan> marks;
    for (std::size_t i = 0; i < annotations.marks.size(); ++i) {
        const FrameMark& m = annotations.marks[i];
        marks.push_back({m.frame, m.frame + 1, int(m.kind), int(i)});
    }
    lanes.lanes.push_back({TimelineLane::Kind::Marks, tr("Annotations"), packRows(marks, 1)});
    for (TimelineLane& lane : lanes.lanes)
        if (lane.rows.empty())
            lane.rows.emplace_back();
    return lanes;
}

} // namespace hp::ui
