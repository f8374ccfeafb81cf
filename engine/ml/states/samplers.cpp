// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/samplers.h"

#include "core/base/error.h"
#include "core/tracks/handmotion.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hp::ml {

Segment drawSegment(int length, int maxLength, SampleRng& rng)
{
    if (length <= maxLength)
        return {0, length};
    return {int(rng.index(length - maxLength)), maxLength};
}

FramePair drawTscPair(int length, SampleRng& rng, int maxLength)
{
    const Segment s = drawSegment(length, maxLength, rng);
    const int w = s.length / 4;
    const int off = int(std::floor(rng.uniform() * (s.length - w + 1)));
    const int d1 = int(std::floor(rng.uniform() * w));
    const int d2 = int(std::floor(rng.uniform() * w));
    const int last = s.start + s.length - 1;
    return {std::min(s.start + off + d1, last), std::min(s.start + off + d2, last)};
}

FramePair drawOhcPair(std::span<const int> handValid, int length, SampleRng& rng)
{
    if (handValid.empty())
        throw core::InvalidArgument("handValid", "a track without hand frames has no OHC pair");
    const int oho = handValid[std::size_t(rng.index(std::int64_t(handValid.size())))];
    const std::vector<int> candidates = core::handCandidates(handValid, oho, length);
    const int ohh = candidates[std::size_t(rng.index(std::int64_t(candidates.size())))];
    return {oho, ohh};
}

FrameTriplet drawTcnTriplet(int length, SampleRng& rng, int maxLength)
{
    const Segment s = drawSegment(length, maxLength, rng);
    const int w = std::max(1, s.length / 4);
    const bool last = rng.chance(0.5);
    const int near = last ? s.length - w : 0;
    const int far = last ? 0 : s.length - w;
    FrameTriplet t;
    t.anchor = s.start + near + int(rng.index(w));
    t.positive = s.start + near + int(rng.index(w));
    t.negative = s.start + far + int(rng.index(w));
    return t;
}

FramePair drawSimClrTcnPair(int length, SampleRng& rng)
{
    const int x1 = int(rng.index(length));
    return {x1, x1 + int(rng.index(length - x1))};
}

std::vector<std::int64_t> shuffledOrder(std::int64_t n, SampleRng& rng)
{
    std::vector<std::int64_t> order(std::size_t(std::max<std::int64_t>(n, 0)));
    std::iota(order.begin(), order.end(), 0);
    for (std::int64_t i = n - 1; i > 0; --i)
        std::swap(order[std::size_t(i)], order[std::size_t(rng.index(i + 1))]);
    return order;
}

std::vector<std::int64_t> weightedSample(std::span<const double> weights, std::int64_t count,
                                         SampleRng& rng)
{
    std::vector<double> cumulative(weights.size());
    double total = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
        if (!(weights[i] >= 0))
            throw core::InvalidArgument("weights", "must be finite and >= 0");
        total += weights[i];
        cumulative[i] = total;
    }
    if (!(total > 0))
        throw core::InvalidArgument("weights", "must not all be 0");
    std::vector<std::int64_t> out(std::size_t(std::max<std::int64_t>(count, 0)));
    for (auto& index : out) {
        const double u = rng.uniform() * total;
        const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
        index = std::min<std::int64_t>(it - cumulative.begin(), std::int64_t(weights.size()) - 1);
    }
    return out;
}

} // namespace hp::ml
