// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/scrubproxies.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/video/videoreader.h"
#include "db/project.h"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

const char* stateName(core::ScrubProxyState state)
{
    switch (state) {
    case core::ScrubProxyState::UpToDate:
        return "up to date";
    case core::ScrubProxyState::Built:
        return "built";
    case core::ScrubProxyState::BuiltElsewhere:
        return "built elsewhere";
    case core::ScrubProxyState::NotNeeded:
        return "not needed";
    }
    return "?";
}

} // namespace

std::string VideoProxyResult::line() const
{
    if (failed())
        return core::str(code, ": ", error);
    const core::ScrubProxyReport& r = report;
    const std::string size = core::str(r.frames, " frames, ", core::formatBytes(double(r.bytes)));
    switch (r.state) {
    case core::ScrubProxyState::Built:
        return core::str(code, ": built in ", core::formatDuration(r.seconds), ": ", size, " (",
                         r.reason, ")");
    case core::ScrubProxyState::UpToDate:
        return core::str(code, ": up to date (", size, ")");
    case core::ScrubProxyState::BuiltElsewhere:
        return core::str(code, ": up to date, built meanwhile by another builder (", size, ")");
    case core::ScrubProxyState::NotNeeded:
        return core::str(code, ": a frame folder, needs no proxy");
    }
    return code;
}

json VideoProxyResult::toJson() const
{
    json j{{"video", code}, {"proxy", proxy.string()}};
    if (failed()) {
        j["status"] = "failed";
        j["error"] = error;
        return j;
    }
    j["status"] = stateName(report.state);
    j["frames"] = report.frames;
    j["bytes"] = report.bytes;
    j["seconds"] = report.seconds;
    if (!report.reason.empty())
        j["reason"] = report.reason;
    return j;
}

std::vector<VideoProxyResult>
buildScrubProxies(db::Project& project, const std::vector<db::VideoRecord>& videos, bool force,
                  core::Feedback& feedback,
                  const std::function<void(const VideoProxyResult&)>& onVideo)
{
    const fs::path proxyDir = core::scrubProxyDir(project.dataDir());
    core::VideoOpenOptions options;
    options.indexCacheDir = project.dataDir() / "video-index";
    double total = 0;
    for (const db::VideoRecord& v : videos)
        total += double(std::max<std::int64_t>(1, v.frameCount));
    std::vector<VideoProxyResult> results;
    double before = 0;
    for (std::size_t k = 0; k < videos.size(); ++k) {
        feedback.throwIfCanceled();
        const db::VideoRecord& video = videos[k];
        const fs::path path = project.resolvePath(video.path);
        VideoProxyResult result{video.code, core::scrubProxyPath(proxyDir, path), {}, {}};
        const double frames = double(std::max<std::int64_t>(1, video.frameCount));
        // The parent counts the frames of every video; its stage names this one.
        const std::string stage =
            core::str("scrub proxy ", k + 1, "/", videos.size(), " ", video.code);
        feedback.setStage(stage);
        core::SubFeedback videoFeedback(feedback, before / total, (before + frames) / total, stage,
                                        {total, "frames"});
        try {
            options.feedback = &videoFeedback; // the first open of a file scans it: cancellable
            const auto reader = core::VideoReader::open(path, options);
            result.report = core::ensureScrubProxy(*reader, result.proxy, core::ScrubProxyOptions{},
                                                   force, videoFeedback);
        } catch (const core::CanceledError&) {
            throw;
        } catch (const std::exception& e) {
            result.error = e.what();
        }
        before += frames;
        feedback.setProgress(before, total, "frames");
        if (onVideo)
            onVideo(result);
        results.push_back(std::move(result));
    }
    return results;
}

std::string proxySummary(const std::vector<VideoProxyResult>& results)
{
    int built = 0, upToDate = 0, notNeeded = 0;
    std::string failed;
    for (const VideoProxyResult& r : results) {
        if (r.failed())
            failed += (failed.empty() ? "" : ", ") + r.code;
        else if (r.report.state == core::ScrubProxyState::Built)
            ++built;
        else if (r.report.state == core::ScrubProxyState::NotNeeded)
            ++notNeeded;
        else
            ++upToDate;
    }
    std::string out = core::str("scrub proxies: ", built, " built, ", upToDate, " up to date");
    if (notNeeded > 0)
        out += core::str(", ", notNeeded, " frame folders need none");
    if (!failed.empty())
        out += core::str(", failed: ", failed);
    return out;
}

void buildAllScrubProxies(const fs::path& projectFile, core::Feedback& feedback)
{
    db::Project project = db::Project::open(projectFile, true, db::OpenCheck::Quick);
    const std::vector<db::VideoRecord> videos = db::VideoRepository(project.connection()).list();
    const auto results = buildScrubProxies(project, videos, false, feedback);
    for (const VideoProxyResult& r : results)
        if (r.failed())
            throw core::Error(core::str(proxySummary(results), "; first: ", r.line()));
}

} // namespace hp::app
