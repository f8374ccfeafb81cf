// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <span>
#include <vector>

namespace hp::core {

/// How a window with an even number of values picks its median.
enum class EvenMedian {
    Upper, ///< the upper-middle value (rank n/2 of 0..n-1): scipy `ndimage.median_filter`
    Mean,  ///< the mean of the two middle values: numpy `median` / `nanmedian`
};

/// The index a scipy `mode='reflect'` border maps `index` to for a line of `length` values:
/// half-sample symmetric extension (d c b a | a b c d | d c b a), repeated as often as needed
/// for windows longer than the line. `length` must be > 0.
int reflectIndex(int index, int length) noexcept;

/// 1-D median filter with scipy's window placement and `reflect` borders: the window of
/// element i covers i - size/2 .. i + (size-1)/2 (for size 10: i-5 .. i+4). With
/// EvenMedian::Upper it equals `scipy.ndimage.median_filter(x, size, mode='reflect')`
/// (reference §2.1). Values should not be NaN (they would be skipped, where scipy sorts them
/// last). Returns x.size() values; empty in, empty out. O(n * size). Throws InvalidArgument when
/// size < 1.
std::vector<double> medianFilter(std::span<const double> x, int size,
                                 EvenMedian even = EvenMedian::Upper);

/// medianFilter of two series of the same length at once (the widths and heights of a box
/// sequence): outA and outB get exactly the values of medianFilter(a, ...) and
/// medianFilter(b, ...), at about the cost of one call (the two windows are kept side by
/// side, without data-dependent branches). `outA` and `outB` must have a.size() values.
/// Throws InvalidArgument when size < 1 or the lengths differ. Thread-safe.
void medianFilterPair(std::span<const double> a, std::span<const double> b, int size,
                      EvenMedian even, std::span<double> outA, std::span<double> outB);

/// medianFilterPair at the positions `at` only: outA[k] = medianFilter(a, size, even)[at[k]]
/// and outB[k] likewise (bit-identical), for outputs of at.size() values. Each window is
/// ranked on its own, O(size²) per position: cheaper than sliding over every value when the
/// positions are sparse (every 5th or 6th entry of a track). Throws InvalidArgument when
/// size < 1, a and b differ in length, an output is not at.size() long or a position is
/// outside a. Thread-safe.
void medianFilterPairAt(std::span<const double> a, std::span<const double> b, int size,
                        EvenMedian even, std::span<const int> at, std::span<double> outA,
                        std::span<double> outB);

/// `scipy.ndimage.generic_filter(x, np.nanmedian, size, mode='reflect')` (reference §2.2):
/// the same windows, NaNs ignored, the two middle values averaged for an even count, NaN when
/// the whole window is NaN. Throws InvalidArgument when size < 1.
std::vector<double> nanMedianFilter(std::span<const double> x, int size);

} // namespace hp::core
