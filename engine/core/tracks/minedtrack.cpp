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
    const std::vector<Box> objectCrops = smoothAndDilate(objectBoxes, quirks);

    TrackHandOptions handOptions;
    handOptions.quirks = quirks;
    const std::vector<int> hands =
        handMatches ? associateTrackHands(track, frames, *handMatches, handOptions)
                    : associateTrackHands(track, frames, handOptions);
    std::vector<Box> handBoxes;
    handBoxes.reserve(n);
    for (std::size_t e = 0; e < n; ++e)
        if (hands[e] >= 0)
            handBoxes.push_back(frames[std::size_t(track.entries[e].frame)].hands[hands[e]].box);
    const std::vector<Box> handCrops = smoothAndDilate(handBoxes, quirks);

    MinedObjectTrack mined;
    mined.sampleRate = sampleRate;
    mined.meanScore = n ? scoreSum / double(n) : 0.0;
    const std::vector<int> positions = samplePositions(int(n), sampleRate);
    mined.samples.reserve(positions.size());
    std::size_t handAt = 0; // position in the compacted hand sequence
    std::size_t next = 0;   // next sampled position
    for (std::size_t e = 0; e < n && next < positions.size(); ++e) {
        const bool hasHand = hands[e] >= 0;
        if (int(e) == positions[next]) {
            const TrackEntry& entry = track.entries[e];
            const FrameDetections& frame = frames[std::size_t(entry.frame)];
            ObjectTrackSample s;
            s.entry = int(e);
            s.frame = entry.frame;
            s.objectIndex = entry.object;
            s.object = frame.objects[std::size_t(entry.object)];
            s.objectCrop = objectCrops[e];
            if (hasHand) {
                s.handIndex = hands[e];
                s.hand = frame.hands[std::size_t(hands[e])];
                s.handCrop = handCrops[handAt];
            }
            mined.samples.push_back(std::move(s));
            ++next;
        }
        if (hasHand)
            ++handAt;
    }
    mined.segments = splitSegments(int(mined.samples.size()), sampleRate);
    mined.track = std::move(track);
    return mined;
}

} // namespace hp::core
