// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/tracks/trackanalysis.h"

#include "core/tracks/boxsmoothing.h"
#include "core/tracks/sampling.h"
#include "widgets/video/videoannotations.h"

namespace hp::ui {

TrackAnalysis analyseTrack(const TrackSpan& track, const VideoDetections& detections, double fps,
                           const core::Quirks& quirks)
{
    // The mining functions index a whole video's frames by entry frame; give them just the
    // entries' frames, renumbered 0..n-1, which is the same computation without materialising
    // every frame of a long video.
    TrackAnalysis analysis;
    core::ObjectTrack local;
    local.index = track.trackIndex;
    std::vector<core::FrameDetections> frames;
    frames.reserve(track.entries.size());
    for (const core::TrackEntry& entry : track.entries) {
        if (entry.object < 0 || entry.object >= int(detections.objects(entry.frame).size()))
            continue;
        local.entries.push_back({std::int32_t(frames.size()), entry.object});
        frames.push_back(detections.frame(entry.frame));
        analysis.entryFrames.push_back(entry.frame);
        analysis.objectBoxes.push_back(frames.back().objects[std::size_t(entry.object)].box);
    }
    analysis.objectSquares = core::smoothAndDilate(analysis.objectBoxes, quirks);
    analysis.mined =
        core::mineObjectTrack(std::move(local), frames, core::objectSampleRate(fps), quirks);
    for (core::ObjectTrackSample& sample : analysis.mined.samples)
        sample.frame = analysis.entryFrames[std::size_t(sample.frame)];
    for (core::TrackEntry& entry : analysis.mined.track.entries)
        entry.frame = analysis.entryFrames[std::size_t(entry.frame)];
    return analysis;
}

} // namespace hp::ui
