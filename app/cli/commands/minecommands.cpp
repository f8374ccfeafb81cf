// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe mine` (object tracks, ACP hand tracks and ACP frames from the imported detections,
// with crop strips) and `handprobe export tracks`, plus the demo stage that mines the demo
// project (order 300). The engine is core/tracks (mineVideo); storage is db/trackrepository.
#include "app/cli/command.h"
#include "app/cli/commands/videoselection.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/cli/exportwriter.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/hoa.h"
#include "core/tracks/handmotion.h"
#include "core/tracks/truthmatch.h"
#include "core/tracks/videominer.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <ostream>
#include <set>
#include <thread>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

constexpr int kSettingsVersion = 1;
/// Stored frame indices beyond this many frames past the row count are refused (a damaged or
/// hostile row must not make us allocate a huge frame list).
constexpr std::int64_t kMaxFrameGap = 1 << 20;

// ---------------------------------------------------------------------------------------------
// Mining a project

constexpr const char* kMineShardHelp =
    "Work on part K of N of the videos only (a fixed split by video id): N processes with "
    "K = 1..N cover every video exactly once.";

struct MineRequest {
    std::vector<std::string> videos; ///< codes; empty: every video
    core::Shard shard;               ///< --shard K/N: only this part of those videos
    core::MiningSelection selection;
    core::MiningOptions options;
    int threads = 1; ///< videos mined at once
    /// --keep-going: a failed video is listed and the others are mined; without it mining
    /// stops at the first failure (the videos stored before it are kept).
    bool keepGoing = false;
};

struct VideoFailure {
    std::string video;
    std::string error;
};

struct MineSummary {
    long long videos = 0; ///< videos considered
    long long mined = 0;
    std::vector<std::string> skipped; ///< "P01_01: already mined"
    std::vector<VideoFailure> failed;
    long long notMined = 0; ///< videos left untouched after the first failure (no --keep-going)
    std::vector<std::string> warnings;
    long long detectionFrames = 0; ///< frames mined
    long long objectTracks = 0;
    long long objectEntries = 0;
    long long segments = 0;
    long long handTracks = 0;
    long long acpFrames = 0;
    long long crops = 0;
    long long strips = 0;
    long long clipped = 0;
    long long rejected = 0;
    double miningSeconds = 0; ///< in mineVideo
    double cropSeconds = 0;   ///< in the crop passes
    long long cropFrames = 0; ///< frames decoded for crops
    double seconds = 0;       ///< wall time of the whole run

    double meanLength() const { return objectTracks ? double(objectEntries) / objectTracks : 0; }

    json toJson() const
    {
        json failures = json::array();
        for (const VideoFailure& f : failed)
            failures.push_back({{"video", f.video}, {"error", f.error}});
        return {{"videos", videos},
                {"mined", mined},
                {"skipped", skipped},
                {"failed", failures},
                {"not_mined", notMined},
                {"warnings", warnings},
                {"detection_frames", detectionFrames},
                {"object_tracks", objectTracks},
                {"tracks", objectTracks},
                {"mean_length", meanLength()},
                {"segments", segments},
                {"hand_tracks", handTracks},
                {"acp_frames", acpFrames},
                {"crops", crops},
                {"strips", strips},
                {"boxes_clipped", clipped},
                {"boxes_rejected", rejected},
                {"seconds", seconds},
                {"frames_per_second", seconds > 0 ? double(detectionFrames) / seconds : 0.0},
                {"crops_per_second", cropSeconds > 0 ? double(crops) / cropSeconds : 0.0},
                {"crop_decode_fps", cropSeconds > 0 ? double(cropFrames) / cropSeconds : 0.0}};
    }
};

/// The mining_runs kinds, in the order they are mined.
struct KindInfo {
    const char* name;
    bool core::MiningSelection::*flag;
    bool usesCrops;
};
constexpr KindInfo kKinds[] = {{"objects", &core::MiningSelection::objects, true},
                               {"hands", &core::MiningSelection::hands, true},
                               {"acp-frames", &core::MiningSelection::acpFrames, false}};

std::string settingsFor(const KindInfo& kind, const core::MiningOptions& o)
{
    json s = {{"version", kSettingsVersion},
              {"quirks", o.quirks == core::Quirks::reference() ? "reference" : "fixed"}};
    if (kind.usesCrops)
        s["crops"] = o.crops;
    if (std::string_view(kind.name) == "acp-frames")
        s["contact"] = o.acpContactOnly;
    return s.dump();
}

/// Reports a video's sub-progress as frames of the whole run, so the console shows frames/s
/// and an ETA; forwards messages and cancellation.
class RunFeedback final : public core::Feedback {
public:
    RunFeedback(core::Feedback& parent, double done, double frames, double total)
        : m_parent(parent)
        , m_done(done)
        , m_frames(frames)
        , m_total(total)
    {
    }

protected:
    void onProgress(const core::Progress& p) override
    {
        if (!p.stage.empty())
            m_parent.setStage(p.stage);
        m_parent.setProgress(m_done + m_frames * p.fraction(), m_total, "frames");
    }
    void onMessage(core::LogLevel level, std::string_view text) override
    {
        m_parent.message(level, text);
    }
    bool externalCancel() const override { return m_parent.isCanceled(); }

private:
    core::Feedback& m_parent;
    double m_done;
    double m_frames;
    double m_total;
};

/// The stored detections of a video by HOA index; missing indices become empty frames.
std::vector<core::FrameDetections> loadDetections(db::Connection& c, const db::VideoRecord& video,
                                                  std::vector<std::string>& warnings)
{
    const std::vector<db::DetectionFrameRow> rows = db::DetectionRepository(c).rawFrames(video.id);
    std::int64_t count = 0;
    for (const db::DetectionFrameRow& row : rows)
        count = std::max(count, row.frameIndex + 1);
    if (count > std::int64_t(rows.size()) + kMaxFrameGap)
        throw core::Error(core::str(video.code, ": stored detections claim frame index ", count - 1,
                                    " but hold ", rows.size(), " frames"));
    std::vector<core::FrameDetections> frames(
        static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
    for (const db::DetectionFrameRow& row : rows) {
        if (row.frameIndex < 0)
            throw core::Error(
                core::str(video.code, ": stored detections have frame index ", row.frameIndex));
        try {
            frames[std::size_t(row.frameIndex)] =
                core::decodeDetections(std::as_bytes(std::span(row.data.data(), row.data.size())));
        } catch (const core::Error& e) {
            throw core::Error(core::str(video.code, ": stored detections of frame index ",
                                        row.frameIndex, ": ", e.what()));
        }
    }
    if (std::int64_t(rows.size()) != count)
        warnings.push_back(core::str(video.code, ": ", count - std::int64_t(rows.size()), " of ",
                                     count, " detection frames are missing; mined as empty"));
    return frames;
}

/// A new, unique strip folder name for one run of one video.
std::string newRunFolder()
{
    static int counter = 0;
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
    return core::str("run-", stamp, "-", ::getpid(), "-", ++counter);
}

/// Removes strip folders of `videoDir` that no mining run references: left by a run that
/// crashed before it committed, or replaced. Folders younger than an hour are left alone (a
/// concurrent `mine` may be writing them).
void removeStaleStripFolders(const fs::path& dataDir, const fs::path& videoDir,
                             const std::set<std::string>& referenced)
{
    std::error_code ec;
    if (!fs::is_directory(videoDir, ec))
        return;
    const auto hourAgo = fs::file_time_type::clock::now() - std::chrono::hours(1);
    for (const fs::directory_entry& e : fs::directory_iterator(videoDir, ec)) {
        const std::string relative = fs::relative(e.path(), dataDir).generic_string() + "/";
        if (!e.is_directory() || referenced.count(relative) || e.last_write_time(ec) > hourAgo)
            continue;
        fs::remove_all(e.path(), ec);
    }
}

std::set<std::string> referencedStripDirs(db::Connection& c, std::int64_t videoId)
{
    std::set<std::string> out;
    db::Statement st =
        c.prepare("SELECT strip_dir FROM mining_runs WHERE video_id = ? AND strip_dir IS NOT NULL");
    st.bind(1, videoId);
    while (st.step())
        out.insert(st.columnText(0));
    return out;
}

/// Forwards only cancellation (for workers that must not touch the console from their thread).
class CancelOnlyFeedback final : public core::Feedback {
public:
    explicit CancelOnlyFeedback(const core::Feedback& parent)
        : m_parent(parent)
    {
    }

protected:
    void onMessage(core::LogLevel, std::string_view) override {}
    bool externalCancel() const override { return m_parent.isCanceled(); }

private:
    const core::Feedback& m_parent;
};

struct Planned {
    db::VideoRecord video;
    core::MiningSelection selection;
    std::int64_t frames = 0;
};

/// One video in flight: its strip folder and, once mined, the result or the error.
struct VideoJob {
    const Planned* plan = nullptr;
    std::string stripPrefix; ///< "strips/<video>/<run folder>/"
    fs::path stripDir;
    std::vector<std::string> warnings;
    std::optional<core::VideoMiningResult> result;
    std::string error;
    bool canceled = false;
};

/// Loads and mines one video on the calling thread with its own connection. Never throws:
/// the outcome is stored in the job (its new strip folder is removed on failure).
void mineJob(VideoJob& job, db::Project& project, db::Connection& c, const MineRequest& request,
             core::Feedback& feedback)
{
    const db::VideoRecord& video = job.plan->video;
    try {
        core::VideoMiningInput input;
        input.code = video.code;
        input.fps = video.fps;
        input.width = video.width;
        input.height = video.height;
        input.videoFrames = video.frameCount;
        input.detections = loadDetections(c, video, job.warnings);
        input.videoPath = project.resolvePath(video.path);
        input.videoOptions.indexCacheDir = project.dataDir() / "video-index";
        input.stripDir = job.stripDir;
        job.result =
            core::mineVideo(std::move(input), job.plan->selection, request.options, feedback);
        return;
    } catch (const core::CanceledError&) {
        job.canceled = true;
    } catch (const std::exception& e) {
        job.error = e.what();
    }
    std::error_code ec;
    fs::remove_all(job.stripDir, ec);
}

/// Stores a mined video: its results replace the old ones of each mined kind in one
/// transaction; then the strip folders no run references any more are deleted.
void commitJob(VideoJob& job, db::Project& project, const MineRequest& request,
               MineSummary& summary)
{
    db::Connection& c = project.connection();
    db::TrackRepository tracks(c);
    const Planned& p = *job.plan;
    const core::VideoMiningResult& r = *job.result;
    const json videoSummary = {{"frames", r.minedFrames},
                               {"object_tracks", r.objectTracks.size()},
                               {"hand_tracks", r.handTracks.size()},
                               {"acp_frames", r.acpFrames.size()},
                               {"crops", r.crops.crops},
                               {"boxes_clipped", r.cleanup.clipped},
                               {"boxes_rejected", r.cleanup.rejected},
                               {"seconds", r.seconds}};
    const bool hasStrips = r.crops.strips > 0;
    std::set<std::string> replacedDirs;
    db::writeTransaction(c, [&] {
        replacedDirs.clear();
        for (const KindInfo& kind : kKinds) {
            if (!(p.selection.*kind.flag))
                continue;
            if (const auto old = tracks.run(p.video.id, kind.name); old && !old->stripDir.empty())
                replacedDirs.insert(old->stripDir);
            const db::MiningRunRecord run{p.video.id,
                                          kind.name,
                                          settingsFor(kind, request.options),
                                          videoSummary.dump(),
                                          hasStrips && kind.usesCrops ? job.stripPrefix : "",
                                          ""};
            if (kind.flag == &core::MiningSelection::objects)
                tracks.replaceObjectTracks(p.video.id, r.objectTracks, r.objectSegments,
                                           job.stripPrefix, run);
            else if (kind.flag == &core::MiningSelection::hands)
                tracks.replaceHandTracks(p.video.id, r.handTracks, r.handSegments, job.stripPrefix,
                                         run);
            else
                tracks.replaceAcpFrames(p.video.id, r.acpFrames, run);
        }
    });
    const std::set<std::string> live = referencedStripDirs(c, p.video.id);
    std::error_code ec;
    for (const std::string& old : replacedDirs)
        if (!live.count(old))
            fs::remove_all(core::resolveInside(project.dataDir(), old), ec);
    if (!hasStrips)
        fs::remove_all(job.stripDir, ec);

    ++summary.mined;
    summary.warnings.insert(summary.warnings.end(), job.warnings.begin(), job.warnings.end());
    summary.warnings.insert(summary.warnings.end(), r.warnings.begin(), r.warnings.end());
    summary.detectionFrames += r.minedFrames;
    summary.objectTracks += (long long)r.objectTracks.size();
    for (const core::MinedObjectTrack& t : r.objectTracks) {
        summary.objectEntries += (long long)t.track.entries.size();
        summary.segments += (long long)t.segments.size();
    }
    summary.handTracks += (long long)r.handTracks.size();
    summary.acpFrames += (long long)r.acpFrames.size();
    summary.crops += r.crops.crops;
    summary.strips += r.crops.strips;
    summary.cropFrames += r.crops.framesDecoded;
    summary.cropSeconds += r.crops.seconds;
    summary.clipped += r.cleanup.clipped;
    summary.rejected += r.cleanup.rejected;
    summary.miningSeconds += r.seconds;
}

/// Mines every selected video (resumable: a video already mined with the same settings is
/// skipped unless named with --video or its detections were imported again since). Videos
/// are mined `threads` at a time, each on its own thread and connection, and stored in order
/// by this thread, so memory holds at most `threads` videos. A video that fails is listed (its
/// new strips removed, its stored results untouched); then the others go on with keepGoing,
/// else mining stops there: videos after it in the order are not stored even when a worker
/// had mined them already, so the outcome does not depend on `threads`.
MineSummary runMining(db::Project& project, const MineRequest& request, core::Feedback& feedback)
{
    const auto start = std::chrono::steady_clock::now();
    db::Connection& c = project.connection();
    db::TrackRepository tracks(c);
    db::DetectionRepository detections(c);
    const std::vector<db::VideoRecord> videos =
        selectVideos(project, request.videos, request.shard);
    const bool named = !request.videos.empty();

    MineSummary summary;
    summary.videos = (long long)videos.size();
    std::vector<Planned> plan;
    double totalFrames = 0;
    for (const db::VideoRecord& video : videos) {
        const std::optional<db::DetectionSource> source = detections.source(video.id);
        if (!source) {
            summary.skipped.push_back(video.code + ": no detections imported");
            continue;
        }
        Planned p{video, {false, false, false}, source->frameCount};
        for (const KindInfo& kind : kKinds) {
            if (!(request.selection.*kind.flag))
                continue;
            const std::optional<db::MiningRunRecord> run = tracks.run(video.id, kind.name);
            const bool current = run && run->settings == settingsFor(kind, request.options) &&
                                 source->importedAt <= run->finishedAt;
            p.selection.*kind.flag = named || !current;
        }
        if (!p.selection.objects && !p.selection.hands && !p.selection.acpFrames) {
            summary.skipped.push_back(video.code + ": already mined with these settings");
            continue;
        }
        totalFrames += double(std::max<std::int64_t>(p.frames, 1));
        plan.push_back(std::move(p));
    }

    const fs::path dataDir = project.dataDir();
    const std::size_t threads = std::max(1, request.threads);
    double done = 0;
    bool stopped = false;
    for (std::size_t first = 0; first < plan.size() && !stopped; first += threads) {
        feedback.throwIfCanceled();
        const std::size_t count = std::min(threads, plan.size() - first);
        std::vector<VideoJob> jobs(count);
        for (std::size_t k = 0; k < count; ++k) {
            VideoJob& job = jobs[k];
            job.plan = &plan[first + k];
            job.stripPrefix = core::str("strips/", job.plan->video.code, "/", newRunFolder(), "/");
            job.stripDir = core::resolveInside(dataDir, job.stripPrefix);
            removeStaleStripFolders(dataDir, job.stripDir.parent_path(),
                                    referencedStripDirs(c, job.plan->video.id));
        }
        feedback.setStage(core::str("mine ", jobs.front().plan->video.code,
                                    count > 1 ? core::str(" +", count - 1) : std::string(), " (",
                                    first + count, "/", plan.size(), ")"));
        if (count == 1) {
            const double frames = double(std::max<std::int64_t>(jobs[0].plan->frames, 1));
            RunFeedback sub(feedback, done, frames, totalFrames);
            mineJob(jobs[0], project, c, request, sub);
        } else {
            std::vector<std::thread> workers;
            for (VideoJob& job : jobs)
                workers.emplace_back([&project, &request, &feedback, &job] {
                    CancelOnlyFeedback quiet(feedback);
                    try {
                        db::Connection own = project.connect();
                        mineJob(job, project, own, request, quiet);
                    } catch (const std::exception& e) { // the connection itself failed
                        job.error = e.what();
                    }
                });
            for (std::thread& w : workers)
                w.join();
        }
        for (VideoJob& job : jobs) {
            if (job.canceled)
                throw core::CanceledError();
            if (stopped) { // mined alongside the failed video but after it: not stored
                std::error_code ec;
                fs::remove_all(job.stripDir, ec);
                continue;
            }
            if (job.result) {
                try {
                    commitJob(job, project, request, summary);
                } catch (const std::exception& e) {
                    std::error_code ec;
                    fs::remove_all(job.stripDir, ec);
                    job.error = e.what();
                }
            }
            if (!job.error.empty()) {
                summary.failed.push_back({job.plan->video.code, job.error});
                feedback.message(core::LogLevel::Error,
                                 core::str(job.plan->video.code, ": ", job.error));
                stopped = !request.keepGoing;
            }
            for (const std::string& w : job.warnings)
                feedback.message(core::LogLevel::Warning, w);
            if (job.result)
                for (const std::string& w : job.result->warnings)
                    feedback.message(core::LogLevel::Warning, w);
            done += double(std::max<std::int64_t>(job.plan->frames, 1));
            feedback.setProgress(done, totalFrames, "frames");
        }
    }
    summary.notMined = (long long)plan.size() - summary.mined - (long long)summary.failed.size();
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
}

/// One video per core, at most 8 (more rarely helps: decoding is multi-threaded already).
int defaultThreads()
{
    return int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
}

MineRequest requestFrom(const Args& args)
{
    MineRequest r;
    r.videos = args.values("video");
    r.shard = shardOption(args);
    const std::string kind = args.value("kind");
    if (kind == "objects")
        r.selection = {true, false, false};
    else if (kind == "hands")
        r.selection = {false, true, false};
    else if (kind == "acp-frames")
        r.selection = {false, false, true};
    else if (kind != "all")
        throw UsageError("--kind: must be objects, hands, acp-frames or all, not '" + kind + "'");
    if (args.has("fix-quirks"))
        r.options.quirks = core::Quirks::fixed();
    r.options.crops = !args.has("no-crops");
    const long long threads = args.intValue("threads");
    if (threads < 0 || threads > 64)
        throw UsageError("--threads: must be 0..64, not " + std::to_string(threads));
    r.threads = threads ? int(threads) : defaultThreads();
    r.keepGoing = args.has("keep-going");
    return r;
}

int runMine(const Args& args, CommandContext& ctx)
{
    const MineRequest request = requestFrom(args);
    db::Project project = db::Project::open(args.value("project"));
    const MineSummary s = runMining(project, request, ctx.feedback);
    ctx.feedback.finishLine();
    if (ctx.json) {
        ctx.printJson(s.toJson());
        return s.failed.empty() ? 0 : 1;
    }
    ctx.out << "mined " << s.mined << " of " << s.videos << " videos (" << s.skipped.size()
            << " skipped, " << s.failed.size() << " failed) in " << core::formatDuration(s.seconds)
            << "\n"
            << "  detection frames  " << s.detectionFrames << " ("
            << std::llround(s.seconds > 0 ? double(s.detectionFrames) / s.seconds : 0)
            << " frames/s)\n"
            << "  object tracks     " << s.objectTracks << " (mean length "
            << core::str(std::round(s.meanLength() * 10) / 10) << " entries, " << s.segments
            << " segments)\n"
            << "  hand tracks       " << s.handTracks << "\n"
            << "  ACP frames        " << s.acpFrames << "\n"
            << "  crops             " << s.crops << " in " << s.strips << " strips";
    if (s.cropSeconds > 0)
        ctx.out << " (" << std::llround(double(s.crops) / s.cropSeconds) << " crops/s, "
                << std::llround(double(s.cropFrames) / s.cropSeconds) << " frames/s decoded)";
    ctx.out << "\n";
    if (s.clipped || s.rejected)
        ctx.out << "  boxes             " << s.clipped << " clipped to [0,1], " << s.rejected
                << " rejected\n";
    for (const std::string& w : s.skipped)
        ctx.out << "  skipped " << w << "\n";
    for (const std::string& w : s.warnings)
        ctx.out << "  warning: " << w << "\n";
    for (const VideoFailure& f : s.failed)
        ctx.err << "failed " << f.video << ": " << f.error << "\n";
    if (s.notMined > 0)
        ctx.err << "stopped at the first failure: " << s.notMined
                << " videos not mined (--keep-going mines them)\n";
    return s.failed.empty() ? 0 : 1;
}

const CommandRegistration mine{{
    "mine",
    "Mine object tracks, ACP hand tracks and ACP frames from the imported detections.",
    [] {
        return CommandLine(
                   "mine",
                   "Mine the imported hand-object detections of a project as the reference does "
                   "(docs/tracks.md): object-of-interaction tracks (Hungarian linking, smoothing, "
                   "hands, 128x128 crop strips), ACP hand tracks and ACP per-frame metadata. "
                   "Resumable: videos already mined with the same settings are skipped; a video "
                   "named with --video is mined again, replacing its results atomically. A "
                   "video that fails (say, its file cannot be decoded in the middle, or a strip "
                   "cannot be written) is listed with the reason and keeps its earlier results, "
                   "if any; mining stops there (the videos before it stay mined) unless "
                   "--keep-going is given, which mines the others. The exit code is then 1.")
            .required("project", "FILE", "The project file.")
            .repeated("video", "ID", "Mine only this video (again); may be repeated.")
            .option("kind", "KIND", "objects, hands, acp-frames or all.", "all")
            .flag("fix-quirks",
                  "Correct the reference's bugs (cumulative miss buffer, upper median of even "
                  "windows, hand-list indexing, run end) instead of reproducing them.")
            .flag("no-crops", "Do not render crop strips (no video decoding).")
            .option("threads", "N", "Videos mined at once; 0: one per core (at most 8).", "0")
            .option("shard", "K/N", kMineShardHelp, "1/1")
            .flag("keep-going", "After a video fails, mine the others (default: stop there).")
            .epilog("Example:\n  handprobe mine --project kitchen.handprobe --kind objects --json");
    },
    runMine,
    true,
}};

// ---------------------------------------------------------------------------------------------
// Export

json boxJson(const core::Box& b)
{
    return {b.left, b.top, b.right, b.bottom};
}

json handJson(const core::ObjectTrackSample& s)
{
    const core::HandDetection& h = *s.hand;
    return {{"index", s.handIndex},
            {"box", boxJson(h.box)},
            {"score", h.score},
            {"side", core::handSideName(h.side)},
            {"state", int(h.state)},
            {"state_name", core::handStateName(h.state)},
            {"offset", {h.objectOffset.x, h.objectOffset.y}}};
}

/// One line of `export tracks`: the reference's track representation plus the samples.
json trackJson(const std::string& video, const db::ObjectTrackRecord& r)
{
    const core::MinedObjectTrack& t = r.track;
    json entries = json::array();
    for (const core::TrackEntry& e : t.track.entries)
        entries.push_back({e.frame, e.object});
    std::vector<core::Box> objects;
    std::vector<std::optional<core::Box>> hands;
    for (const core::ObjectTrackSample& s : t.samples) {
        objects.push_back(s.object.box);
        hands.push_back(s.hand ? std::optional(s.hand->box) : std::nullopt);
    }
    const std::vector<int> valid = t.handSamples();
    json samples = json::array();
    for (std::size_t k = 0; k < t.samples.size(); ++k) {
        const core::ObjectTrackSample& s = t.samples[k];
        json motion = nullptr;
        if (s.hand)
            if (const auto pose = core::handPose(objects, hands, valid, int(k), int(k)))
                motion = {(*pose)[0], (*pose)[1], (*pose)[2]};
        samples.push_back({{"entry", s.entry},
                           {"frame_index", s.frame},
                           {"object_index", s.objectIndex},
                           {"object", {{"box", boxJson(s.object.box)}, {"score", s.object.score}}},
                           {"crop_box", boxJson(s.objectCrop)},
                           {"hand", s.hand ? handJson(s) : json(nullptr)},
                           {"hand_crop_box", s.handCrop ? boxJson(*s.handCrop) : json(nullptr)},
                           {"hand_motion", motion}});
    }
    json segments = json::array();
    for (const db::TrackSegmentRecord& g : r.segments)
        segments.push_back(
            {{"index", g.segmentIndex},
             {"name", g.name},
             {"first_sample", g.range.first},
             {"sample_count", g.range.count},
             {"hand_count", g.handCount},
             {"object_strip", g.objectStrip.empty() ? json(nullptr) : json(g.objectStrip)},
             {"hand_strip", g.handStrip.empty() ? json(nullptr) : json(g.handStrip)}});
    return {{"video_id", video},
            {"track_index", t.track.index},
            {"track_id", core::str(video, "_01_", t.track.index)},
            {"entries", entries},
            {"len", t.track.entries.size()},
            {"buffer", t.track.missCount},
            {"bbox", {{"box", boxJson(t.track.last.box)}, {"score", t.track.last.score}}},
            {"mean_score", t.meanScore},
            {"sample_rate", t.sampleRate},
            {"samples", samples},
            {"hand_valid_indices", valid},
            {"segments", segments}};
}

/// What an `export tracks` file is made from: the format, the project and, per video, its
/// id and the 'objects' mining run (settings and finish time), since `mine` replaces a
/// video's tracks and that run together.
std::string tracksFingerprint(db::Project& project, db::TrackRepository& tracks,
                              const std::vector<db::VideoRecord>& videos)
{
    Fingerprint f;
    f.add("export tracks jsonl v1").add(fs::absolute(project.file()).string());
    for (const db::VideoRecord& v : videos) {
        f.add(v.id).add(v.code);
        if (const auto run = tracks.run(v.id, "objects"))
            f.add(run->settings).add(run->finishedAt);
        else
            f.add("not mined");
    }
    return f.hex();
}

int runExportTracks(const Args& args, CommandContext& ctx)
{
    if (args.value("format") != "jsonl")
        throw UsageError("--format: only jsonl is supported, not '" + args.value("format") + "'");
    db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
    db::TrackRepository tracks(project.connection());
    const std::vector<db::VideoRecord> videos =
        selectVideos(project, args.values("video"), shardOption(args));
    const fs::path out = fs::absolute(args.value("out"));
    ExportWriter writer(out.parent_path());
    const std::string name = out.filename().string();
    const std::string fingerprint = tracksFingerprint(project, tracks, videos);
    long long lines = 0;
    if (writer.complete(name, fingerprint)) {
        writer.skip();
        for (const db::VideoRecord& v : videos) {
            db::Statement st = project.connection().prepare(
                "SELECT COUNT(*) FROM tracks WHERE video_id = ? AND kind = 'object'");
            st.bindAll(v.id);
            st.step();
            lines += st.columnInt(0);
        }
    } else {
        core::AtomicFileWriter file(writer.resolve(name));
        ctx.feedback.setStage("export tracks");
        for (std::size_t v = 0; v < videos.size(); ++v) {
            ctx.feedback.throwIfCanceled();
            tracks.forEachObjectTrack(videos[v].id, [&](const db::ObjectTrackRecord& r) {
                file.write(trackJson(videos[v].code, r).dump());
                file.write("\n");
                ++lines;
            });
            ctx.feedback.setProgress(double(v + 1), double(videos.size()), "videos");
        }
        file.commit();
        writer.recordWritten(name, fingerprint);
        ctx.feedback.finishLine();
    }
    if (!ctx.json)
        ctx.out << "export tracks: " << lines << " object tracks of " << videos.size()
                << " videos in " << out.string() << "\n";
    return writer.finish(ctx,
                         {{"out", out.string()}, {"tracks", lines}, {"videos", videos.size()}});
}

const CommandRegistration exportTracks{{
    "export tracks",
    "Write the mined object tracks as JSON lines.",
    [] {
        return CommandLine("export tracks",
                           "Write one JSON object per line per raw (unsplit) object track, in "
                           "completion order per video: video_id, track_index, entries "
                           "([frame_index, object_index] pairs: the 0-based HOA index and the "
                           "object's position in that frame's detections), len, buffer (misses), "
                           "bbox (last detection), samples (raw and smoothed boxes, the hand, "
                           "h^m) and segments (strip names and paths). See docs/tracks.md.")
            .required("project", "FILE", "The project file.")
            .required("out", "FILE",
                      "The JSON-lines file to write (replaced atomically; left alone when "
                      "complete and up to date, see docs/formats.md).")
            .option("format", "FORMAT", "Output format: jsonl.", "jsonl")
            .repeated("video", "ID", "Export only this video; may be repeated.")
            .option("shard", "K/N", kMineShardHelp, "1/1");
    },
    runExportTracks,
    true,
}};

// ---------------------------------------------------------------------------------------------
// Demo stage 300

/// Matches the demo's mined object tracks against the synth ground truth, when the synth
/// stage left it in <demo>/synth/ground_truth/.
std::optional<core::TruthMatching> matchDemoTruth(DemoContext& demo)
{
    const fs::path truthDir = demo.outDir / "synth" / "ground_truth";
    if (!fs::is_directory(truthDir))
        return std::nullopt;
    db::Connection& c = demo.project.connection();
    db::TrackRepository tracks(c);
    core::TruthMatching total;
    for (const db::VideoRecord& video : db::VideoRepository(c).list()) {
        const fs::path file = truthDir / (video.code + ".json");
        if (!fs::exists(file))
            continue;
        std::vector<std::string> ignored;
        const std::vector<core::FrameDetections> frames = loadDetections(c, video, ignored);
        std::vector<core::ObjectTrack> mined;
        tracks.forEachObjectTrack(
            video.id, [&](const db::ObjectTrackRecord& r) { mined.push_back(r.track.track); });
        total += core::matchTracksToTruth(mined, frames, core::readTruthTracks(file));
    }
    return total;
}

const DemoStageRegistration mineStage{{
    300,
    "mine tracks",
    [](DemoContext& demo) {
        MineRequest request;
        request.threads = defaultThreads();
        const MineSummary s = runMining(demo.project, request, demo.feedback);
        if (!s.failed.empty())
            throw core::Error(
                core::str("mining ", s.failed.front().video, " failed: ", s.failed.front().error));
        json j = s.toJson();
        demo.summary.emplace_back("object tracks", core::str(s.objectTracks, " (mean length ",
                                                             std::llround(s.meanLength()),
                                                             " entries, ", s.segments, " strips)"));
        demo.summary.emplace_back("hand tracks",
                                  core::str(s.handTracks, ", ACP frames ", s.acpFrames));
        demo.summary.emplace_back("crops", core::str(s.crops, " in ", s.strips, " strips"));
        if (const auto truth = matchDemoTruth(demo)) {
            demo.summary.emplace_back("tracks vs truth",
                                      core::str("recall ", std::llround(100 * truth->recall()),
                                                " %, precision ",
                                                std::llround(100 * truth->precision()),
                                                " % at IoU 0.5 (", truth->matches.size(), " of ",
                                                truth->truthTracks, " true tracks), length ratio ",
                                                std::round(truth->meanLengthRatio() * 100) / 100));
            j["truth"] = {{"recall", truth->recall()},
                          {"precision", truth->precision()},
                          {"matched", truth->matches.size()},
                          {"true_tracks", truth->truthTracks},
                          {"mean_length_ratio", truth->meanLengthRatio()}};
        }
        demo.json["mine"] = j;
    },
}};

} // namespace
} // namespace hp::app
