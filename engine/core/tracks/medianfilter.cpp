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

/// Fills `window` with the reflected values around element i.
void gather(std::span<const double> x, int i, int size, std::vector<double>& window)
{
    const int n = int(x.size());
    const int first = i - size / 2;
    window.clear();
    for (int k = 0; k < size; ++k) {
        const int at = first + k;
        window.push_back(x[(at >= 0 && at < n) ? at : reflectIndex(at, n)]);
    }
}

/// Median of `v` (modified in place), n = v.size() > 0.
double medianOf(std::vector<double>& v, EvenMedian even)
{
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    const double upper = v[mid];
    if (v.size() % 2 == 1 || even == EvenMedian::Upper)
        return upper;
    const double lower = *std::max_element(v.begin(), v.begin() + mid);
    return (lower + upper) / 2;
}

} // namespace

std::vector<double> medianFilter(std::span<const double> x, int size, EvenMedian even)
{
    checkSize(size);
    std::vector<double> out(x.size());
    std::vector<double> window;
    window.reserve(std::size_t(size));
    for (int i = 0; i < int(x.size()); ++i) {
        gather(x, i, size, window);
        out[i] = medianOf(window, even);
    }
    return out;
}

std::vector<double> nanMedianFilter(std::span<const double> x, int size)
{
    checkSize(size);
    std::vector<double> out(x.size());
    std::vector<double> window;
    window.reserve(std::size_t(size));
    for (int i = 0; i < int(x.size()); ++i) {
        gather(x, i, size, window);
        window.erase(
            std::remove_if(window.begin(), window.end(), [](double v) { return std::isnan(v); }),
            window.end());
        out[i] = window.empty() ? std::numeric_limits<double>::quiet_NaN()
                                : medianOf(window, EvenMedian::Mean);
    }
    return out;
}

} // namespace hp::core
