// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/minedtrack.h"

#include "core/tracks/boxsmoothing.h"
#include "core/tracks/trackhands.h"

#include <utility>

namespace hp::core {

std::vector<int> MinedObjectTrack::handSamples() const
{
    std::vector<int> valid;
    for (int k = 0; k < int(samples.size()); ++k)
        if (samples[k].hand)
            valid.push_back(k);
    return valid;
}

MinedObjectTrack mineObjectTrack(ObjectTrack track, std::span<const FrameDetections> frames,
                                 int sampleRate, const Quirks& quirks,
                                 const VideoHandMatches* handMatches)
{
    const std::size_t n = track.entries.size();
    std::vector<Box> objectBoxes(n);
    double scoreSum = 0;
    for (std::size_t e = 0; e < n; ++e) {
        const TrackEntry& entry = track.entries[e];
        const ObjectDetection& object =
            frames[std::size_t(entry.frame)].objects[std::size_t(entry.object)];
        objectBoxes[e] = object.box;
        scoreSum += object.score;
    }

    TrackHandOptions handOptions;
    handOptions.quirks = quirks;
    const std::vector<int> hands =
        handMatches ? associateTrackHands(track, frames, *handMatches, handOptions)
                    : associateTrackHands(track, frames, handOptions);
    // The hand boxes of the entries with a hand, compacted; where in that sequence each
    // sampled entry with a hand sits.
    const std::vector<int> positions = samplePositions(int(n), sampleRate);
    std::vector<Box> handBoxes;
    handBoxes.reserve(n);
    std::vector<int> handPositions;
    handPositions.reserve(positions.size());
    std::size_t next = 0; // next sampled position
    for (std::size_t e = 0; e < n; ++e) {
        const bool sampled = next < positions.size() && int(e) == positions[next];
        next += sampled ? 1 : 0;
        if (hands[e] < 0)
            continue;
        if (sampled)
            handPositions.push_back(int(handBoxes.size()));
        handBoxes.push_back(frames[std::size_t(track.entries[e].frame)].hands[hands[e]].box);
    }
    // Only the sampled entries' boxes are kept, so only theirs are smoothed.
    const std::vector<Box> objectCrops = smoothAndDilateAt(objectBoxes, positions, quirks);
    const std::vector<Box> handCrops = smoothAndDilateAt(handBoxes, handPositions, quirks);

    MinedObjectTrack mined;
    mined.sampleRate = sampleRate;
    mined.meanScore = n ? scoreSum / double(n) : 0.0;
    mined.samples.reserve(positions.size());
    std::size_t handAt = 0; // position in handCrops
    for (std::size_t k = 0; k < positions.size(); ++k) {
        const int e = positions[k];
        const TrackEntry& entry = track.entries[std::size_t(e)];
        const FrameDetections& frame = frames[std::size_t(entry.frame)];
        ObjectTrackSample& s = mined.samples.emplace_back();
        s.entry = e;
        s.frame = entry.frame;
        s.objectIndex = entry.object;
        s.object = frame.objects[std::size_t(entry.object)];
        s.objectCrop = objectCrops[k];
        if (hands[std::size_t(e)] >= 0) {
            s.handIndex = hands[std::size_t(e)];
            s.hand = frame.hands[std::size_t(s.handIndex)];
            s.handCrop = handCrops[handAt++];
        }
    }
    mined.segments = splitSegments(int(mined.samples.size()), sampleRate);
    mined.track = std::move(track);
    return mined;
}

} // namespace hp::core
