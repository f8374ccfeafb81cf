// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

namespace hp::core {

/// Object-track sample rate (reference §2.1 `save_jpeg_for_vid`): 5 when the video's fps is
/// exactly 50, else 6 (so 59.94 fps gives one sample every 6 entries, about 10 per second).
int objectSampleRate(double fps) noexcept;

/// Hand-track sample rate (reference §2.2): `int(fps / 10)` (59.94 and 50 give 5, 29.97
/// gives 2, 90 gives 9). The reference fails for fps < 10; this returns at least 1.
int handSampleRate(double fps) noexcept;

/// Entry positions 0, r, 2r, ... below `count` (r = `rate` >= 1). Sampling runs over a
/// track's entries, not raw frame numbers, so missed frames are skipped.
std::vector<int> samplePositions(int count, int rate);

/// A run of consecutive samples of a track: samples [first, first + count).
struct SampleRange {
    int first = 0;
    int count = 0;

    friend bool operator==(const SampleRange&, const SampleRange&) = default;
};

/// Splits `sampleCount` samples into segments of `maxLength` (256): segment s covers
/// [256 s, 256 s + 256). Splitting stops at the first segment shorter than
/// `minFrames / sampleRate` (32 // r: 5 for r = 6, 6 for r = 5), which is dropped
/// (reference §2.1 "Splitting"), so only a short tail is ever lost.
std::vector<SampleRange> splitSegments(int sampleCount, int sampleRate, int maxLength = 256,
                                       int minFrames = 32);

} // namespace hp::core
