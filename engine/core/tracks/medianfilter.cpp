// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/medianfilter.h"

#include "core/base/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hp::core {

int reflectIndex(int index, int length) noexcept
{
    const int period = 2 * length;
    int k = index % period;
    if (k < 0)
        k += period;
    return k < length ? k : period - 1 - k;
}

namespace {

void checkSize(int size)
{
    if (size < 1)
        throw InvalidArgument("median filter size", "must be at least 1");
}

/// Element `at` of the reflected line.
double valueAt(std::span<const double> x, int at)
{
    const int n = int(x.size());
    return x[std::size_t((at >= 0 && at < n) ? at : reflectIndex(at, n))];
}

/// The median of a sorted, non-empty window.
double medianOf(const std::vector<double>& sorted, EvenMedian even)
{
    const std::size_t mid = sorted.size() / 2;
    if (sorted.size() % 2 == 1 || even == EvenMedian::Upper)
        return sorted[mid];
    return (sorted[mid - 1] + sorted[mid]) / 2;
}

/// The number of values of `sorted` below `v`: the position of the first one >= v.
std::size_t countBelow(const std::vector<double>& sorted, double v) noexcept
{
    std::size_t n = 0;
    for (const double x : sorted)
        n += x < v ? 1 : 0;
    return n;
}

/// Slides the window of scipy's placement over x, keeping its non-NaN values sorted (one
/// removal and one insertion per step instead of a selection per element), and writes
/// `medianOf` of each window, or NaN for a window with no value.
std::vector<double> slidingMedian(std::span<const double> x, int size, EvenMedian even)
{
    checkSize(size);
    const int n = int(x.size());
    std::vector<double> out(x.size());
    if (n == 0)
        return out;
    const int before = size / 2; // the window of i is [i - before, i - before + size)
    std::vector<double> window;
    window.reserve(std::size_t(size));
    for (int k = 0; k < size; ++k) {
        const double v = valueAt(x, k - before);
        if (!std::isnan(v))
            window.push_back(v);
    }
    std::sort(window.begin(), window.end());
    for (int i = 0;; ++i) {
        out[std::size_t(i)] =
            window.empty() ? std::numeric_limits<double>::quiet_NaN() : medianOf(window, even);
        if (i + 1 == n)
            break;
        const double leaving = valueAt(x, i - before);
        const double entering = valueAt(x, i - before + size);
        if (std::isnan(leaving) || std::isnan(entering)) {
            if (!std::isnan(leaving))
                window.erase(std::lower_bound(window.begin(), window.end(), leaving));
            if (!std::isnan(entering))
                window.insert(std::upper_bound(window.begin(), window.end(), entering), entering);
            continue;
        }
        // The common case: replace one value and shift the values between its old and new
        // rank (found by counting, without unpredictable branches) by one place.
        const std::size_t from = countBelow(window, leaving);
        const std::size_t to = countBelow(window, entering);
        // Plain loops: a library move costs more than the few values moved.
        double* w = window.data();
        if (to > from) {
            for (std::size_t k = from; k + 1 < to; ++k)
                w[k] = w[k + 1];
            w[to - 1] = entering;
        } else {
            for (std::size_t k = from; k > to; --k)
                w[k] = w[k - 1];
            w[to] = entering;
        }
    }
    return out;
}

} // namespace

std::vector<double> medianFilter(std::span<const double> x, int size, EvenMedian even)
{
    return slidingMedian(x, size, even);
}

std::vector<double> nanMedianFilter(std::span<const double> x, int size)
{
    return slidingMedian(x, size, EvenMedian::Mean);
}

} // namespace hp::core
