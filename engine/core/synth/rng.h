// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string_view>

namespace hp::core {

/// A small, fast pseudo-random generator (xoshiro256** seeded through SplitMix64) whose
/// streams are fixed by this code alone, unlike std:: distributions, whose outputs differ
/// between standard libraries. Everything the synthetic world draws comes from one of these,
/// so a seed gives the same world on every build.
///
/// Not thread-safe; give each thread (and each independent aspect of the world) its own
/// stream with `fork()`.
class Rng {
public:
    explicit Rng(std::uint64_t seed) noexcept;

    /// An independent stream derived from this one's seed and `tag` (not from its current
    /// position), so adding draws to one aspect never changes another.
    Rng fork(std::string_view tag) const noexcept;
    Rng fork(std::uint64_t tag) const noexcept;

    std::uint64_t next() noexcept;
    /// Uniform in [0, 1) with 53 random bits.
    double uniform() noexcept;
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) noexcept;
    /// Uniform integer in [0, n); 0 when n <= 0.
    int index(int n) noexcept;
    /// Uniform integer in [lo, hi] (inclusive).
    int integer(int lo, int hi) noexcept;
    /// True with probability `p`.
    bool chance(double p) noexcept;
    /// Standard normal (Box-Muller), times `sd` plus `mean`.
    double normal(double mean = 0, double sd = 1) noexcept;
    /// Poisson-distributed count with mean `lambda` (Knuth; meant for small lambda <= 30).
    int poisson(double lambda) noexcept;

    std::uint64_t seed() const noexcept { return m_seed; }

private:
    std::uint64_t m_seed;
    std::uint64_t m_s[4];
};

/// SplitMix64 finaliser: a well-mixed 64-bit hash of `x`.
std::uint64_t mix64(std::uint64_t x) noexcept;

} // namespace hp::core
