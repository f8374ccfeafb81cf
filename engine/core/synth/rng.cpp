// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/rng.h"

#include "core/base/bytes.h"

#include <cmath>
#include <numbers>

namespace hp::core {

std::uint64_t mix64(std::uint64_t x) noexcept
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

namespace {

std::uint64_t rotl(std::uint64_t x, int k) noexcept
{
    return (x << k) | (x >> (64 - k));
}

} // namespace

Rng::Rng(std::uint64_t seed) noexcept
    : m_seed(seed)
{
    std::uint64_t x = seed;
    for (auto& s : m_s) {
        x = mix64(x);
        s = x;
    }
}

Rng Rng::fork(std::string_view tag) const noexcept
{
    return fork(fnv1a(tag)); // string tags name streams stably
}

Rng Rng::fork(std::uint64_t tag) const noexcept
{
    return Rng(mix64(m_seed ^ mix64(tag + 0x632be59bd9b4e019ULL)));
}

std::uint64_t Rng::next() noexcept
{
    const std::uint64_t result = rotl(m_s[1] * 5, 7) * 9;
    const std::uint64_t t = m_s[1] << 17;
    m_s[2] ^= m_s[0];
    m_s[3] ^= m_s[1];
    m_s[1] ^= m_s[2];
    m_s[0] ^= m_s[3];
    m_s[2] ^= t;
    m_s[3] = rotl(m_s[3], 45);
    return result;
}

double Rng::uniform() noexcept
{
    return double(next() >> 11) * 0x1.0p-53;
}

double Rng::uniform(double lo, double hi) noexcept
{
    return lo + (hi - lo) * uniform();
}

int Rng::index(int n) noexcept
{
    if (n <= 0)
        return 0;
    return int((next() >> 33) % std::uint64_t(n));
}

int Rng::integer(int lo, int hi) noexcept
{
    return lo + index(hi - lo + 1);
}

bool Rng::chance(double p) noexcept
{
    return uniform() < p;
}

double Rng::normal(double mean, double sd) noexcept
{
    // 1 - u keeps the logarithm finite.
    const double u = 1.0 - uniform();
    const double v = uniform();
    return mean + sd * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

int Rng::poisson(double lambda) noexcept
{
    if (!(lambda > 0))
        return 0;
    const double limit = std::exp(-lambda);
    int k = 0;
    double p = uniform();
    while (p > limit && k < 1000) {
        ++k;
        p *= uniform();
    }
    return k;
}

} // namespace hp::core
