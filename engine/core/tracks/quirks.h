// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace hp::core {

/// The reference's documented bugs (reference.md §2.1, §2.2). Each flag `true` reproduces the
/// authors' behaviour (the default, so mined data matches theirs); `false` gives the corrected
/// behaviour. `handprobe mine --fix-quirks` uses fixed().
struct Quirks {
    /// §2.1: the miss buffer counts every missed frame over a track's life and is never reset
    /// on a match. Fixed: reset on every match, so only consecutive misses close a track.
    bool cumulativeMissBuffer = true;
    /// §2.1: scipy `median_filter` with an even window (10) takes the upper-middle element.
    /// Fixed: the mean of the two middle elements (a true median).
    bool upperMedian = true;
    /// §2.1: when a left and a right hand both touch the object, the pick indexes the frame's
    /// hand list (`hands[0]` or `hands[1]`) instead of the kept pair. Fixed: the kept hand of
    /// the side chosen most often so far in the track.
    bool frameHandIndexing = true;
    /// §2.2: a run of valid hand frames that reaches the last frame ends at n-1, dropping the
    /// last frame. Fixed: it ends at n.
    bool runEndDropsLastFrame = true;

    /// The authors' behaviour (all quirks reproduced).
    static Quirks reference() noexcept { return {}; }
    /// Every quirk corrected.
    static Quirks fixed() noexcept { return {false, false, false, false}; }

    friend bool operator==(const Quirks&, const Quirks&) = default;
};

} // namespace hp::core
