// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace hp::core {

/// Decompresses an .xz stream (or concatenated streams, or legacy .lzma data, as Python's
/// `lzma.decompress` accepts) with liblzma. Output beyond `maxOutput` bytes is refused rather
/// than allocated (a guard against decompression bombs). Throws core::Error naming the problem:
/// not xz/lzma data, corrupt data, a truncated stream, too much output. Thread-safe.
std::string decompressXz(std::span<const std::byte> data, std::uint64_t maxOutput = std::uint64_t(1)
                                                                                    << 30);

/// Compresses `data` as one .xz stream (CRC-64 check, like `lzma.compress`) with `preset`
/// 0-9. Throws core::Error when liblzma fails.
std::string compressXz(std::string_view data, int preset = 6);

} // namespace hp::core
