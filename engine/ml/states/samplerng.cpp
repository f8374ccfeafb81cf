// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/samplerng.h"

namespace hp::ml {

std::uint64_t mixBits(std::uint64_t x) noexcept
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

SampleRng::SampleRng(std::uint64_t a, std::uint64_t b, std::uint64_t c)
    : m_engine(mixBits(mixBits(mixBits(a) ^ b) ^ c))
{
}

std::int64_t SampleRng::index(std::int64_t n)
{
    if (n <= 0)
        return 0;
    // Lemire's multiply-shift with rejection: unbiased for any n.
    const auto range = std::uint64_t(n);
    for (;;) {
        const unsigned __int128 m = (unsigned __int128)next() * range;
        const auto low = std::uint64_t(m);
        if (low >= (-range) % range)
            return std::int64_t(m >> 64);
    }
}

} // namespace hp::ml
