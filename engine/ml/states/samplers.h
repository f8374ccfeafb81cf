// SPDX-License-Identifier: GPL-3.0-or-later
// Which frames of a track strip each method pairs (reference.md §3.4-§3.8, §2.4), as pure
// functions of a SampleRng so their statistics can be tested. Indices are strip positions
// 0..length-1.
#pragma once

#include "ml/states/samplerng.h"

#include <cstdint>
#include <span>
#include <vector>

namespace hp::ml {

/// A segment [start, start + length) of a strip.
struct Segment {
    int start = 0;
    int length = 0;
};

/// §3.4: the whole strip when length <= maxLength, else a window of maxLength starting at
/// start ~ U{0 .. length - maxLength - 1} (torch.randint's exclusive upper bound).
Segment drawSegment(int length, int maxLength, SampleRng& rng);

struct FramePair {
    int first = 0;
    int second = 0;
};

/// TSC (§3.4, configs/tsc.yaml maxlen 100): in a drawn segment of length ℓ with w = ℓ // 4,
/// off = floor(U·(ℓ - w + 1)) and two independent d = floor(U·w); the frames are
/// start + off + d1 and start + off + d2 (|x - y| < w). With w = 0 (ℓ < 4, which mined strips
/// never have) the index is clamped to the segment instead of running past it.
FramePair drawTscPair(int length, SampleRng& rng, int maxLength = 100);

/// OHC (§2.4): the object entry oho uniform over `handValid`, then the hand entry ohh uniform
/// over {v in handValid : |v - oho| <= length // 4}. `handValid` must not be empty.
FramePair drawOhcPair(std::span<const int> handValid, int length, SampleRng& rng);

struct FrameTriplet {
    int anchor = 0;
    int positive = 0;
    int negative = 0;
};

/// TCN (§3.7, maxlen 32): a segment as drawSegment, w = ℓ // 4 (at least 1); a fair coin picks
/// the last window [ℓ-w, ℓ) or the first [0, w) for anchor and positive (each uniform in it);
/// the negative is uniform in the opposite end window. Offsets are added to the segment start.
FrameTriplet drawTcnTriplet(int length, SampleRng& rng, int maxLength = 32);

/// SimCLR+TCN (§3.8): x1 ~ U{0..L-1}, x2 ~ U{x1..L-1} over the whole strip.
FramePair drawSimClrTcnPair(int length, SampleRng& rng);

/// A uniform permutation of 0..n-1 (one shuffled pass of a DataLoader).
std::vector<std::int64_t> shuffledOrder(std::int64_t n, SampleRng& rng);

/// torch WeightedRandomSampler(weights, count, replacement=True): `count` indices drawn
/// independently with probability proportional to `weights` (all >= 0, not all 0).
std::vector<std::int64_t> weightedSample(std::span<const double> weights, std::int64_t count,
                                         SampleRng& rng);

} // namespace hp::ml
