// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/commands/videoselection.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "db/project.h"

#include <algorithm>

namespace hp::app {

std::vector<db::VideoRecord>
selectVideos(db::Project& project, const std::vector<std::string>& codes, const core::Shard& shard)
{
    std::vector<db::VideoRecord> all = db::VideoRepository(project.connection()).list();
    for (const std::string& code : codes)
        if (std::none_of(all.begin(), all.end(), [&](const auto& v) { return v.code == code; }))
            throw core::InvalidArgument("--video", core::str("no video '", core::printable(code),
                                                             "' in ", project.file().string()));
    std::vector<db::VideoRecord> out;
    for (db::VideoRecord& v : all)
        if ((codes.empty() || std::find(codes.begin(), codes.end(), v.code) != codes.end()) &&
            shard.contains(v.code))
            out.push_back(std::move(v));
    return out;
}

} // namespace hp::app
