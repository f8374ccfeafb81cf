// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace hp::core {

/// `np.argsort(values)` with NumPy's default kind ('quicksort': the introsort of NumPy 1.17 and
/// later, median-of-3 partitions, insertion sort below 16 elements, heapsort past a depth of
/// 2·log2(n)), reproduced so that ties come out in the same order as in NumPy. That order is
/// not stable and it matters: the EPIC-ROI reference sorts tied recall values this way before
/// its trapezoid. NaN sorts last, as in NumPy. O(n log n); thread-safe.
std::vector<std::size_t> numpyArgsort(std::span<const double> values);

} // namespace hp::core
