// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/handtracks.h"

#include "core/base/error.h"
#include "core/tracks/association.h"
#include "core/tracks/medianfilter.h"
#include "core/tracks/sampling.h"

#include <cmath>
#include <limits>

namespace hp::core {

std::vector<int> HandTrack::sampledFrames() const
{
    std::vector<int> frames;
    for (int f = start; f < end; f += sampleRate)
        frames.push_back(f);
    return frames;
}

std::vector<HandTrack> mineHandTracks(std::span<const FrameDetections> frames, double fps,
                                      int width, int height, const HandTrackOptions& options)
{
    if (width <= 0 || height <= 0)
        throw InvalidArgument("video size", "width and height must be positive");
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    const int n = int(frames.size());
    const int rate = handSampleRate(fps);
    std::vector<HandTrack> tracks;

    for (const HandSide side : {HandSide::Left, HandSide::Right}) {
        std::vector<double> w(n, kNaN), h(n, kNaN), cx(n, kNaN), cy(n, kNaN), score(n, kNaN);
        std::vector<int> picked(n, -1), object(n, -1);
        for (int i = 0; i < n; ++i) {
            const FrameDetections& frame = frames[std::size_t(i)];
            int best = -1;
            for (int k = 0; k < int(frame.hands.size()); ++k) {
                const HandDetection& hand = frame.hands[std::size_t(k)];
                if (hand.side == side && double(hand.score) > options.minScore &&
                    (best < 0 || hand.score > frame.hands[std::size_t(best)].score))
                    best = k;
            }
            if (best < 0)
                continue;
            const HandDetection& hand = frame.hands[std::size_t(best)];
            picked[i] = best;
            w[i] = hand.box.width();
            h[i] = hand.box.height();
            cx[i] = hand.box.center().x;
            cy[i] = hand.box.center().y;
            score[i] = hand.score;
            if (!frame.objects.empty())
                object[i] = matchHandsToObjects(frame, 0.0, 0.0, width, height)[std::size_t(best)];
        }

        const int window = 2 * rate;
        const std::vector<double> sw = nanMedianFilter(w, window);
        const std::vector<double> sh = nanMedianFilter(h, window);
        const std::vector<double> scx = nanMedianFilter(cx, window);
        const std::vector<double> scy = nanMedianFilter(cy, window);
        const std::vector<double> sscore = nanMedianFilter(score, window);

        auto addRun = [&](int start, int end) {
            if (end - start <= options.minRunLength)
                return;
            HandTrack track;
            track.side = side;
            track.start = start;
            track.end = end;
            track.sampleRate = rate;
            for (int i = start; i < end; ++i) {
                const double hw = sw[i] * options.dilation / 2;
                const double hh = sh[i] * options.dilation / 2;
                track.boxes.push_back(
                    Box{scx[i] - hw, scy[i] - hh, scx[i] + hw, scy[i] + hh}.clamped(0.0, 1.0));
                track.scores.push_back(sscore[i]);
                track.hands.push_back(picked[i]);
                track.objects.push_back(object[i]);
            }
            track.index = int(tracks.size());
            tracks.push_back(std::move(track));
        };
        int runStart = -1;
        for (int i = 0; i < n; ++i) {
            const bool valid = !std::isnan(sscore[i]);
            if (valid && runStart < 0)
                runStart = i;
            if (!valid && runStart >= 0) {
                addRun(runStart, i);
                runStart = -1;
            }
        }
        if (runStart >= 0)
            addRun(runStart, options.quirks.runEndDropsLastFrame ? n - 1 : n);
    }
    return tracks;
}

} // namespace hp::core
