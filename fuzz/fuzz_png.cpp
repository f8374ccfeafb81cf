// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the PNG decoder (EPIC-ROI masks, GAO frames) must refuse or accept any
// bytes cleanly and never allocate what a header merely claims beyond its limit.
#include "core/base/error.h"
#include "core/imaging/pngreader.h"

#include <opencv2/core.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    constexpr std::uint64_t kLimit = std::uint64_t(64) << 20;
    try {
        const cv::Mat image =
            decodePng({reinterpret_cast<const std::byte*>(data), size}, "fuzz.png", kLimit);
        if (image.empty() || image.total() * image.elemSize() > kLimit)
            std::abort(); // accepted an empty image or one over the limit
    } catch (const Error&) {
    }
    return 0;
}
