// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the HOA protobuf decoder must refuse or accept any bytes cleanly, and
// encoding what it decoded must decode to the same encoding.
#include "core/base/error.h"
#include "core/io/hoa.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    FrameDetections frame;
    try {
        frame = decodeDetections({reinterpret_cast<const std::byte*>(data), size});
    } catch (const Error&) {
        return 0;
    }
    DetectionCheck check;
    checkDetections(frame, 0, check);
    (void)check.summary();
    const std::string encoded = encodeDetections(frame);
    if (encodeDetections(decodeDetections(std::as_bytes(std::span(encoded)))) != encoded)
        std::abort(); // encoder and decoder disagree
    return 0;
}
