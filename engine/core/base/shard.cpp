// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/shard.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <cstdint>

namespace hp::core {
namespace {

constexpr int kMaxShards = 100000;

/// FNV-1a, then the SplitMix64 finaliser: FNV alone spreads keys that differ only in their
/// last digit ("P01_01", "P01_02") poorly over small moduli.
std::uint64_t keyHash(std::string_view key) noexcept
{
    std::uint64_t h = 1469598103934665603ull;
    for (const char c : key) {
        h ^= std::uint8_t(c);
        h *= 1099511628211ull;
    }
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebull;
    return h ^ (h >> 31);
}

} // namespace

bool Shard::contains(std::string_view key) const noexcept
{
    return count <= 1 || int(keyHash(key) % std::uint64_t(count)) == index - 1;
}

std::string Shard::text() const
{
    return str(index, "/", count);
}

Shard parseShard(std::string_view text)
{
    const std::string name = str("--shard ", text);
    const auto slash = text.find('/');
    if (slash == std::string_view::npos)
        throw InvalidArgument(name, "expected K/N, e.g. 2/8");
    const std::int64_t k = parseInt(text.substr(0, slash), name);
    const std::int64_t n = parseInt(text.substr(slash + 1), name);
    if (n < 1 || n > kMaxShards)
        throw InvalidArgument(name, str("N must be 1 to ", kMaxShards));
    if (k < 1 || k > n)
        throw InvalidArgument(name, "K must be 1 to N");
    return {int(k), int(n)};
}

} // namespace hp::core
