// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/sampling.h"

#include <algorithm>

namespace hp::core {

int objectSampleRate(double fps) noexcept
{
    return fps == 50.0 ? 5 : 6;
}

int handSampleRate(double fps) noexcept
{
    // Python's int() truncates toward zero; fps is positive.
    return std::max(1, int(fps / 10));
}

std::vector<int> samplePositions(int count, int rate)
{
    std::vector<int> positions;
    if (count <= 0 || rate < 1)
        return positions;
    positions.reserve(std::size_t((count + rate - 1) / rate));
    for (int k = 0; k < count; k += rate)
        positions.push_back(k);
    return positions;
}

std::vector<SampleRange> splitSegments(int sampleCount, int sampleRate, int maxLength,
                                       int minFrames)
{
    std::vector<SampleRange> segments;
    if (maxLength < 1 || sampleRate < 1)
        return segments;
    const int minLength = minFrames / sampleRate;
    for (int first = 0;; first += maxLength) {
        const int count = std::clamp(sampleCount - first, 0, maxLength);
        if (count < minLength || count == 0)
            break;
        segments.push_back({first, count});
    }
    return segments;
}

} // namespace hp::core
