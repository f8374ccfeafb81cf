// SPDX-License-Identifier: GPL-3.0-or-later
// Small byte-level helpers for the project's own binary files (video indexes, scrub proxies)
// and content fingerprints.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace hp::core {

/// The 64-bit FNV-1a offset basis: the hash of no bytes.
inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ull;

/// 64-bit FNV-1a of `bytes`, continuing from `hash` (so a stream hashed piece by piece gives
/// the hash of its concatenation). Checksums and stable names, not cryptographic.
constexpr std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = kFnv1aOffset) noexcept
{
    for (const char c : bytes) {
        hash ^= std::uint8_t(c);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

/// Appends the bytes of `value` in native byte order (the files that use it are caches, checked
/// and rebuilt when they do not read back, not interchange formats).
template <typename T>
void appendBytes(std::string& out, T value)
{
    static_assert(std::is_trivially_copyable_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

/// The value whose bytes start at `bytes` (no alignment needed).
template <typename T>
T readBytes(const char* bytes)
{
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

} // namespace hp::core
