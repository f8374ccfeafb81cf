// SPDX-License-Identifier: GPL-3.0-or-later
// Scrub proxies of a project's videos, built ahead of time: `handprobe proxies`, the
// `--scrub-proxies` step of `handprobe import videos` and the GUI's "Build scrub proxies" job
// all run buildScrubProxies(). Outside app/cli, so the GUI does not depend on a command.
#pragma once

#include "core/video/scrubproxy.h"
#include "db/videorepository.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hp::core {
class Feedback;
}
namespace hp::db {
class Project;
}

namespace hp::app {

/// What happened to one video's scrub proxy.
struct VideoProxyResult {
    std::string code;              ///< videos.code ('P01_11')
    std::filesystem::path proxy;   ///< its proxy file
    core::ScrubProxyReport report; ///< valid when error is empty
    std::string error;             ///< one line naming the file and the problem, when it failed

    bool failed() const noexcept { return !error.empty(); }
    /// "P01_11: built in 23.6 s: 900 frames, 61.5 MB (no proxy yet)", "P01_11: up to date
    /// (900 frames, 61.5 MB)", "P01_11: failed: <error>".
    std::string line() const;
    /// {"video", "status" (built, up to date, built elsewhere, not needed, failed), "proxy",
    /// "frames", "bytes", "seconds", "reason" or "error"}.
    nlohmann::json toJson() const;
};

/// Makes the scrub proxy of each of `videos` (records of `project`) valid, in order, into
/// core::scrubProxyDir(project.dataDir()) at the paths the GUI players use: a valid proxy is
/// left alone (unless `force`), a missing, stale or damaged one is built (core::
/// ensureScrubProxy: atomically, never twice at once with another builder). A video that
/// cannot be opened or built is reported in its result and the others go on. Progress on
/// `feedback` in frames over all the videos, the stage naming the video and its percentage;
/// cancel stops within a frame (CanceledError; no partial file). `onVideo` (may be empty) gets
/// each result as it is known. Uses the project's connection from the calling thread only.
std::vector<VideoProxyResult>
buildScrubProxies(db::Project& project, const std::vector<db::VideoRecord>& videos, bool force,
                  core::Feedback& feedback,
                  const std::function<void(const VideoProxyResult&)>& onVideo = {});

/// "scrub proxies: 2 built, 1 up to date, 1 failed (P01_03)".
std::string proxySummary(const std::vector<VideoProxyResult>& results);

/// buildScrubProxies for every video of the project file `projectFile`, opened read-only with
/// the quick check on the calling thread (its own connection: any thread, for the GUI's job).
/// Throws core::Error with proxySummary() and the first failure when a video failed.
void buildAllScrubProxies(const std::filesystem::path& projectFile, core::Feedback& feedback);

} // namespace hp::app
