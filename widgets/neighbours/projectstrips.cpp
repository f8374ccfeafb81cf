// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/neighbours/projectstrips.h"

#include "core/base/files.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"

#include <algorithm>

namespace fs = std::filesystem;

namespace hp::ui {

std::vector<ml::TrackStrip> projectStrips(db::Project& project)
{
    db::VideoRepository videos(project.connection());
    db::TrackRepository tracks(project.connection());
    const fs::path data = project.dataDir();
    std::vector<ml::TrackStrip> out;
    for (const db::VideoRecord& video : videos.list()) {
        tracks.forEachObjectTrack(video.id, [&](const db::ObjectTrackRecord& record) {
            const auto& samples = record.track.samples;
            for (const db::TrackSegmentRecord& segment : record.segments) {
                if (segment.objectStrip.empty())
                    continue;
                ml::TrackStrip s;
                s.name = segment.name;
                s.video = video.code;
                s.participant = video.participant;
                s.segmentId = segment.id;
                s.objectStrip = core::resolveInside(data, segment.objectStrip);
                if (!segment.handStrip.empty())
                    s.handStrip = core::resolveInside(data, segment.handStrip);
                s.length = segment.range.count;
                for (int k = 0; k < segment.range.count; ++k) {
                    const core::ObjectTrackSample& sample =
                        samples.at(std::size_t(segment.range.first + k));
                    s.objects.push_back(sample.object.box);
                    if (sample.hand) {
                        s.hands.push_back(sample.hand->box);
                        s.handValid.push_back(k);
                    } else {
                        s.hands.push_back(std::nullopt);
                    }
                }
                out.push_back(std::move(s));
            }
        });
    }
    std::sort(out.begin(), out.end(),
              [](const ml::TrackStrip& a, const ml::TrackStrip& b) { return a.name < b.name; });
    return out;
} // namespace hp::ui

} // namespace hp::ui
