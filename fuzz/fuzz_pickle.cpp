// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the safe unpickler must refuse or accept any input without a crash, a
// sanitizer report or unbounded memory, and what it accepts must survive writePickle.
#include "core/base/error.h"
#include "core/io/pickle.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    PickleLimits limits;
    limits.maxObjects = std::uint64_t(1) << 20;
    limits.maxBytes = std::uint64_t(64) << 20;
    PyValue value;
    try {
        value = readPickle({reinterpret_cast<const std::byte*>(data), size}, limits);
    } catch (const Error&) {
        return 0;
    }
    const std::string again = writePickle(value);
    const std::string twice = writePickle(readPickle(std::as_bytes(std::span(again)), limits));
    if (again != twice)
        std::abort(); // writer and reader disagree
    return 0;
}
