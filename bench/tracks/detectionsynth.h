// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic HOA-like detection sequences for the track-mining benchmark and the Python
// cross-check test, plus the JSON form bench/tracks/reference_tracks.py reads.
#pragma once

#include "core/geom/detections.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace hp::bench {

/// Shape of one synthetic video's detections.
struct DetectionSynthOptions {
    int frames = 1500;
    double fps = 59.94;
    int concurrentObjects = 3; ///< true objects alive at a time (on average)
    double dropout = 0.06;     ///< chance a true object is not detected in a frame
    int clutter = 2;           ///< low-score boxes per frame (at most)
    double handChance = 0.7;   ///< chance per frame and side that a hand is present
    std::uint64_t seed = 1;
};

/// splitmix64: the same stream on every platform, unlike std:: distributions.
class SynthRandom {
public:
    explicit SynthRandom(std::uint64_t seed)
        : m_state(seed)
    {
    }
    std::uint64_t next()
    {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    int below(int n) { return int(next() % std::uint64_t(n)); }

private:
    std::uint64_t m_state;
};

/// Detections of a kitchen-like video: objects that live a few seconds and drift, are missed
/// now and then, low-score clutter, and hands that touch live objects (with an offset that
/// points at them) or float free. Object order within a frame is shuffled.
inline std::vector<core::FrameDetections> synthesizeDetections(const DetectionSynthOptions& o)
{
    struct Truth {
        double cx, cy, w, h, vx, vy;
        int left;
    };
    SynthRandom rng(o.seed);
    std::vector<Truth> alive;
    std::vector<core::FrameDetections> frames(std::size_t(std::max(0, o.frames)));
    for (int f = 0; f < o.frames; ++f) {
        while (int(alive.size()) < o.concurrentObjects && rng.uniform() < 0.05)
            alive.push_back({rng.uniform(0.15, 0.85), rng.uniform(0.15, 0.85),
                             rng.uniform(0.05, 0.3), rng.uniform(0.08, 0.4),
                             rng.uniform(-0.002, 0.002), rng.uniform(-0.002, 0.002),
                             20 + rng.below(600)});
        core::FrameDetections& frame = frames[std::size_t(f)];
        frame.frameNumber = f + 1;
        for (Truth& t : alive) {
            t.cx = std::clamp(t.cx + t.vx + rng.uniform(-0.003, 0.003), 0.05, 0.95);
            t.cy = std::clamp(t.cy + t.vy + rng.uniform(-0.003, 0.003), 0.05, 0.95);
            if (rng.uniform() < o.dropout)
                continue;
            const double jw = t.w * rng.uniform(0.93, 1.07);
            const double jh = t.h * rng.uniform(0.93, 1.07);
            core::Box box{t.cx - jw / 2, t.cy - jh / 2, t.cx + jw / 2, t.cy + jh / 2};
            frame.objects.push_back({box.clamped(0, 1), float(rng.uniform(0.25, 0.99))});
        }
        for (int c = rng.below(o.clutter + 1); c > 0; --c) {
            const double x = rng.uniform(0, 0.9), y = rng.uniform(0, 0.9);
            frame.objects.push_back({{x, y, x + rng.uniform(0.02, 0.1), y + rng.uniform(0.02, 0.1)},
                                     float(rng.uniform(0.01, 0.3))});
        }
        for (std::size_t k = frame.objects.size(); k > 1; --k)
            std::swap(frame.objects[k - 1], frame.objects[std::size_t(rng.below(int(k)))]);
        for (const core::HandSide side : {core::HandSide::Left, core::HandSide::Right}) {
            if (rng.uniform() >= o.handChance)
                continue;
            core::HandDetection hand;
            hand.side = side;
            hand.score = float(rng.uniform(0.05, 1.0));
            hand.state = core::HandState(rng.below(5));
            const double hw = rng.uniform(0.06, 0.16), hh = rng.uniform(0.1, 0.25);
            double hx, hy;
            if (!frame.objects.empty() && rng.uniform() < 0.8) {
                const core::Box& b =
                    frame.objects[std::size_t(rng.below(int(frame.objects.size())))].box;
                hx = std::clamp(b.center().x + rng.uniform(-0.1, 0.1), 0.0, 1.0);
                hy = std::clamp(b.bottom + rng.uniform(-0.05, 0.1), 0.0, 1.0);
                hand.objectOffset = {
                    std::clamp(b.center().x - hx + rng.uniform(-0.02, 0.02), -1.0, 1.0),
                    std::clamp(b.center().y - hy + rng.uniform(-0.02, 0.02), -1.0, 1.0)};
            } else {
                hx = rng.uniform(0.1, 0.9);
                hy = rng.uniform(0.3, 0.95);
                hand.objectOffset = {rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)};
            }
            hand.box = core::Box{hx - hw / 2, hy - hh / 2, hx + hw / 2, hy + hh / 2}.clamped(0, 1);
            frame.hands.push_back(hand);
        }
        // The data are float32 in the HOA files: round like them.
        for (auto& obj : frame.objects)
            obj.box = {float(obj.box.left), float(obj.box.top), float(obj.box.right),
                       float(obj.box.bottom)};
        for (auto& hand : frame.hands) {
            hand.box = {float(hand.box.left), float(hand.box.top), float(hand.box.right),
                        float(hand.box.bottom)};
            hand.objectOffset = {float(hand.objectOffset.x), float(hand.objectOffset.y)};
        }
        alive.erase(
            std::remove_if(alive.begin(), alive.end(), [](Truth& t) { return --t.left <= 0; }),
            alive.end());
    }
    return frames;
}

/// One video as reference_tracks.py reads it.
struct SynthVideo {
    std::string id;
    double fps = 59.94;
    int width = 456;
    int height = 256;
    std::vector<core::FrameDetections> frames;
};

/// Writes one video of the JSON form of reference_tracks.py (`first`: no separating comma);
/// numbers with 17 digits so Python reads exactly the doubles C++ holds.
inline void writeReferenceVideo(std::FILE* out, const SynthVideo& video, bool first)
{
    std::fprintf(out,
                 "%s{\"id\": \"%s\", \"fps\": %.17g, \"width\": %d, \"height\": %d, \"frames\": [",
                 first ? "" : ", ", video.id.c_str(), video.fps, video.width, video.height);
    for (std::size_t f = 0; f < video.frames.size(); ++f) {
        const core::FrameDetections& frame = video.frames[f];
        std::fputs(f ? ", {\"hands\": [" : "{\"hands\": [", out);
        for (std::size_t h = 0; h < frame.hands.size(); ++h) {
            const core::HandDetection& d = frame.hands[h];
            std::fprintf(out, "%s[%.17g, %.17g, %.17g, %.17g, %.17g, %d, %.17g, %.17g, %d]",
                         h ? ", " : "", d.box.left, d.box.top, d.box.right, d.box.bottom,
                         double(d.score), int(d.state), d.objectOffset.x, d.objectOffset.y,
                         int(d.side));
        }
        std::fputs("], \"objects\": [", out);
        for (std::size_t k = 0; k < frame.objects.size(); ++k) {
            const core::ObjectDetection& d = frame.objects[k];
            std::fprintf(out, "%s[%.17g, %.17g, %.17g, %.17g, %.17g]", k ? ", " : "", d.box.left,
                         d.box.top, d.box.right, d.box.bottom, double(d.score));
        }
        std::fputs("]}", out);
    }
    std::fputs("]}", out);
}

/// Writes `videos` as the whole input document of reference_tracks.py.
inline void writeReferenceInput(std::FILE* out, const std::vector<SynthVideo>& videos)
{
    std::fputs("{\"videos\": [", out);
    for (std::size_t v = 0; v < videos.size(); ++v)
        writeReferenceVideo(out, videos[v], v == 0);
    std::fputs("]}\n", out);
}

} // namespace hp::bench
