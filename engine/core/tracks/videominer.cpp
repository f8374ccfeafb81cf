// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/videominer.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/sampling.h"
#include "core/tracks/trackhands.h"

#include <chrono>
#include <span>

namespace fs = std::filesystem;

namespace hp::core {
namespace {

/// Collects strips and crop jobs while the tracks are planned.
struct CropPlan {
    fs::path root;
    std::vector<StripPlan> strips;
    std::vector<CropJob> jobs;

    /// Adds a strip of `slots` crops at root/folder/name.jpg; returns its index and sets
    /// `relative` to the path below root.
    int add(const char* folder, const std::string& name, int slots, std::string& relative)
    {
        relative = str(folder, "/", name, ".jpg");
        strips.push_back({root / folder / (name + ".jpg"), slots});
        return int(strips.size()) - 1;
    }
};

void planObjectTracks(const std::string& code, VideoMiningResult& result, CropPlan* plan)
{
    for (const MinedObjectTrack& track : result.objectTracks) {
        std::vector<SegmentStrips>& segments = result.objectSegments.emplace_back();
        for (std::size_t s = 0; s < track.segments.size(); ++s) {
            const SampleRange range = track.segments[s];
            SegmentStrips seg;
            seg.name = objectSegmentName(code, track.track.index, int(s));
            seg.range = range;
            for (int k = range.first; k < range.first + range.count; ++k)
                seg.handCount += track.samples[std::size_t(k)].hand ? 1 : 0;
            if (plan) {
                const int objectStrip =
                    plan->add(kObjectStripFolder, seg.name, range.count, seg.objectStrip);
                const int handStrip = seg.handCount > 0 ? plan->add(kHandStripFolder, seg.name,
                                                                    range.count, seg.handStrip)
                                                        : -1;
                for (int k = 0; k < range.count; ++k) {
                    const ObjectTrackSample& sample = track.samples[std::size_t(range.first + k)];
                    plan->jobs.push_back(
                        {sample.frame, objectStrip, k, sample.objectCrop, CropStyle::Strip});
                    if (sample.handCrop)
                        plan->jobs.push_back(
                            {sample.frame, handStrip, k, *sample.handCrop, CropStyle::Strip});
                }
            }
            segments.push_back(std::move(seg));
        }
    }
}

void planHandTracks(const std::string& code, VideoMiningResult& result, CropPlan* plan)
{
    for (const HandTrack& track : result.handTracks) {
        std::vector<SegmentStrips>& segments = result.handSegments.emplace_back();
        const std::vector<int> frames = track.sampledFrames();
        for (int first = 0, s = 0; first < int(frames.size());
             first += kHandTrackSegmentLength, ++s) {
            SegmentStrips seg;
            seg.name = handSegmentName(code, track, s);
            seg.range = {first, std::min(kHandTrackSegmentLength, int(frames.size()) - first)};
            seg.handCount = seg.range.count;
            if (plan) {
                const int strip =
                    plan->add(kHandTrackStripFolder, seg.name, seg.range.count, seg.handStrip);
                for (int k = 0; k < seg.range.count; ++k) {
                    const int f = frames[std::size_t(first + k)];
                    plan->jobs.push_back({f, strip, k, track.boxes[std::size_t(f - track.start)],
                                          CropStyle::HandTrack});
                }
            }
            segments.push_back(std::move(seg));
        }
    }
}

} // namespace

VideoMiningResult mineVideo(VideoMiningInput input, const MiningSelection& selection,
                            const MiningOptions& options, Feedback& feedback)
{
    const auto start = std::chrono::steady_clock::now();
    if (!(input.fps > 0))
        throw InvalidArgument(input.code, str("frame rate ", input.fps, " is not positive"));
    VideoMiningResult result;
    result.detectionFrames = std::int64_t(input.detections.size());
    std::vector<FrameDetections>& frames = input.detections;
    if (input.videoFrames > 0 && input.videoFrames != std::int64_t(frames.size())) {
        const std::int64_t overlap = std::min<std::int64_t>(input.videoFrames, frames.size());
        result.warnings.push_back(str(input.code, ": ", frames.size(),
                                      " detection frames but the video has ", input.videoFrames,
                                      " frames; mining the first ", overlap));
        frames.resize(std::size_t(overlap));
    }
    result.minedFrames = std::int64_t(frames.size());
    result.cleanup = sanitizeDetections(frames);
    const std::span<const FrameDetections> video(frames);

    feedback.setStage(str(input.code, ": linking"));
    if (selection.objects) {
        ObjectTrackerOptions trackerOptions;
        trackerOptions.quirks = options.quirks;
        ObjectTracker tracker(trackerOptions);
        for (std::size_t f = 0; f < frames.size(); ++f) {
            if (f % 4096 == 0) {
                feedback.throwIfCanceled();
                feedback.setProgress(double(f), double(frames.size()), "frames");
            }
            tracker.addFrame(frames[f].objects);
        }
        const int rate = objectSampleRate(input.fps);
        const TrackHandOptions handOptions;
        const VideoHandMatches handMatches(video, handOptions.objectThreshold,
                                           handOptions.handThreshold);
        for (ObjectTrack& track : tracker.finish())
            result.objectTracks.push_back(
                mineObjectTrack(std::move(track), video, rate, options.quirks, &handMatches));
    }
    if (selection.hands) {
        feedback.throwIfCanceled();
        HandTrackOptions handOptions;
        handOptions.quirks = options.quirks;
        result.handTracks =
            mineHandTracks(video, input.fps, input.width, input.height, handOptions);
    }
    if (selection.acpFrames)
        result.acpFrames = acpFrames(video, options.acpContactOnly);

    CropPlan plan{input.stripDir, {}, {}};
    CropPlan* planning = options.crops ? &plan : nullptr;
    planObjectTracks(input.code, result, planning);
    planHandTracks(input.code, result, planning);
    if (!plan.jobs.empty()) {
        feedback.setStage(str(input.code, ": crops"));
        for (const char* folder : {kObjectStripFolder, kHandStripFolder, kHandTrackStripFolder})
            fs::create_directories(input.stripDir / folder);
        const std::unique_ptr<VideoReader> reader =
            VideoReader::open(input.videoPath, input.videoOptions);
        result.crops = renderStrips(*reader, plan.strips, std::move(plan.jobs), feedback);
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

} // namespace hp::core
