// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the .npy reader must refuse or accept any bytes cleanly (never allocate
// what a header merely claims), and what it accepts must round-trip through encodeNpy.
#include "core/base/error.h"
#include "core/io/npy.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    NdArray array;
    try {
        array = parseNpy({reinterpret_cast<const std::byte*>(data), size}, std::uint64_t(64) << 20);
    } catch (const Error&) {
        return 0;
    }
    const std::string encoded = encodeNpy(array);
    if (!(parseNpy(std::as_bytes(std::span(encoded))) == array))
        std::abort(); // writer and reader disagree
    return 0;
}
