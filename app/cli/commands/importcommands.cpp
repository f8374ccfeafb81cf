// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe import videos|detections|narrations|epic-states|epic-roi`: data into a project.
// Every import is transactional per unit (a video, a CSV file, an ROI frame) and resumable:
// what is already in is skipped, a rejected unit leaves the project as it was, and the
// summary lists what was added, skipped and rejected, and why. Any rejection exits 1.
// `import videos` and `import detections` stop at the first rejected input unless
// --keep-going is given (the inputs before it stay imported).
#include "app/cli/command.h"
#include "app/cli/commands/importreport.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/scrubproxies.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/imaging/pngreader.h"
#include "core/io/epic.h"
#include "core/io/hoa.h"
#include "core/labels/epicstatesexport.h"
#include "core/labels/pythonjson.h"
#include "core/roi/roiraster.h"
#include "core/video/videoreader.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/labelrepository.h"
#include "db/narrationrepository.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "db/videorepository.h"

#include <nlohmann/json.hpp>

#include <opencv2/core/mat.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <ostream>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

db::Project openProject(const Args& args)
{
    return db::Project::open(args.value("project"));
}

CommandLine withProject(CommandLine line)
{
    return line.required("project", "FILE.handprobe", "The project to import into.");
}

CommandLine withKeepGoing(CommandLine line)
{
    return line.flag("keep-going", "After an input is rejected, import the others (default: stop "
                                   "there; what was imported before it stays).");
}

std::vector<fs::path> sortedEntries(const fs::path& dir)
{
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// ---- videos -------------------------------------------------------------------------------

bool isFrameFolder(const fs::path& dir)
{
    return fs::is_regular_file(dir / "frame_0000000001.jpg") ||
           fs::is_regular_file(dir / "frame_0000000001.png");
}

bool hasVideoExtension(const fs::path& file)
{
    static const std::set<std::string> kExtensions = {".mp4",  ".mkv", ".avi", ".mov",
                                                      ".webm", ".m4v", ".mpg", ".mpeg"};
    return kExtensions.count(core::toLower(file.extension().string())) > 0;
}

/// Video files and frame folders named by the arguments, in order; a path that does not
/// exist is kept as given, to be rejected in its turn.
std::vector<fs::path> collectVideos(const std::vector<std::string>& args)
{
    std::vector<fs::path> out;
    std::function<void(const fs::path&)> walk = [&](const fs::path& dir) {
        for (const fs::path& p : sortedEntries(dir)) {
            if (fs::is_directory(p)) {
                if (isFrameFolder(p))
                    out.push_back(p);
                else
                    walk(p);
            } else if (hasVideoExtension(p)) {
                out.push_back(p);
            }
        }
    };
    for (const std::string& arg : args) {
        const fs::path p = fs::absolute(arg);
        if (!fs::exists(p))
            out.push_back(arg);
        else if (fs::is_directory(p) && !isFrameFolder(p))
            walk(p);
        else
            out.push_back(p);
    }
    return out;
}

/// Participant and video code: from an EPIC name (P01_11), else the parent folder names the
/// participant and the file (or folder) name the video.
core::EpicVideoName videoName(const fs::path& path)
{
    const std::string stem =
        fs::is_directory(path) ? path.filename().string() : path.stem().string();
    if (auto epic = core::parseEpicVideoId(stem))
        return *epic;
    return {path.parent_path().filename().string(), stem};
}

/// The `--scrub-proxies` step: builds the proxies of `imported` (added now or already in the
/// project), printing a line per video (not with --json); a failure is a rejection of its
/// video's input.
void buildImportedProxies(db::Project& project, const std::vector<db::VideoRecord>& imported,
                          const std::vector<std::string>& inputs, ImportReport& report,
                          CommandContext& ctx)
{
    std::size_t k = 0;
    const auto results =
        buildScrubProxies(project, imported, false, ctx.feedback, [&](const VideoProxyResult& r) {
            ctx.feedback.finishLine();
            if (r.failed())
                report.rejected(ctx, inputs[k], "scrub proxy: " + r.error);
            else if (!ctx.json)
                ctx.out << "scrub proxy " << r.line() << "\n";
            ++k;
        });
    for (const VideoProxyResult& r : results)
        if (!r.failed() && r.report.state == core::ScrubProxyState::Built)
            report.count("scrub proxies built", 1);
}

int importVideos(const Args& args, CommandContext& ctx)
{
    db::Project project = openProject(args);
    ImportReport report("videos");
    const std::vector<fs::path> inputs = collectVideos(args.positionals());
    const bool keepGoing = args.has("keep-going");
    db::VideoRepository videos(project.connection());
    core::VideoOpenOptions options;
    options.indexCacheDir = project.dataDir() / "video-index";
    // The videos the inputs name that are in the project now, for --scrub-proxies.
    std::vector<db::VideoRecord> imported;
    std::vector<std::string> importedInputs;
    const auto finish = [&](std::size_t notTried) {
        if (args.has("scrub-proxies"))
            buildImportedProxies(project, imported, importedInputs, report, ctx);
        return report.stopAfter(ctx, notTried);
    };
    ctx.feedback.setStage("import videos");
    for (std::size_t k = 0; k < inputs.size(); ++k) {
        ctx.feedback.throwIfCanceled();
        ctx.feedback.setProgress(double(k), double(inputs.size()), "videos");
        const fs::path& path = inputs[k];
        if (!fs::exists(path)) {
            report.rejected(ctx, path.string(), "no such file or folder");
            if (!keepGoing)
                return finish(inputs.size() - k - 1);
            continue;
        }
        const core::EpicVideoName name = videoName(path);
        if (const auto present = videos.findByCode(name.video)) {
            report.skipped(path.string(),
                           core::str("video ", name.video, " is already in the project"));
            imported.push_back(*present);
            importedInputs.push_back(path.string());
            continue;
        }
        db::VideoRecord record;
        try {
            const auto reader = core::VideoReader::open(path, options);
            const core::VideoInfo& info = reader->info();
            if (info.frameCount <= 0)
                throw core::FileError(path, "has no frames");
            record = {0,
                      name.video,
                      name.participant,
                      project.storePath(path),
                      info.isFrameFolder ? "frames" : "file",
                      info.fps,
                      info.frameCount,
                      info.width,
                      info.height};
        } catch (const core::CanceledError&) {
            throw;
        } catch (const core::Error& e) {
            report.rejected(ctx, path.string(), e.what());
            if (!keepGoing)
                return finish(inputs.size() - k - 1);
            continue;
        }
        db::writeTransaction(project.connection(), [&] { record.id = videos.add(record); });
        report.added(path.string(), {{"video", record.code},
                                     {"participant", record.participant},
                                     {"frames", record.frameCount},
                                     {"fps", record.fps},
                                     {"size", core::str(record.width, "x", record.height)}});
        report.count("frames", record.frameCount);
        imported.push_back(record);
        importedInputs.push_back(path.string());
    }
    return finish(0);
}

// ---- detections ---------------------------------------------------------------------------

/// The pickles to import, sorted, and why each missing one is missing. A folder is
/// <root>/<PID>/<VID>.pkl or one participant's <PID>/<VID>.pkl: there, every video of
/// `pending` (no detections yet) whose participant folder it holds must have its pickle, and a
/// missing one is listed like a missing argument, to be rejected in its turn.
std::vector<fs::path> collectPickles(const std::vector<std::string>& args,
                                     const std::vector<db::VideoRecord>& pending,
                                     std::map<fs::path, std::string>& missing)
{
    std::vector<fs::path> out;
    for (const std::string& arg : args) {
        const fs::path p = fs::absolute(arg);
        if (!fs::exists(p)) {
            out.push_back(arg);
            missing[arg] = "no such file or folder";
        } else if (fs::is_directory(p)) {
            std::set<std::string> found;
            for (const auto& e : fs::recursive_directory_iterator(p))
                if (e.is_regular_file() && e.path().extension() == ".pkl") {
                    out.push_back(e.path());
                    found.insert(e.path().stem().string());
                }
            for (const db::VideoRecord& v : pending) {
                const fs::path folder = p.filename() == v.participant ? p : p / v.participant;
                if (found.count(v.code) || !fs::is_directory(folder))
                    continue;
                const fs::path expected = folder / (v.code + ".pkl");
                out.push_back(expected);
                missing[expected] = core::str("no such file: video ", v.code,
                                              " has no detections and its pickle is missing");
            }
        } else {
            out.push_back(p);
        }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

/// The project's videos that have no detections yet.
std::vector<db::VideoRecord> videosWithoutDetections(db::Project& project)
{
    db::DetectionRepository detections(project.connection());
    std::vector<db::VideoRecord> out;
    for (db::VideoRecord& v : db::VideoRepository(project.connection()).list())
        if (!detections.source(v.id))
            out.push_back(std::move(v));
    return out;
}

/// The rows to store for one HOA pickle; throws core::Error with the reason it is refused.
std::vector<db::DetectionFrameRow> checkedFrames(const fs::path& file, const db::VideoRecord& video,
                                                 std::int64_t tolerance,
                                                 db::DetectionSource& source)
{
    const std::vector<std::string> raw = core::readHoaPickleRaw(file);
    const std::int64_t difference = std::int64_t(raw.size()) - video.frameCount;
    if (std::abs(difference) > tolerance)
        throw core::Error(core::str("has ", raw.size(), " frames of detections but video ",
                                    video.code, " has ", video.frameCount, " frames"));
    std::vector<db::DetectionFrameRow> rows;
    rows.reserve(raw.size());
    core::DetectionCheck check;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        core::FrameDetections frame;
        try {
            frame = core::decodeDetections(std::as_bytes(std::span(raw[i])));
        } catch (const core::Error& e) {
            throw core::Error(core::str("frame ", i + 1, " (index ", i, "): ", e.what()));
        }
        if (!frame.videoId.empty() && frame.videoId != video.code)
            throw core::Error(core::str("frame index ", i, " belongs to video '",
                                        core::printable(frame.videoId), "', not ", video.code));
        if (frame.frameNumber != 0 && frame.frameNumber != std::int32_t(i + 1))
            throw core::Error(core::str("frame index ", i, " says frame_number ", frame.frameNumber,
                                        ", expected ", i + 1));
        core::checkDetections(frame, std::int64_t(i), check);
        source.handCount += std::int64_t(frame.hands.size());
        source.objectCount += std::int64_t(frame.objects.size());
        rows.push_back(
            {std::int64_t(i), int(frame.hands.size()), int(frame.objects.size()), raw[i]});
    }
    if (!check.ok())
        throw core::Error(check.summary());
    source.frameCount = std::int64_t(rows.size());
    return rows;
}

int importDetections(const Args& args, CommandContext& ctx)
{
    if (args.value("format") != "epic-hoa")
        throw UsageError(core::str("--format: unknown format '", args.value("format"),
                                   "' (supported: epic-hoa)"));
    const long long tolerance = args.intValue("frame-tolerance");
    if (tolerance < 0)
        throw UsageError("--frame-tolerance: must be 0 or more");
    db::Project project = openProject(args);
    ImportReport report("detections");
    std::map<fs::path, std::string> missing;
    const std::vector<fs::path> files =
        collectPickles(args.positionals(), videosWithoutDetections(project), missing);
    const bool keepGoing = args.has("keep-going");
    db::VideoRepository videos(project.connection());
    db::DetectionRepository detections(project.connection());
    ctx.feedback.setStage("import detections");
    for (std::size_t k = 0; k < files.size(); ++k) {
        ctx.feedback.throwIfCanceled();
        ctx.feedback.setProgress(double(k), double(files.size()), "videos");
        const fs::path& file = files[k];
        const std::string code = file.stem().string();
        const auto reject = [&](const std::string& reason) {
            report.rejected(ctx, file.string(), reason);
            return !keepGoing;
        };
        if (const auto it = missing.find(file); it != missing.end()) {
            if (reject(it->second))
                return report.stopAfter(ctx, files.size() - k - 1);
            continue;
        }
        const auto video = videos.findByCode(code);
        if (!video) {
            if (reject(core::str("video ", code, " is not in the project (import videos first)")))
                return report.stopAfter(ctx, files.size() - k - 1);
            continue;
        }
        if (detections.source(video->id)) {
            report.skipped(file.string(), core::str("video ", code, " already has detections"));
            continue;
        }
        db::DetectionSource source;
        source.videoId = video->id;
        source.format = "epic-hoa";
        source.path = project.storePath(file);
        std::vector<db::DetectionFrameRow> rows;
        std::string refused;
        try {
            rows = checkedFrames(file, *video, tolerance, source);
        } catch (const core::FileError& e) {
            refused = e.reason();
        } catch (const core::Error& e) {
            refused = e.what();
        }
        if (!refused.empty()) {
            if (reject(refused))
                return report.stopAfter(ctx, files.size() - k - 1);
            continue;
        }
        db::writeTransaction(project.connection(), [&] { detections.addVideo(source, rows); });
        report.added(file.string(), {{"video", code},
                                     {"frames", source.frameCount},
                                     {"hands", source.handCount},
                                     {"objects", source.objectCount}});
        report.count("frames", source.frameCount);
        report.count("hands", source.handCount);
        report.count("objects", source.objectCount);
    }
    return report.finish(ctx);
}

// ---- narrations ---------------------------------------------------------------------------

int importNarrations(const Args& args, CommandContext& ctx)
{
    db::Project project = openProject(args);
    ImportReport report("narrations");
    db::VideoRepository videos(project.connection());
    db::NarrationRepository narrations(project.connection());
    ctx.feedback.setStage("import narrations");
    for (const std::string& arg : args.positionals()) {
        ctx.feedback.throwIfCanceled();
        std::vector<core::EpicNarration> rows;
        try {
            rows = core::readEpicNarrations(arg);
        } catch (const core::Error& e) {
            report.rejected(ctx, arg, e.what());
            continue;
        }
        std::int64_t added = 0, present = 0, otherVideos = 0;
        std::set<std::string> missingVideos;
        db::writeTransaction(project.connection(), [&] {
            added = present = otherVideos = 0;
            missingVideos.clear();
            std::map<std::string, std::optional<db::VideoRecord>> cache;
            for (const core::EpicNarration& n : rows) {
                auto [it, fresh] = cache.try_emplace(n.videoId);
                if (fresh)
                    it->second = videos.findByCode(n.videoId);
                if (!it->second) {
                    ++otherVideos;
                    missingVideos.insert(n.videoId);
                } else if (narrations.exists(n.narrationId)) {
                    ++present;
                } else {
                    narrations.add({0, it->second->id, n.narrationId, n.startFrame, n.stopFrame,
                                    n.narration, n.verb, n.verbClass, n.noun, n.nounClass,
                                    n.allNouns});
                    ++added;
                }
            }
        });
        if (added)
            report.added(arg, {{"narrations", added}});
        if (present)
            report.skipped(arg, core::str(present, " narrations already imported"));
        if (otherVideos)
            report.skipped(arg, core::str(otherVideos, " narrations of ", missingVideos.size(),
                                          " videos not in the project"));
        report.count("narrations", added);
    }
    return report.finish(ctx);
}

// ---- EPIC-STATES --------------------------------------------------------------------------

/// The crop box [l, t, r, b] of an epic-states.json entry; throws core::Error when malformed.
std::array<std::int64_t, 4> cropBox(const nlohmann::ordered_json& entry)
{
    const nlohmann::ordered_json& b = entry.at("bb_epicstates");
    if (!b.is_array() || b.size() != 4)
        throw core::Error("bb_epicstates is not a list of 4 integers");
    std::array<std::int64_t, 4> box{};
    for (std::size_t k = 0; k < 4; ++k) {
        if (!b[k].is_number_integer())
            throw core::Error("bb_epicstates is not a list of 4 integers");
        box[k] = b[k].get<std::int64_t>();
    }
    if (box[0] < 0 || box[1] < 0 || box[0] >= box[2] || box[1] >= box[3])
        throw core::Error(core::str("bb_epicstates [", box[0], ", ", box[1], ", ", box[2], ", ",
                                    box[3], "] is empty, negative or inverted"));
    return box;
}

int importEpicStates(const Args& args, CommandContext& ctx)
{
    db::Project project = openProject(args);
    ImportReport report("epic-states");
    const std::string csvPath = args.positionals().at(0);
    const std::optional<std::string> jsonPath =
        args.positionals().size() > 1 ? std::optional(args.positionals()[1]) : std::nullopt;
    std::vector<core::EpicStatesRow> rows;
    // Ordered, so each entry is stored exactly as the released file writes it.
    nlohmann::ordered_json entries = nlohmann::ordered_json::object();
    try {
        rows = core::readEpicStatesCsv(csvPath);
        if (jsonPath) {
            try {
                entries = nlohmann::ordered_json::parse(core::readFile(*jsonPath));
            } catch (const json::exception& e) {
                throw core::FileError(*jsonPath, core::str("not valid JSON: ", e.what()));
            }
            if (!entries.is_object())
                throw core::FileError(*jsonPath, "expected a JSON object keyed by crop file name");
        }
    } catch (const core::Error& e) {
        report.rejected(ctx, csvPath, e.what());
        return report.finish(ctx);
    }
    // Check every row first, so a bad row leaves the project untouched.
    std::vector<std::string> problems;
    for (const core::EpicStatesRow& r : rows) {
        if (!jsonPath) {
            if (core::parseEpicStatesCropName(r.file).video.empty())
                problems.push_back(core::str(csvPath, ":", r.line, ": cannot tell the video of '",
                                             core::printable(r.file), "'"));
            continue;
        }
        const auto it = entries.find(r.file);
        try {
            if (it == entries.end())
                throw core::Error(
                    core::str("no entry for '", core::printable(r.file), "' in ", *jsonPath));
            cropBox(*it);
            it->at("video_id").get<std::string>();
            it->at("frame").get<std::int64_t>();
        } catch (const std::exception& e) {
            problems.push_back(core::str(csvPath, ":", r.line, ": ", e.what()));
        }
    }
    if (!problems.empty()) {
        std::string reason =
            core::str(problems.size(), " bad rows, nothing imported; first: ", problems.front());
        report.rejected(ctx, csvPath, reason);
        return report.finish(ctx);
    }
    const auto entryOf = [&](const std::string& file) -> std::optional<db::EpicStatesCropEntry> {
        if (!jsonPath)
            return std::nullopt;
        const nlohmann::ordered_json& e = entries.at(file);
        return db::EpicStatesCropEntry{e.at("video_id").get<std::string>(),
                                       e.at("frame").get<std::int64_t>(), cropBox(e),
                                       core::pythonJsonDumps(e)};
    };
    db::LabelRepository repo(project.connection());
    db::EpicStatesImportCounts counts;
    ctx.feedback.setStage("import epic-states");
    db::writeTransaction(project.connection(),
                         [&] { counts = repo.importEpicStates(rows, entryOf, ctx.feedback); });
    const std::int64_t labels = counts.labels, crops = counts.crops, present = counts.present;
    if (labels)
        report.added(csvPath, {{"labels", labels}, {"crops", crops}});
    if (present)
        report.skipped(csvPath, core::str(present, " labels already imported"));
    report.count("labels", labels);
    report.count("crops", crops);
    return report.finish(ctx);
}

// ---- EPIC-ROI -----------------------------------------------------------------------------

struct RoiLayer {
    std::string category; ///< "1".."4", "1234"
    int slack = 0;        ///< 0 or 20
    fs::path file;
};

/// Split of each frame name from annotated_frames.json beside or above the mask folders.
std::map<std::string, std::string> roiSplits(const fs::path& root)
{
    std::map<std::string, std::string> splits;
    for (const fs::path& candidate :
         {root / "annotated_frames.json", root.parent_path() / "annotated_frames.json"}) {
        if (!fs::is_regular_file(candidate))
            continue;
        json j;
        try {
            j = json::parse(core::readFile(candidate));
        } catch (const json::exception& e) {
            throw core::FileError(candidate, core::str("not valid JSON: ", e.what()));
        }
        for (const auto& [key, split] :
             {std::pair{"val_images", "validation"}, std::pair{"test_images", "test"}})
            for (const json& name : j.value(key, json::array()))
                if (name.is_string())
                    splits[fs::path(name.get<std::string>()).stem().string()] = split;
        break;
    }
    return splits;
}

/// Decodes and checks the layers of one frame; returns the frame size.
cv::Size checkRoiLayers(const std::vector<RoiLayer>& layers, std::vector<std::string>& pngs)
{
    cv::Size size;
    for (const RoiLayer& layer : layers) {
        std::string bytes = core::readFile(layer.file, std::uint64_t(256) << 20);
        const cv::Mat mask = core::decodePng(std::as_bytes(std::span(bytes)), layer.file);
        if (mask.type() != CV_8UC1)
            throw core::FileError(layer.file, "not an 8-bit greyscale mask");
        if (size.area() == 0)
            size = mask.size();
        else if (mask.size() != size)
            throw core::FileError(layer.file, core::str("is ", mask.cols, "x", mask.rows,
                                                        ", other layers of the frame are ",
                                                        size.width, "x", size.height));
        for (int y = 0; y < mask.rows; ++y) {
            const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
            for (int x = 0; x < mask.cols; ++x)
                if (row[x] != 0 && row[x] != 64 && row[x] != 128 && row[x] != 255)
                    throw core::FileError(layer.file,
                                          core::str("pixel (", x, ", ", y, ") has value ",
                                                    int(row[x]), "; masks hold 0, 64, 128, 255"));
        }
        pngs.push_back(std::move(bytes));
    }
    return size;
}

int importEpicRoi(const Args& args, CommandContext& ctx)
{
    db::Project project = openProject(args);
    ImportReport report("epic-roi");
    const fs::path root = fs::absolute(args.positionals().at(0));
    std::map<std::string, std::vector<RoiLayer>> frames;
    if (fs::is_directory(root)) {
        for (const char* slack : {"0", "20"})
            for (const char* category : {"1", "2", "3", "4", "1234"}) {
                const fs::path dir = root / core::str("GT", slack, "_cat", category);
                if (!fs::is_directory(dir))
                    continue;
                for (const fs::path& file : sortedEntries(dir))
                    if (file.extension() == ".png")
                        frames[file.stem().string()].push_back(
                            {category, int(core::parseInt(slack, "slack")), file});
            }
    }
    if (frames.empty()) {
        report.rejected(ctx, root.string(),
                        "no GT{0,20}_cat{1,2,3,4,1234}/<frame>.png masks found");
        return report.finish(ctx);
    }
    const auto splits = roiSplits(root);
    db::Connection& c = project.connection();
    db::RoiRepository repo(c);
    ctx.feedback.setStage("import epic-roi");
    std::size_t done = 0;
    for (const auto& [name, layers] : frames) {
        ctx.feedback.throwIfCanceled();
        ctx.feedback.setProgress(double(done++), double(frames.size()), "frames");
        const auto parsed = core::parseRoiFrameName(name);
        if (!parsed) {
            report.rejected(ctx, name, "not an EPIC-ROI frame name (<video>_frame_<number>)");
            continue;
        }
        const auto existing = repo.frameByName(name);
        if (existing && repo.rasterLayerCount(existing->id) >= int(layers.size())) {
            report.skipped(name, "already imported");
            continue;
        }
        std::vector<std::string> pngs;
        cv::Size size;
        try {
            size = checkRoiLayers(layers, pngs);
        } catch (const core::Error& e) {
            report.rejected(ctx, name, e.what());
            continue;
        }
        const auto split = splits.find(name);
        db::writeTransaction(c, [&] {
            db::RoiFrameRecord frame{0,
                                     name,
                                     parsed->video,
                                     parsed->frame,
                                     size.width,
                                     size.height,
                                     {},
                                     split == splits.end() ? std::string() : split->second};
            const std::int64_t frameId = repo.ensureFrame(frame);
            for (std::size_t k = 0; k < layers.size(); ++k)
                repo.addRasterLayer(frameId, {layers[k].category, layers[k].slack}, pngs[k]);
        });
        report.added(
            name, {{"layers", layers.size()}, {"size", core::str(size.width, "x", size.height)}});
        report.count("layers", std::int64_t(layers.size()));
    }
    return report.finish(ctx);
}

// ---- registration -------------------------------------------------------------------------

const CommandRegistration videosCommand{{
    "import videos",
    "Add video files or EPIC frame folders to a project.",
    [] {
        return withKeepGoing(
            withProject(CommandLine("import videos",
                                    "Probe video files and EPIC frame folders "
                                    "(frame_0000000001.jpg ...) and add them to the project. "
                                    "Participant and video come from EPIC names (P01_11), "
                                    "else from the folder and file names."))
                .positionals("DIR|FILE", "Videos, frame folders, or folders searched for them.", 1,
                             -1)
                .flag("scrub-proxies",
                      "Then build the scrub proxies of these videos (as `handprobe proxies` "
                      "does), so the browser scrubs them from the first drag. Costs about "
                      "1.5x real time for 1080p video (0.3x at 456x256) and about 1 MB per "
                      "second of video; without it the GUI builds each proxy slowly in the "
                      "background when the video is first shown."));
    },
    importVideos,
    true,
}};

const CommandRegistration detectionsCommand{{
    "import detections",
    "Import hand-object detections (EPIC-KITCHENS HOA pickles).",
    [] {
        return withKeepGoing(
            withProject(CommandLine("import detections",
                                    "Import per-video HOA detection pickles "
                                    "(<root>/<PID>/<VID>.pkl, a list of protobuf Detections "
                                    "per frame) for videos already in the project. A video's "
                                    "pickle is refused when its frame count disagrees with "
                                    "the video, a message does not decode, or a box is "
                                    "NaN/inf, negative, above 1 or inverted. In a folder, a "
                                    "participant folder that lacks the pickle of one of its "
                                    "videos without detections is a rejected input too."))
                .required("format", "FORMAT", "Input format: epic-hoa.")
                .option("frame-tolerance", "N",
                        "Accept this many frames more or fewer than the video has.", "0")
                .positionals("DIR|FILE", "Detection folders or .pkl files.", 1, -1));
    },
    importDetections,
    true,
}};

const CommandRegistration narrationsCommand{{
    "import narrations",
    "Import EPIC-KITCHENS narrations (action segments) for the project's videos.",
    [] {
        return withProject(CommandLine("import narrations",
                                       "Import the action segments of EPIC_100_*.csv files for "
                                       "the videos in the project (rows of other videos are "
                                       "skipped). A malformed row rejects its whole file."))
            .positionals("CSV", "EPIC_100_train.csv, EPIC_100_validation.csv, ...", 1, -1);
    },
    importNarrations,
    true,
}};

const CommandRegistration statesCommand{{
    "import epic-states",
    "Import EPIC-STATES labels, crop boxes and splits.",
    [] {
        return withProject(CommandLine("import epic-states",
                                       "Import epic-states-annotations.csv (labels, splits, one "
                                       "label row per CSV row, states kept verbatim) and, when "
                                       "given, epic-states.json (crop boxes and source frames)."))
            .positionals("CSV [JSON]", "The annotations CSV and optionally the crops JSON.", 1, 2);
    },
    importEpicStates,
    true,
}};

const CommandRegistration roiCommand{{
    "import epic-roi",
    "Import EPIC-ROI ground-truth masks as raster layers.",
    [] {
        return withProject(CommandLine("import epic-roi",
                                       "Import the masks of DIR/GT{0,20}_cat{1,2,3,4,1234}/<frame>"
                                       ".png (8-bit, values 0/64/128/255) as raster layers per "
                                       "category and slack, with the splits of "
                                       "annotated_frames.json beside or above DIR."))
            .positionals("DIR", "The roi-data folder.", 1, 1);
    },
    importEpicRoi,
    true,
}};

// ---- demo stage 200 -----------------------------------------------------------------------

/// Imports the synthetic world of stage 100 with the same commands a user runs.
void importDemoData(DemoContext& demo)
{
    const fs::path synth = demo.outDir / "synth";
    const std::string project = demo.project.file().string();
    const json videos = runSubcommand(
        {"import", "videos", "--project", project, (synth / "videos").string()}, demo.cli);
    const json detections = runSubcommand({"import", "detections", "--format", "epic-hoa",
                                           "--project", project, (synth / "hand-objects").string()},
                                          demo.cli);
    const json& totals = detections["totals"];
    demo.summary.emplace_back(
        "imported", core::str(videos["added"].size(), " videos, ", totals.value("frames", 0),
                              " frames of detections (", totals.value("hands", 0), " hands, ",
                              totals.value("objects", 0), " objects)"));
    demo.json["import"] = {{"videos", videos["totals"]}, {"detections", totals}};
}

const DemoStageRegistration importStage{{200, "import data", importDemoData}};

} // namespace
} // namespace hp::app
