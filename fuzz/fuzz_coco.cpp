// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer harness: the COCO reader (EPIC-ROI import) must refuse or accept any text cleanly,
// and the lossless writer must reproduce a document it accepted.
#include "core/base/error.h"
#include "core/roi/roicoco.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace hp::core;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::string written;
    try {
        written = writeCoco(readCoco(text, "fuzz.json"));
    } catch (const Error&) {
        return 0;
    }
    if (writeCoco(readCoco(written, "fuzz-again.json")) != written)
        std::abort(); // writer and reader disagree
    return 0;
}
