// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/medianfilter.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

/// Two lanes of doubles (GCC/Clang vector extension: element-wise operators and selects,
/// compiled to one SIMD instruction each).
using Lanes = double __attribute__((vector_size(2 * sizeof(double))));

/// slidingMedian of two NaN-free series of length n at once, one per lane: the windows of
/// both advance together, their ranks are counted and their values placed by lane-wise
/// selects, so a step has no data-dependent branch and no memmove.
void slidingMedianPair(std::span<const double> a, std::span<const double> b, int size,
                       EvenMedian even, std::span<double> outA, std::span<double> outB)
{
    const int n = int(a.size());
    const int before = size / 2;
    const std::size_t full = std::size_t(size);
    // The reflected lines, interleaved: ext[i] holds element i - before of both.
    std::vector<Lanes> ext(std::size_t(n + size - 1));
    for (int i = 0; i < int(ext.size()); ++i)
        ext[std::size_t(i)] = Lanes{valueAt(a, i - before), valueAt(b, i - before)};
    // The sorted windows, interleaved, in w[0, size); both buffers are padded by one on
    // each side so that every read of the select loop stays inside them.
    std::vector<Lanes> buffers(2 * (full + 2));
    Lanes* w = buffers.data() + 1;
    Lanes* next = buffers.data() + full + 3;
    for (int lane = 0; lane < 2; ++lane) {
        std::vector<double> first(full);
        for (std::size_t k = 0; k < full; ++k)
            first[k] = ext[k][lane];
        std::sort(first.begin(), first.end());
        for (std::size_t k = 0; k < full; ++k)
            w[k][lane] = first[k];
    }
    const std::size_t mid = full / 2;
    const bool mean = full % 2 == 0 && even == EvenMedian::Mean;
    for (int i = 0;; ++i) {
        const Lanes median = mean ? (w[mid - 1] + w[mid]) / 2 : w[mid];
        outA[std::size_t(i)] = median[0];
        outB[std::size_t(i)] = median[1];
        if (i + 1 == n)
            break;
        // Drop `leaving` (the first value equal to it, at rank `from`) and insert
        // `entering` after the values below it, at rank `at` of the new window.
        const Lanes leaving = ext[std::size_t(i)];
        const Lanes entering = ext[std::size_t(i) + full];
        // Ranks are counted in doubles (exact for such small integers): SSE2, the x86-64
        // baseline, compares doubles lane-wise but not 64-bit integers.
        const Lanes one = Lanes{} + 1.0;
        const Lanes zero{};
        Lanes from{};
        Lanes to{};
        for (std::size_t k = 0; k < full; ++k) {
            from += w[k] < leaving ? one : zero;
            to += w[k] < entering ? one : zero;
        }
        const Lanes at = to > from ? to - one : to;
        for (std::size_t k = 0; k < full; ++k) {
            // Rank k of the window without `leaving` is w[k] below `from`, else w[k + 1];
            // the new window holds that below `at`, `entering` at `at`, rank k - 1 above.
            const Lanes rank = Lanes{} + double(k);
            const Lanes kept = rank < from ? w[k] : w[k + 1];
            const Lanes shifted = rank - one < from ? w[k - 1] : w[k];
            next[k] = rank < at ? kept : (rank == at ? entering : shifted);
        }
        std::swap(w, next);
    }
}

/// slidingMedianPair at the positions `at` only: each window is ranked on its own. A value's
/// rank is the number of values below it plus the equal ones before it, so the ranks are
/// 0..size-1 and the value of rank r is sorted[r]; it is picked with a select (bits kept).
void rankedMedianPair(std::span<const double> a, std::span<const double> b, int size,
                      EvenMedian even, std::span<const int> at, std::span<double> outA,
                      std::span<double> outB)
{
    const int before = size / 2;
    const std::size_t full = std::size_t(size);
    const double mid = double(full / 2);
    const bool mean = full % 2 == 0 && even == EvenMedian::Mean;
    const Lanes one = Lanes{} + 1.0;
    const Lanes zero{};
    std::vector<Lanes> window(full);
    for (std::size_t k = 0; k < at.size(); ++k) {
        for (std::size_t j = 0; j < full; ++j) {
            const int x = at[k] - before + int(j);
            window[j] = Lanes{valueAt(a, x), valueAt(b, x)};
        }
        Lanes upper{};
        Lanes lower{};
        for (std::size_t i = 0; i < full; ++i) {
            const Lanes v = window[i];
            Lanes rank{};
            for (std::size_t j = 0; j < i; ++j)
                rank += window[j] <= v ? one : zero;
            for (std::size_t j = i + 1; j < full; ++j)
                rank += window[j] < v ? one : zero;
            upper = rank == mid ? v : upper;
            lower = rank == mid - 1 ? v : lower;
        }
        const Lanes median = mean ? (lower + upper) / 2 : upper;
        outA[k] = median[0];
        outB[k] = median[1];
    }
}

bool hasNan(std::span<const double> x) noexcept
{
    return std::any_of(x.begin(), x.end(), [](double v) { return std::isnan(v); });
}

} // namespace

void medianFilterPair(std::span<const double> a, std::span<const double> b, int size,
                      EvenMedian even, std::span<double> outA, std::span<double> outB)
{
    checkSize(size);
    if (b.size() != a.size() || outA.size() != a.size() || outB.size() != a.size())
        throw InvalidArgument("median filter pair", "the series and outputs differ in length");
    if (a.empty())
        return;
    if (hasNan(a) || hasNan(b)) {
        const std::vector<double> ma = slidingMedian(a, size, even);
        const std::vector<double> mb = slidingMedian(b, size, even);
        std::copy(ma.begin(), ma.end(), outA.begin());
        std::copy(mb.begin(), mb.end(), outB.begin());
        return;
    }
    slidingMedianPair(a, b, size, even, outA, outB);
}

void medianFilterPairAt(std::span<const double> a, std::span<const double> b, int size,
                        EvenMedian even, std::span<const int> at, std::span<double> outA,
                        std::span<double> outB)
{
    checkSize(size);
    if (b.size() != a.size() || outA.size() != at.size() || outB.size() != at.size())
        throw InvalidArgument("median filter pair", "the series or outputs differ in length");
    for (const int p : at)
        if (p < 0 || std::size_t(p) >= a.size())
            throw InvalidArgument("median filter pair",
                                  str("position ", p, " is outside the ", a.size(), " values"));
    if (hasNan(a) || hasNan(b)) {
        const std::vector<double> ma = slidingMedian(a, size, even);
        const std::vector<double> mb = slidingMedian(b, size, even);
        for (std::size_t k = 0; k < at.size(); ++k) {
            outA[k] = ma[std::size_t(at[k])];
            outB[k] = mb[std::size_t(at[k])];
        }
        return;
    }
    rankedMedianPair(a, b, size, even, at, outA, outB);
}

std::vector<double> medianFilter(std::span<const double> x, int size, EvenMedian even)
{
    return slidingMedian(x, size, even);
}

std::vector<double> nanMedianFilter(std::span<const double> x, int size)
{
    return slidingMedian(x, size, EvenMedian::Mean);
}

} // namespace hp::core
