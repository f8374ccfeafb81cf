// SPDX-License-Identifier: GPL-3.0-or-later
// Batch exports of a project (issue #11): `handprobe export crops|heatmaps|embeddings|metrics`.
// Each follows the rules of app/cli/exportwriter.h (atomic, resumable, inside --out, one
// summary line). Heatmaps and embeddings run the `infer` and `embed` commands through
// runSubcommand(), so the maps and vectors are exactly theirs. docs/formats.md lists the files.
#include "app/cli/command.h"
#include "app/cli/commands/embeddingfiles.h"
#include "app/cli/commands/shardparts.h"
#include "app/cli/commands/videoselection.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/exportwriter.h"
#include "app/cli/framelist.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/roi/roiregion.h"
#include "core/video/videoreader.h"
#include "db/connection.h"
#include "db/evalrunrepository.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "widgets/heatmaps/colormap.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <functional>
#include <map>
#include <ostream>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

constexpr const char* kExportShardHelp =
    "Export only part K of N (a fixed split by video id; by frame name for heatmaps): N "
    "processes with K = 1..N, into the same --out, cover everything exactly once.";

/// The largest strip or frame image read (a guard against a damaged project).
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(256) << 20;

std::string encodeImage(const cv::Mat& bgr, const std::string& ext, const fs::path& file)
{
    std::vector<std::uint8_t> bytes;
    const std::vector<int> params =
        ext == "jpg" ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95} : std::vector<int>{};
    if (!cv::imencode("." + ext, bgr, bytes, params))
        throw core::FileError(file, "could not encode the " + ext + " image");
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// ---- export crops --------------------------------------------------------------------------

struct CropSource {
    std::string name;  ///< "<video>/<segment>" or "<video>/<segment>_hand" (checked parts)
    fs::path strip;    ///< the strip file
    int length = 0;    ///< crops in the strip
    std::string label; ///< for messages: "P01_01_01_0_0 (hand)"
};

/// Exports one strip: the file itself, or its crops as single images.
void exportStrip(ExportWriter& writer, const CropSource& s, const std::string& format)
{
    if (format == "strips") {
        const std::string ext = core::toLower(s.strip.extension().string());
        if (ext != ".jpg" && ext != ".png")
            throw core::FileError(s.strip, "is not a .jpg or .png strip");
        const std::string relative = s.name + ext;
        const std::string key =
            Fingerprint().add("strip").addFile(s.strip).add(std::int64_t(s.length)).hex();
        if (writer.complete(relative, key)) {
            writer.skip();
            return;
        }
        writer.write(relative, core::readFile(s.strip, kMaxImageBytes), key);
        return;
    }
    std::vector<std::string> names;
    std::vector<std::string> keys;
    bool all = true;
    for (int k = 0; k < s.length; ++k) {
        names.push_back(core::str(s.name, "_", k, ".", format));
        keys.push_back(Fingerprint().add("crop").addFile(s.strip).add(std::int64_t(k)).hex());
        all = all && writer.complete(names.back(), keys.back());
    }
    if (all) {
        writer.skip(s.length);
        return;
    }
    const std::string bytes = core::readFile(s.strip, kMaxImageBytes);
    const cv::Mat strip = cv::imdecode(
        cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())), cv::IMREAD_COLOR);
    if (strip.empty())
        throw core::FileError(s.strip, "not a decodable image");
    if (strip.cols != strip.rows * s.length)
        throw core::FileError(s.strip, core::str("is ", strip.cols, "x", strip.rows, ", not ",
                                                 s.length, " square crops side by side"));
    for (int k = 0; k < s.length; ++k) {
        if (writer.complete(names[std::size_t(k)], keys[std::size_t(k)])) {
            writer.skip();
            continue;
        }
        const cv::Mat crop = strip(cv::Rect(k * strip.rows, 0, strip.rows, strip.rows));
        writer.write(names[std::size_t(k)], encodeImage(crop, format, s.strip),
                     keys[std::size_t(k)]);
    }
}

int runExportCrops(const Args& args, CommandContext& ctx)
{
    const std::string format = args.value("format");
    if (format != "strips" && format != "png" && format != "jpg")
        throw UsageError("--format: expected strips, png or jpg, not '" + format + "'");
    const std::string kind = args.value("kind");
    if (kind != "object" && kind != "hand" && kind != "both")
        throw UsageError("--kind: expected object, hand or both, not '" + kind + "'");
    const core::Shard shard = shardOption(args);
    db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
    const std::vector<db::VideoRecord> videos = selectVideos(project, args.values("video"), shard);
    db::TrackRepository tracks(project.connection());
    const fs::path data = project.dataDir();
    ExportWriter writer(fs::absolute(args.value("out")));
    ctx.feedback.setStage("export crops");
    long long strips = 0;
    for (std::size_t v = 0; v < videos.size(); ++v) {
        const db::VideoRecord& video = videos[v];
        std::string folder;
        try {
            folder = safeComponent(video.code, "video id");
        } catch (const core::Error& e) {
            writer.fail(video.code, e.what());
            continue;
        }
        tracks.forEachObjectTrack(video.id, [&](const db::ObjectTrackRecord& r) {
            for (const db::TrackSegmentRecord& g : r.segments) {
                ctx.feedback.throwIfCanceled();
                std::vector<CropSource> sources;
                try {
                    const std::string base = folder + "/" + safeComponent(g.name, "track segment");
                    if (kind != "hand" && !g.objectStrip.empty())
                        sources.push_back({base, core::resolveInside(data, g.objectStrip),
                                           g.range.count, g.name});
                    if (kind != "object" && !g.handStrip.empty())
                        sources.push_back({base + "_hand", core::resolveInside(data, g.handStrip),
                                           g.range.count, g.name + " (hand)"});
                } catch (const core::Error& e) {
                    writer.fail(g.name, e.what());
                    continue;
                }
                for (const CropSource& s : sources) {
                    try {
                        exportStrip(writer, s, format);
                        ++strips;
                    } catch (const core::CanceledError&) {
                        throw;
                    } catch (const std::exception& e) {
                        writer.fail(s.label, e.what());
                    }
                }
            }
        });
        ctx.feedback.setProgress(double(v + 1), double(videos.size()), "videos");
    }
    ctx.feedback.finishLine();
    return writer.finish(ctx, {{"videos", videos.size()},
                               {"strips", strips},
                               {"format", format},
                               {"kind", kind},
                               {"shard", shard.text()}});
}

const CommandRegistration exportCrops{{
    "export crops",
    "Write the mined track strips, or their single 128x128 crops, as images.",
    [] {
        return CommandLine(
                   "export crops",
                   "Write the crop strips of the project's object-track segments (one image per "
                   "segment, its L crops side by side, as `mine` rendered them) or each crop on "
                   "its own. Files: OUT/<video>/<segment>.<jpg|png> for strips, "
                   "OUT/<video>/<segment>_<k>.<png|jpg> for crop k (0-based); hand strips get "
                   "`_hand` after the segment name. Ids from the project are checked before "
                   "they become names (no '/', no '..'): a video or segment that fails is listed "
                   "and the others go on (exit code 1). Resumable: files already complete from "
                   "the same strip are skipped (OUT/.handprobe-export lists them).")
            .required("project", "FILE", "The project with mined tracks.")
            .required("out", "DIR", "Output folder.")
            .option("format", "FORMAT",
                    "strips (the strip files copied), png or jpg (single crops).", "strips")
            .option("kind", "KIND",
                    "object (the object crops), hand (the crops around the hand) or both.",
                    "object")
            .repeated("video", "ID", "Export only this video; may be repeated.")
            .option("shard", "K/N", kExportShardHelp, "1/1")
            .epilog("Example:\n  handprobe export crops --project kitchen.handprobe --out crops "
                    "--format png --kind both\n");
    },
    runExportCrops,
    true,
}};

// ---- export heatmaps -----------------------------------------------------------------------

struct HeatmapFrame {
    std::string name; ///< EPIC-ROI frame name, built from a checked video id
    std::int64_t index = 0;
};

/// The frames to export per video code: --frames of the --video(s), else every ROI-annotated
/// frame (`roi`) or every ACP frame (`acp`) of the chosen videos; only the shard's names.
std::map<std::string, std::vector<HeatmapFrame>>
heatmapFrames(db::Project& project, const std::vector<db::VideoRecord>& videos, const Args& args,
              const core::Shard& shard, ExportWriter& writer, core::Feedback& feedback)
{
    std::map<std::string, std::vector<HeatmapFrame>> out;
    std::map<std::string, const db::VideoRecord*> byCode;
    for (const db::VideoRecord& v : videos)
        byCode[v.code] = &v;
    std::set<std::string> refused;
    const auto add = [&](const db::VideoRecord& video, std::int64_t index) {
        try {
            safeComponent(video.code, "video id");
        } catch (const core::Error& e) {
            if (refused.insert(video.code).second)
                writer.fail(video.code, e.what());
            return;
        }
        if (index < 0 || index >= video.frameCount)
            throw core::InvalidArgument("--frames",
                                        core::str("frame ", index, " is beyond the ",
                                                  video.frameCount, " frames of ", video.code));
        const std::string name = core::roiFrameName(video.code, index);
        if (shard.contains(name))
            out[video.code].push_back({name, index});
    };
    if (args.has("frames")) {
        if (!args.has("video"))
            throw UsageError("--frames needs --video ID");
        std::vector<std::int64_t> indices;
        try {
            indices = parseFrameList(args.value("frames"));
        } catch (const core::InvalidArgument& e) {
            throw UsageError(e.what());
        }
        for (const db::VideoRecord& v : videos)
            for (const std::int64_t index : indices)
                add(v, index);
        return out;
    }
    const std::string select = args.value("select");
    if (select == "roi") {
        long long elsewhere = 0;
        for (const db::RoiFrameRecord& f : db::RoiRepository(project.connection()).frames()) {
            if (const auto it = byCode.find(f.videoCode); it != byCode.end())
                add(*it->second, f.frameNumber - 1);
            else
                ++elsewhere;
        }
        if (elsewhere && !args.has("video"))
            feedback.message(core::LogLevel::Warning,
                             core::str(elsewhere, " EPIC-ROI frame(s) of videos that are not in "
                                                  "the project left out"));
    } else if (select == "acp") {
        db::TrackRepository tracks(project.connection());
        for (const db::VideoRecord& v : videos)
            for (const core::AcpFrame& f : tracks.acpFrames(v.id))
                add(v, f.frame);
    } else {
        throw UsageError("--select: expected roi or acp, not '" + select + "'");
    }
    return out;
}

struct HeatmapFormats {
    bool png = false, npy = false, overlay = false;
};

HeatmapFormats heatmapFormats(const std::string& text, const std::string& kind)
{
    HeatmapFormats f;
    for (const std::string& part : core::split(text, ',')) {
        const std::string p(core::trim(part));
        if (p == "png")
            f.png = true;
        else if (p == "npy")
            f.npy = true;
        else if (p == "overlay")
            f.overlay = true;
        else
            throw UsageError("--formats: expected png, npy and/or overlay, not '" +
                             core::printable(p) + "'");
    }
    if (kind != "roi" && (f.png || f.overlay))
        throw UsageError("--formats: png and overlay are ROI maps; with --kind " + kind +
                         " only npy (H x W x 33) is written");
    if (!f.png && !f.npy && !f.overlay)
        throw UsageError("--formats: name at least one of png, npy, overlay");
    return f;
}

/// `rgb` blended with the colour-mapped 8-bit map: (1 - a) * frame + a * colour(map), where
/// the colour tables are the GUI's (widgets/heatmaps/colormap.h). Returns BGR for imencode.
cv::Mat overlayImage(const cv::Mat& bgrFrame, const cv::Mat& gray, ui::Colormap map, double opacity)
{
    const std::array<QRgb, 256>& table = ui::colormapTable(map);
    cv::Mat scaled = gray;
    if (gray.size() != bgrFrame.size())
        cv::resize(gray, scaled, bgrFrame.size(), 0, 0, cv::INTER_LINEAR);
    cv::Mat out(bgrFrame.size(), CV_8UC3);
    for (int y = 0; y < out.rows; ++y) {
        const auto* f = bgrFrame.ptr<cv::Vec3b>(y);
        const auto* g = scaled.ptr<std::uint8_t>(y);
        auto* o = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < out.cols; ++x) {
            const QRgb c = table[g[x]];
            const double colour[3] = {double(qBlue(c)), double(qGreen(c)), double(qRed(c))};
            for (int k = 0; k < 3; ++k)
                o[x][k] =
                    cv::saturate_cast<std::uint8_t>((1 - opacity) * f[x][k] + opacity * colour[k]);
        }
    }
    return out;
}

constexpr const char* kWorkPrefix = ".work-";
/// Frames per `infer` call.
constexpr std::size_t kInferChunk = 32;

/// A frame with outputs to write: {relative name, fingerprint} each, the overlay first (it
/// reads the PNG before that is renamed into place).
struct PendingFrame {
    const HeatmapFrame* frame;
    std::vector<std::pair<std::string, std::string>> outputs;
};

struct OverlayStyle {
    ui::Colormap colormap = ui::Colormap::Viridis;
    double opacity = 0.5;
};

/// Puts what infer wrote into `work` for one frame in place (a rename: infer wrote it
/// atomically) and draws its overlay from the frame `frameAt` decodes (BGR).
void placeOutputs(ExportWriter& writer, const fs::path& work, const PendingFrame& p,
                  const std::function<cv::Mat(std::int64_t)>& frameAt, const OverlayStyle& style)
{
    const fs::path png = work / ("final_" + p.frame->name + ".png");
    const fs::path npy = work / ("final_" + p.frame->name + ".npy");
    for (const auto& [relative, key] : p.outputs) {
        if (writer.complete(relative, key)) {
            writer.skip();
        } else if (core::startsWith(relative, "overlay_")) {
            const cv::Mat gray = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
            if (gray.empty())
                throw core::FileError(png, "infer wrote no readable map");
            const cv::Mat overlay =
                overlayImage(frameAt(p.frame->index), gray, style.colormap, style.opacity);
            writer.write(relative, encodeImage(overlay, "png", writer.resolve(relative)), key);
        } else {
            fs::rename(core::endsWith(relative, ".npy") ? npy : png, writer.resolve(relative));
            writer.recordWritten(relative, key);
        }
    }
}

/// "<prefix><host>-": this host's work folders (shards on other hosts may share --out).
std::string hostWorkPrefix()
{
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0)
        host[0] = '\0';
    std::string name(host);
    std::replace_if(
        name.begin(), name.end(), [](char c) { return !std::isalnum(std::uint8_t(c)); }, '_');
    return core::str(kWorkPrefix, name, "-");
}

/// Removes this host's work folders of export processes that no longer run (killed).
void removeStaleWorkFolders(const fs::path& root, const std::string& prefix)
{
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory() || !core::startsWith(name, prefix))
            continue;
        try {
            const auto pid = core::parseInt(name.substr(prefix.size()), "pid");
            if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
                fs::remove_all(e.path(), ec);
        } catch (const core::InvalidArgument&) {
            // not one of ours
        }
    }
}

int runExportHeatmaps(const Args& args, CommandContext& ctx)
{
    const std::string kind = args.value("kind");
    if (kind != "roi" && kind != "grasp" && kind != "affordance")
        throw UsageError("--kind: expected roi, grasp or affordance, not '" + kind + "'");
    const HeatmapFormats formats = heatmapFormats(args.value("formats"), kind);
    const std::optional<ui::Colormap> colormap =
        ui::parseColormap(QString::fromStdString(args.value("colormap")));
    if (!colormap)
        throw UsageError("--colormap: expected viridis, jet or inferno, not '" +
                         args.value("colormap") + "'");
    const double opacity = args.doubleValue("opacity");
    if (!(opacity >= 0 && opacity <= 1))
        throw UsageError("--opacity: expected a value in [0, 1]");
    if (args.has("fast") && kind != "roi")
        throw UsageError("--fast: only --kind roi has a fast path");
    const core::Shard shard = shardOption(args);
    const fs::path checkpoint = fs::absolute(args.value("checkpoint"));
    if (!fs::is_regular_file(checkpoint))
        throw core::FileError(checkpoint, "no such checkpoint");
    const fs::path projectFile = fs::absolute(args.value("project"));
    db::Project project = db::Project::open(projectFile, /*readOnly=*/true);
    const std::vector<db::VideoRecord> videos =
        selectVideos(project, args.values("video"), core::Shard{});
    ExportWriter writer(fs::absolute(args.value("out")));
    const auto frames = heatmapFrames(project, videos, args, shard, writer, ctx.feedback);

    // What is passed on to infer.
    std::vector<std::string> inferOptions;
    for (const char* name : {"scales", "grid", "device", "batch", "threads"})
        if (args.has(name))
            inferOptions.insert(inferOptions.end(), {std::string("--") + name, args.value(name)});
    if (args.has("fast"))
        inferOptions.push_back("--fast");
    if (args.has("no-cache"))
        inferOptions.push_back("--no-cache");
    if (formats.npy && kind == "roi")
        inferOptions.push_back("--npy");
    // What the maps depend on (not where or how fast they are computed).
    Fingerprint base;
    base.add(kind).addFile(checkpoint).add(args.has("fast") ? "fast" : "dense");
    for (const char* name : {"scales", "grid"})
        base.add(args.value(name));
    const std::string overlayStyle = core::str(args.value("colormap"), "@", opacity);
    const OverlayStyle style{*colormap, opacity};

    // infer writes here first (one folder per process: shards may share --out).
    const std::string workPrefix = hostWorkPrefix();
    removeStaleWorkFolders(writer.root(), workPrefix);
    const fs::path work = writer.resolve(core::str(workPrefix, ::getpid()));
    long long frameCount = 0, computed = 0;
    std::size_t done = 0, total = 0;
    for (const auto& [code, list] : frames)
        total += list.size();
    ctx.feedback.setStage("export heatmaps");
    for (const db::VideoRecord& video : videos) {
        const auto it = frames.find(video.code);
        if (it == frames.end())
            continue;
        const fs::path media = project.resolvePath(video.path);
        const std::string mediaKey = Fingerprint().addFile(media).hex();
        std::vector<PendingFrame> pending;
        for (const HeatmapFrame& f : it->second) {
            ++frameCount;
            const std::string key = Fingerprint(base).add(mediaKey).add(f.name).hex();
            PendingFrame p{&f, {}};
            if (formats.overlay)
                p.outputs.emplace_back("overlay_" + f.name + ".png",
                                       Fingerprint().add(key).add(overlayStyle).hex());
            if (formats.png)
                p.outputs.emplace_back("final_" + f.name + ".png", key);
            if (formats.npy)
                p.outputs.emplace_back("final_" + f.name + ".npy", key);
            const bool complete =
                std::all_of(p.outputs.begin(), p.outputs.end(),
                            [&](const auto& o) { return writer.complete(o.first, o.second); });
            if (complete)
                writer.skip(std::int64_t(p.outputs.size()));
            else
                pending.push_back(std::move(p));
        }
        if (pending.empty()) {
            done += it->second.size();
            continue;
        }
        std::unique_ptr<core::VideoReader> reader;
        // Chunks, so a kill loses at most one chunk's journal lines (and the maps are cached).
        for (std::size_t first = 0; first < pending.size(); first += kInferChunk) {
            const std::size_t end = std::min(pending.size(), first + kInferChunk);
            std::string list;
            for (std::size_t k = first; k < end; ++k)
                list += core::str(list.empty() ? "" : ",", pending[k].frame->index);
            std::vector<std::string> argv{"infer",        kind,
                                          "--checkpoint", checkpoint.string(),
                                          "--project",    projectFile.string(),
                                          "--video",      video.code,
                                          "--frames",     list,
                                          "--out",        work.string()};
            argv.insert(argv.end(), inferOptions.begin(), inferOptions.end());
            try {
                runSubcommand(argv, ctx);
            } catch (const core::CanceledError&) {
                throw;
            } catch (const std::exception& e) {
                writer.fail(core::str(video.code, " frames ", list), e.what());
                continue;
            }
            computed += std::int64_t(end - first);
            for (std::size_t k = first; k < end; ++k) {
                ctx.feedback.throwIfCanceled();
                try {
                    placeOutputs(
                        writer, work, pending[k],
                        [&](std::int64_t index) {
                            if (!reader)
                                reader = core::VideoReader::open(media);
                            return reader->frame(index);
                        },
                        style);
                } catch (const core::CanceledError&) {
                    throw;
                } catch (const std::exception& e) {
                    writer.fail(pending[k].frame->name, e.what());
                }
            }
        }
        done += it->second.size();
        ctx.feedback.setProgress(double(done), double(total), "frames");
    }
    std::error_code ec;
    fs::remove_all(work, ec);
    ctx.feedback.finishLine();
    return writer.finish(
        ctx,
        {{"kind", kind}, {"frames", frameCount}, {"computed", computed}, {"shard", shard.text()}});
}

const CommandRegistration exportHeatmaps{{
    "export heatmaps",
    "Write ROI, grasp or affordance maps of project frames: PNG, .npy, overlays.",
    [] {
        return CommandLine(
                   "export heatmaps",
                   "Run `infer <kind>` over many frames of a project and write, per frame: "
                   "OUT/final_<name>.png (the 8-bit ROI map, as the EPIC-ROI evaluator reads "
                   "it), OUT/final_<name>.npy (float32: H x W for roi, H x W x 33 for grasp "
                   "and affordance) and OUT/overlay_<name>.png (the frame blended with the "
                   "colour-mapped ROI map), where <name> is the EPIC-ROI frame name "
                   "<VID>_frame_<1-based number, 10 digits>. Frames: --video with --frames, "
                   "or every frame --select names (ROI-annotated or ACP frames) of all videos "
                   "or of the --video(s). Resumable: frames whose files are complete from the "
                   "same checkpoint and settings are skipped (OUT/.handprobe-export), and "
                   "recomputed maps come from the project's heatmap cache.")
            .required("checkpoint", "CKPT", "ACP checkpoint from `train acp`.")
            .required("project", "FILE", "The project whose frames to run.")
            .required("out", "DIR", "Output folder.")
            .repeated("video", "ID", "Only this video; may be repeated.")
            .option("frames", "LIST", "0-based frame indices of the --video(s): 12,40-60,100:10.")
            .option("select", "roi|acp",
                    "Without --frames: the EPIC-ROI-annotated frames, or the mined ACP frames.",
                    "roi")
            .option("kind", "KIND", "roi, grasp or affordance.", "roi")
            .option("formats", "LIST",
                    "Comma-separated: png, npy, overlay (png and overlay only for roi).", "png,npy")
            .option("colormap", "MAP", "Overlay colours: viridis, jet or inferno.", "viridis")
            .option("opacity", "A", "Overlay weight of the colour-mapped map, 0..1.", "0.5")
            .flag("fast", "The rescale-and-unfold ROI path (inference_ROIfast.py).")
            .option("scales", "S,S,...", "Square sizes in pixels (infer's default).")
            .option("grid", "CxR", "Squares per row and column of each size (infer's default).")
            .option("device", "DEV", "cpu, cuda or cuda:N.", "cpu")
            .option("batch", "N", "Patches per network call (0: by device).", "0")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0")
            .flag("no-cache", "Do not read or write the project's heatmap cache.")
            .option("shard", "K/N", kExportShardHelp, "1/1")
            .epilog("Example:\n  handprobe export heatmaps --checkpoint acp.pth --project "
                    "kitchen.handprobe --out maps --formats png,overlay --colormap jet\n");
    },
    runExportHeatmaps,
    true,
}};

// ---- export embeddings ---------------------------------------------------------------------

int runExportEmbeddings(const Args& args, CommandContext& ctx)
{
    const std::string crops = args.value("crops");
    if (crops != "object" && crops != "hand")
        throw UsageError("--crops: expected object or hand, not '" + crops + "'");
    const core::Shard shard = shardOption(args);
    const fs::path checkpoint = fs::absolute(args.value("checkpoint"));
    const fs::path projectFile = fs::absolute(args.value("project"));
    const fs::path out = fs::absolute(args.value("out"));
    if (out.extension() != ".npy")
        throw UsageError("--out: the embeddings file must end in .npy");
    std::vector<std::string> options{"--crops", crops, "--shard", shard.text()};
    for (const char* name : {"layer", "network", "image-size", "batch", "device", "threads"})
        options.insert(options.end(), {std::string("--") + name, args.value(name)});

    // Up to date: the same checkpoint, options and strip files as the run that wrote it.
    Fingerprint key;
    key.addFile(checkpoint);
    for (const std::string& o : options)
        key.add(o);
    {
        db::Project project = db::Project::open(projectFile, /*readOnly=*/true);
        const fs::path data = project.dataDir();
        for (const db::TrackSegmentRecord& g :
             db::TrackRepository(project.connection()).segments("object")) {
            const std::string& strip = crops == "hand" ? g.handStrip : g.objectStrip;
            key.add(g.name).add(std::int64_t(g.range.count));
            if (!strip.empty())
                key.addFile(core::resolveInside(data, strip));
        }
    }
    ExportWriter writer(out.parent_path());
    const std::string fingerprint = key.hex();
    std::vector<std::string> argv{"embed",     "--checkpoint",       checkpoint.string(),
                                  "--project", projectFile.string(), "--out",
                                  out.string()};
    argv.insert(argv.end(), options.begin(), options.end());
    json result;
    const fs::path part = shardedPath(out, shard); // where `embed --shard` writes
    const std::string npyName = part.filename().string();
    const std::string indexName = indexPath(part).filename().string();
    if (writer.complete(npyName, fingerprint) && writer.complete(indexName, fingerprint)) {
        writer.skip(2);
    } else {
        ctx.feedback.setStage("export embeddings");
        result = runSubcommand(argv, ctx);
        writer.recordWritten(npyName, fingerprint);
        writer.recordWritten(indexName, fingerprint);
    }
    ctx.feedback.finishLine();
    json extra = {{"embeddings", part.string()},
                  {"index", indexPath(part).string()},
                  {"shard", shard.text()}};
    if (!result.is_null())
        for (const char* k : {"rows", "dim", "model"})
            extra[k] = result[k];
    return writer.finish(ctx, extra);
}

const CommandRegistration exportEmbeddings{{
    "export embeddings",
    "Embed every strip crop of a project into X.npy + X.index.csv.",
    [] {
        return CommandLine(
                   "export embeddings",
                   "Write the files of `handprobe embed --project` (OUT.npy: rows x dim "
                   "float32; OUT.index.csv: row, id, track, video, participant, sample) for "
                   "every crop of the project's object strips or hand strips, each file "
                   "atomically. Skipped when both files are complete and up to date: written by "
                   "this command from the same checkpoint file (path, size, time), options and "
                   "strip files (OUT's folder holds the .handprobe-export list).")
            .required("checkpoint", "CKPT",
                      "A `train states` checkpoint, or a torchvision ResNet state dict.")
            .required("project", "FILE", "The project with mined track strips.")
            .required("out", "X.npy",
                      "The embeddings file; X.index.csv is written beside it. With --shard K/N "
                      "(N > 1) the part goes to X.shardKofN.npy (+ .index.csv, + .part.json "
                      "for `merge-shards --kind embed`), as `embed --shard` writes it.")
            .option("crops", "object|hand", "Which strips: the object or the hand crops.", "object")
            .option("layer", "trunk|head", "trunk (512-d ResNet output) or head (§8).", "trunk")
            .option("network", "object|hand", "TSC+OHC: the object or the hand network.", "object")
            .option("image-size", "PX", "Network input size (0: the checkpoint's).", "0")
            .option("batch", "N", "Crops per forward pass.", "64")
            .option("device", "cpu|cuda", "Where to run.", "cpu")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0")
            .option("shard", "K/N", kExportShardHelp, "1/1")
            .epilog("Example:\n  handprobe export embeddings --checkpoint tsc-ohc.pt --project "
                    "kitchen.handprobe --out emb/objects.npy\n");
    },
    runExportEmbeddings,
    true,
}};

// ---- export metrics ------------------------------------------------------------------------

/// One eval_runs row as exported.
struct EvalRun {
    std::int64_t id = 0;
    std::string benchmark, split, createdAt, model, modelPath;
    std::optional<std::int64_t> modelId, jobId;
    json inputs, result;
};

/// Visits every eval_runs row in id order, one at a time. A row whose stored JSON does not
/// parse is exported with the text as a string (and a warning), not dropped.
void forEachEvalRun(db::Connection& c, core::Feedback& feedback,
                    const std::function<void(const EvalRun&)>& visit)
{
    const auto parse = [&](const std::string& text, std::int64_t id, const char* column) {
        json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
        if (j.is_discarded()) {
            feedback.message(core::LogLevel::Warning,
                             core::str("eval run ", id, ": ", column, " is not JSON"));
            return json(text);
        }
        return j;
    };
    db::EvalRunRepository(c).forEach([&](const db::EvalRunRecord& row) {
        EvalRun r;
        r.id = row.id;
        r.benchmark = row.benchmark;
        r.split = row.split;
        r.modelId = row.modelId;
        r.jobId = row.jobId;
        r.inputs = parse(row.inputs, r.id, "inputs");
        r.result = parse(row.result, r.id, "result");
        r.createdAt = row.createdAt;
        r.model = row.modelName;
        r.modelPath = row.modelPath;
        visit(r);
    });
}

/// Where a run's scores came from: the prediction folder, the scores file, or the mode.
std::string evalSource(const EvalRun& r)
{
    for (const char* key : {"pred", "scores", "features", "checkpoint", "mode"})
        if (r.inputs.is_object() && r.inputs.contains(key) && r.inputs[key].is_string() &&
            !r.inputs[key].get<std::string>().empty())
            return r.inputs[key].get<std::string>();
    return r.modelPath;
}

/// The numbers of a result, flattened: {"mAP", 0.41}, {"ap.G01", 0.3}, {"ap.1.0", ...}.
void numericLeaves(const json& value, const std::string& path,
                   std::vector<std::pair<std::string, json>>& out)
{
    if (value.is_number() || (value.is_null() && !path.empty())) {
        out.emplace_back(path, value);
    } else if (value.is_object()) {
        for (const auto& [k, v] : value.items())
            numericLeaves(v, path.empty() ? k : path + "." + k, out);
    } else if (value.is_array() && std::all_of(value.begin(), value.end(), [](const json& v) {
                   return v.is_number() || v.is_object();
               })) {
        for (std::size_t i = 0; i < value.size(); ++i)
            numericLeaves(value[i], path + "." + std::to_string(i), out);
    }
}

json evalRunJson(const EvalRun& r)
{
    json metrics = json::object();
    if (r.result.is_object())
        for (const auto& [k, v] : r.result.items())
            if (v.is_number() || (k == "mAP" && v.is_null()))
                metrics[k] = v;
    const bool perClass = r.result.is_object() && r.result.contains("ap");
    return {{"id", r.id},
            {"kind", r.benchmark},
            {"split", r.split},
            {"source", evalSource(r)},
            {"model", r.modelId ? json{{"id", *r.modelId}, {"name", r.model}, {"path", r.modelPath}}
                                : json(nullptr)},
            {"job_id", r.jobId ? json(*r.jobId) : json(nullptr)},
            {"created_at", r.createdAt},
            {"metrics", metrics},
            {"per_class", perClass ? r.result["ap"] : json(nullptr)},
            {"inputs", r.inputs},
            {"result", r.result}};
}

int runExportMetrics(const Args& args, CommandContext& ctx)
{
    const std::string format = args.value("format");
    if (format != "json" && format != "csv")
        throw UsageError("--format: expected json or csv, not '" + format + "'");
    db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
    const fs::path out = fs::absolute(args.value("out"));
    ExportWriter writer(out.parent_path());
    const std::string name = out.filename().string();
    ctx.feedback.setStage("export metrics");

    // Pass 1 fingerprints the rows (one at a time); pass 2 writes only when they changed.
    Fingerprint key;
    key.add(format);
    long long runs = 0;
    forEachEvalRun(project.connection(), ctx.feedback, [&](const EvalRun& r) {
        key.add(evalRunJson(r).dump());
        ++runs;
    });
    if (writer.complete(name, key.hex())) {
        writer.skip();
    } else {
        core::AtomicFileWriter file(writer.resolve(name));
        if (format == "json")
            file.write("[");
        else
            file.write("id,kind,split,source,created_at,metric,value\n");
        long long n = 0;
        forEachEvalRun(project.connection(), ctx.feedback, [&](const EvalRun& r) {
            ctx.feedback.throwIfCanceled();
            if (format == "json") {
                file.write(n ? ",\n " : "\n ");
                file.write(evalRunJson(r).dump());
            } else {
                std::vector<std::pair<std::string, json>> leaves;
                numericLeaves(r.result, "", leaves);
                const std::string head = core::str(
                    r.id, ",", core::csvQuote(r.benchmark), ",", core::csvQuote(r.split), ",",
                    core::csvQuote(evalSource(r)), ",", core::csvQuote(r.createdAt), ",");
                for (const auto& [metric, value] : leaves)
                    file.write(core::str(head, core::csvQuote(metric), ",",
                                         value.is_null() ? std::string() : value.dump(), "\n"));
            }
            ++n;
            ctx.feedback.setProgress(double(n), double(runs), "runs");
        });
        if (format == "json")
            file.write(n ? "\n]\n" : "]\n");
        file.commit();
        writer.recordWritten(name, key.hex());
    }
    ctx.feedback.finishLine();
    return writer.finish(ctx, {{"file", out.string()}, {"runs", runs}, {"format", format}});
}

const CommandRegistration exportMetrics{{
    "export metrics",
    "Write every stored evaluation run (eval_runs) as JSON or CSV.",
    [] {
        return CommandLine(
                   "export metrics",
                   "Write every evaluation run stored in the project by `eval roi|gao|states "
                   "--project`. JSON: an array with one object per run (id, kind, split, source: "
                   "the prediction folder or scores file, model, job_id, created_at, metrics: "
                   "the result's top-level numbers such as mAP, per_class: the stored per-class "
                   "AP, inputs and the full result). CSV (long format, one number per line): id, "
                   "kind, split, source, created_at, metric (a dotted path into the result, "
                   "e.g. ap.G01 or ap.3.20), value (empty for n/a). Rewritten only when the "
                   "runs changed.")
            .required("project", "FILE", "The project.")
            .required("out", "FILE", "The file to write (atomically).")
            .option("format", "FORMAT", "json or csv.", "json")
            .epilog("Example:\n  handprobe export metrics --project kitchen.handprobe --out "
                    "runs.csv --format csv\n");
    },
    runExportMetrics,
    true,
}};

} // namespace
} // namespace hp::app
