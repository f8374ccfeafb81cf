// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe proxies`: the scrub proxies of a project's videos, built ahead of time so the
// first drag on a new video already scrubs from the proxy (docs/gui-browser.md "Scrub proxy").
#include "app/cli/command.h"
#include "app/cli/commands/videoselection.h"
#include "app/cli/consolefeedback.h"
#include "app/scrubproxies.h"
#include "core/base/feedback.h"
#include "core/base/shard.h"
#include "db/project.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <ostream>

using nlohmann::json;

namespace hp::app {
namespace {

int runProxies(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::open(args.value("project"));
    const std::vector<db::VideoRecord> videos =
        selectVideos(project, args.values("video"), core::Shard{});
    const auto results = buildScrubProxies(project, videos, args.has("force"), ctx.feedback,
                                           [&](const VideoProxyResult& r) {
                                               ctx.feedback.finishLine();
                                               if (r.failed())
                                                   ctx.err << "failed " << r.line() << "\n";
                                               else if (!ctx.json)
                                                   ctx.out << r.line() << "\n";
                                           });
    ctx.feedback.finishLine();
    const std::string summary = proxySummary(results);
    if (ctx.json) {
        json list = json::array();
        for (const VideoProxyResult& r : results)
            list.push_back(r.toJson());
        ctx.printJson({{"project", project.file().string()},
                       {"proxy_dir", core::scrubProxyDir(project.dataDir()).string()},
                       {"videos", list},
                       {"summary", summary}});
    } else {
        ctx.out << summary << "\n";
    }
    const bool anyFailed = std::any_of(results.begin(), results.end(),
                                       [](const VideoProxyResult& r) { return r.failed(); });
    if (anyFailed)
        ctx.err << summary << "\n";
    return anyFailed ? 1 : 0;
}

const CommandRegistration proxiesCommand{{
    "proxies",
    "Build the scrub proxies of a project's videos ahead of time.",
    [] {
        return CommandLine(
                   "proxies",
                   "Build the scrub proxy (an all-intra JPEG copy at up to 960x540, "
                   "<project>.data/proxies/) of each video that lacks a valid one, so that "
                   "dragging on the browser's timeline shows exact frames from the first drag. "
                   "A valid proxy is left alone (\"up to date\"); a missing, stale (the video "
                   "changed) or damaged one is rebuilt. Costs about 1.5x real time for 1080p "
                   "video and 0.3x for 456x256 on one core, and about 1 MB per second of "
                   "video. A video that fails is reported and the others go on (exit 1 names "
                   "them); Ctrl+C leaves no partial file. The GUI builds a missing proxy "
                   "itself when a video is first shown, slowly at the lowest priority; a build "
                   "running here is waited for there, not repeated.")
            .required("project", "FILE.handprobe", "The project.")
            .repeated("video", "ID", "Only this video (code, e.g. P01_11); may be repeated.")
            .flag("force", "Rebuild the proxies that are up to date too.");
    },
    runProxies,
    true,
}};

} // namespace
} // namespace hp::app
