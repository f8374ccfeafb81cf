// SPDX-License-Identifier: GPL-3.0-or-later
// NumPy's aquicksort/aheapsort for float64 (npysort/quicksort, npysort_heapsort), re-derived.
#include "core/eval/numpyargsort.h"

#include <utility>

namespace hp::core {
namespace {

using Index = std::ptrdiff_t;

/// NumPy's float ordering: NaN is larger than everything.
bool less(double a, double b)
{
    return a < b || (b != b && a == a);
}

int mostSignificantBit(Index n)
{
    int bit = 0;
    while (n >>= 1)
        ++bit;
    return bit;
}

/// `tosort[0..n)` sorted by heapsort, as NumPy's aheapsort does it (1-based heap).
void heapArgsort(const double* v, std::size_t* tosort, Index n)
{
    std::size_t* a = tosort - 1;
    for (Index l = n >> 1; l > 0; --l) {
        const std::size_t tmp = a[l];
        Index i = l;
        for (Index j = l << 1; j <= n;) {
            if (j < n && less(v[a[j]], v[a[j + 1]]))
                ++j;
            if (!less(v[tmp], v[a[j]]))
                break;
            a[i] = a[j];
            i = j;
            j += j;
        }
        a[i] = tmp;
    }
    while (n > 1) {
        const std::size_t tmp = a[n];
        a[n] = a[1];
        --n;
        Index i = 1;
        for (Index j = 2; j <= n;) {
            if (j < n && less(v[a[j]], v[a[j + 1]]))
                ++j;
            if (!less(v[tmp], v[a[j]]))
                break;
            a[i] = a[j];
            i = j;
            j += j;
        }
        a[i] = tmp;
    }
}

} // namespace

std::vector<std::size_t> numpyArgsort(std::span<const double> values)
{
    constexpr Index kSmall = 15;
    const Index n = Index(values.size());
    std::vector<std::size_t> order(values.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    if (n < 2)
        return order;
    const double* v = values.data();
    std::size_t* pl = order.data();
    std::size_t* pr = pl + n - 1;
    // Pending partitions (the larger side of each split) with their remaining depth budget.
    std::vector<std::pair<std::pair<std::size_t*, std::size_t*>, int>> stack;
    int depth = mostSignificantBit(n) * 2;
    for (;;) {
        if (depth < 0) {
            heapArgsort(v, pl, pr - pl + 1);
        } else {
            while (pr - pl > kSmall) {
                std::size_t* pm = pl + ((pr - pl) >> 1);
                if (less(v[*pm], v[*pl]))
                    std::swap(*pm, *pl);
                if (less(v[*pr], v[*pm]))
                    std::swap(*pr, *pm);
                if (less(v[*pm], v[*pl]))
                    std::swap(*pm, *pl);
                const double pivot = v[*pm];
                std::size_t* pi = pl;
                std::size_t* pj = pr - 1;
                std::swap(*pm, *pj);
                for (;;) {
                    do
                        ++pi;
                    while (less(v[*pi], pivot));
                    do
                        --pj;
                    while (less(pivot, v[*pj]));
                    if (pi >= pj)
                        break;
                    std::swap(*pi, *pj);
                }
                std::swap(*pi, *(pr - 1));
                if (pi - pl < pr - pi) {
                    stack.push_back({{pi + 1, pr}, --depth});
                    pr = pi - 1;
                } else {
                    stack.push_back({{pl, pi - 1}, --depth});
                    pl = pi + 1;
                }
            }
            for (std::size_t* pi = pl + 1; pi <= pr; ++pi) {
                const std::size_t vi = *pi;
                const double vp = v[vi];
                std::size_t* pj = pi;
                while (pj > pl && less(vp, v[*(pj - 1)])) {
                    *pj = *(pj - 1);
                    --pj;
                }
                *pj = vi;
            }
        }
        if (stack.empty())
            break;
        pl = stack.back().first.first;
        pr = stack.back().first.second;
        depth = stack.back().second;
        stack.pop_back();
    }
    return order;
}

} // namespace hp::core
