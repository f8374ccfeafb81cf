// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <random>

namespace hp::ml {

/// The random stream of one training sample. Streams are keyed by (seed, epoch, position), not
/// drawn from a shared generator, so the samples of an epoch do not depend on how many loader
/// threads build them or in which order, and `--resume` reproduces them exactly.
/// Not thread-safe; one per sample.
class SampleRng {
public:
    /// A stream for the key (a, b, c): SplitMix64-mixed so that nearby keys are independent.
    explicit SampleRng(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0);

    std::uint64_t next() { return m_engine(); }
    /// Uniform in [0, 1) (53 random bits).
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [0, n); 0 when n <= 0.
    std::int64_t index(std::int64_t n);
    /// True with probability p.
    bool chance(double p) { return uniform() < p; }

private:
    std::mt19937_64 m_engine;
};

/// SplitMix64 finaliser, a well-mixed hash of x.
std::uint64_t mixBits(std::uint64_t x) noexcept;

} // namespace hp::ml
