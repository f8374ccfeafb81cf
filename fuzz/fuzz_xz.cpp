// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the xz/lzma decompressor must refuse or accept any bytes cleanly, never
// produce more than its output cap, and what it accepts must survive compress + decompress.
#include "core/base/error.h"
#include "core/io/xz.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    constexpr std::uint64_t kCap = std::uint64_t(16) << 20;
    std::string plain;
    try {
        plain = decompressXz({reinterpret_cast<const std::byte*>(data), size}, kCap);
    } catch (const Error&) {
        return 0;
    }
    if (plain.size() > kCap)
        std::abort(); // the cap was not enforced
    const std::string packed = compressXz(plain, 0);
    if (decompressXz(std::as_bytes(std::span(packed)), kCap) != plain)
        std::abort(); // compressor and decompressor disagree
    return 0;
}
