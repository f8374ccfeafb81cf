// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/framelist.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>

namespace hp::app {

std::vector<std::int64_t> parseFrameList(const std::string& text)
{
    std::vector<std::int64_t> out;
    for (const std::string& part : core::split(text, ',')) {
        const std::string p(core::trim(part));
        std::int64_t step = 1;
        std::string range = p;
        if (const auto colon = p.find(':'); colon != std::string::npos) {
            step = core::parseInt(p.substr(colon + 1), "--frames");
            range = p.substr(0, colon);
        }
        const auto dash = range.find('-', 1);
        const std::int64_t a = core::parseInt(range.substr(0, dash), "--frames");
        const std::int64_t b =
            dash == std::string::npos ? a : core::parseInt(range.substr(dash + 1), "--frames");
        if (a < 0 || b < a || step < 1 || (b - a) / step > 1000000)
            throw core::InvalidArgument("--frames",
                                        core::str("bad range '", core::printable(p), "'"));
        for (std::int64_t i = a; i <= b; i += step)
            out.push_back(i);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

} // namespace hp::app
