// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe export states|roi` and `handprobe import coco`: annotations out in the exact
// formats of the released EPIC-STATES and EPIC-ROI files (and COCO), and COCO back in.
// docs/annotation.md describes the formats and what each step leaves out.
#include "app/cli/command.h"
#include "app/cli/commands/importreport.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/exportwriter.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/labels/epicstatesexport.h"
#include "core/roi/greypng.h"
#include "core/roi/roicoco.h"
#include "core/roi/roiraster.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/project.h"
#include "db/roirepository.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <ostream>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---- export states ------------------------------------------------------------------------

int exportStates(const Args& args, CommandContext& ctx)
{
    const std::string format = args.value("format");
    if (format != "epic-states-csv" && format != "epic-states-json")
        throw UsageError("--format: expected epic-states-csv or epic-states-json, got '" + format +
                         "'");
    std::string split = args.value("split");
    if (split == "val")
        split = "validation";
    if (!split.empty() && split != "train" && split != "validation" && split != "test")
        throw UsageError("--split: expected train, val or test, got '" + split + "'");
    const auto start = std::chrono::steady_clock::now();
    db::Project project = db::Project::open(args.value("project"), true);
    const fs::path out = fs::absolute(args.value("out"));
    ExportWriter writer(out.parent_path());
    // Streamed row by row from the label cursor. The fingerprint is the file's bytes, so a
    // rerun with the same labels leaves the file (and its modification time) alone.
    ExportStream file = writer.stream(out.filename().string(), Fingerprint().add(format));
    db::EpicStatesExportSink sink;
    bool first = true;
    if (format == "epic-states-csv") {
        file.write(core::kEpicStatesCsvHeader);
        sink.row = [&](const core::EpicStatesCsvRow& row) {
            file.write(core::epicStatesCsvLine(row));
        };
    } else {
        file.write("{");
        sink.entry = [&](const std::string& crop, const std::string& entry) {
            file.write(core::epicStatesJsonMember(crop, entry, first));
            first = false;
        };
    }
    ctx.feedback.setStage("export states");
    const db::EpicStatesExportCounts e =
        db::LabelRepository(project.connection())
            .exportEpicStates(sink, args.has("include-rejected"), split);
    if (format == "epic-states-json")
        file.write("}");
    file.commit();
    if (!ctx.json) {
        ctx.out << "export states: " << e.rows << " labels of " << e.crops << " crops "
                << (writer.exported() ? "to " : "already in ") << out.string() << " (" << format
                << ", " << core::formatDuration(secondsSince(start)) << ")\n";
        if (e.empty + e.ambiguous + e.rejected + e.otherSplits)
            ctx.out << "  left out: " << e.empty << " cleared, " << e.ambiguous << " ambiguous, "
                    << e.rejected << " rejected, " << e.otherSplits << " of other splits\n";
        if (e.withoutEntry && format == "epic-states-json")
            ctx.out << "  " << e.withoutEntry
                    << " crops had no epic-states.json entry; written from the crop's own data\n";
    }
    return writer.finish(ctx, {{"export", format},
                               {"out", out.string()},
                               {"labels", e.rows},
                               {"crops", e.crops},
                               {"left_out",
                                {{"empty", e.empty},
                                 {"ambiguous", e.ambiguous},
                                 {"rejected", e.rejected},
                                 {"other_splits", e.otherSplits}}},
                               {"crops_without_entry", e.withoutEntry}});
}

// ---- export roi ---------------------------------------------------------------------------

/// The frames to export: all with annotations, or those named by --frame.
std::vector<db::RoiFrameRecord> selectedFrames(db::RoiRepository& repo, const Args& args,
                                               std::string_view split)
{
    const auto counts = repo.annotationCounts();
    std::vector<db::RoiFrameRecord> out;
    const std::vector<std::string> named = args.values("frame");
    for (const db::RoiFrameRecord& f : repo.frames()) {
        const auto c = counts.find(f.id);
        const bool annotated = c != counts.end() && (c->second.first || c->second.second);
        if (!named.empty()) {
            if (std::find(named.begin(), named.end(), f.name) != named.end())
                out.push_back(f);
        } else if (annotated && (split.empty() || f.split == split)) {
            out.push_back(f);
        }
    }
    for (const std::string& n : named)
        if (std::none_of(out.begin(), out.end(), [&](const auto& f) { return f.name == n; }))
            throw UsageError("--frame: no ROI frame '" + n + "' in the project");
    return out;
}

/// annotated_frames.json beside the mask folders, in the released layout.
std::string annotatedFramesJson(const std::vector<db::RoiFrameRecord>& frames)
{
    json val = json::array(), test = json::array();
    std::set<std::string> valVideos, testVideos;
    for (const db::RoiFrameRecord& f : frames) {
        if (f.split == "validation") {
            val.push_back(f.name + ".png");
            valVideos.insert(f.videoCode);
        } else if (f.split == "test") {
            test.push_back(f.name + ".png");
            testVideos.insert(f.videoCode);
        }
    }
    std::set<std::string> all = valVideos;
    all.insert(testVideos.begin(), testVideos.end());
    json categories = json::object();
    for (const char* c : {"1234", "1", "2", "3", "4"})
        categories[c] =
            c == std::string("1234") ? "Overall" : std::string(core::roiCategoryName(c[0] - '0'));
    return json{{"val_images", val},       {"test_images", test},       {"categories", categories},
                {"val_videos", valVideos}, {"test_videos", testVideos}, {"videos", all}}
               .dump(4) +
           "\n";
}

/// What a frame's ten GT masks are made from: its name, size and composed raster (regions
/// painted over the imported layers), so an edited region rewrites that frame's masks only.
std::string maskFingerprint(const db::RoiFrameRecord& frame, const cv::Mat& raster)
{
    const cv::Mat bytes = raster.isContinuous() ? raster : raster.clone();
    return Fingerprint()
        .add("epic-roi gt-png v1")
        .add(frame.name)
        .add(std::int64_t(bytes.rows))
        .add(std::int64_t(bytes.cols))
        .add(std::int64_t(bytes.type()))
        .add(std::string_view(reinterpret_cast<const char*>(bytes.data),
                              bytes.total() * bytes.elemSize()))
        .hex();
}

/// The gt-png export: one frame's raster and masks in memory at a time; a frame whose name
/// is not a usable file name is counted as failed. Returns the frames written or skipped.
std::vector<db::RoiFrameRecord> exportMasks(db::RoiRepository& repo,
                                            const std::vector<db::RoiFrameRecord>& frames,
                                            ExportWriter& writer, core::Feedback& feedback)
{
    for (const core::GtLayerId& id : core::gtLayerIds())
        fs::create_directories(writer.resolve(id.folder()));
    std::vector<db::RoiFrameRecord> done;
    for (std::size_t k = 0; k < frames.size(); ++k) {
        feedback.throwIfCanceled();
        feedback.setProgress(double(k), double(frames.size()), "frames");
        const db::RoiFrameRecord& f = frames[k];
        cv::Mat raster;
        try {
            safeComponent(f.name, "ROI frame name");
            raster = repo.composedRaster(f);
        } catch (const core::CanceledError&) {
            throw;
        } catch (const core::Error& e) {
            writer.fail(f.name, e.what());
            continue;
        }
        const std::string fingerprint = maskFingerprint(f, raster);
        for (const core::GtLayerId& id : core::gtLayerIds()) {
            const std::string file = id.folder() + "/" + f.name + ".png";
            if (writer.complete(file, fingerprint))
                writer.skip();
            else
                writer.write(file, core::encodeGreyPng(core::gtLayer(raster, id)), fingerprint);
        }
        done.push_back(f);
    }
    return done;
}

int exportRoi(const Args& args, CommandContext& ctx)
{
    const std::string format = args.value("format");
    if (format != "gt-png" && format != "coco")
        throw UsageError("--format: expected gt-png or coco, got '" + format + "'");
    std::string split = args.value("split");
    if (split == "val")
        split = "validation";
    const auto start = std::chrono::steady_clock::now();
    db::Project project = db::Project::open(args.value("project"), true);
    db::RoiRepository repo(project.connection());
    const std::vector<db::RoiFrameRecord> frames = selectedFrames(repo, args, split);
    const fs::path out = fs::absolute(args.value("out"));
    ExportWriter writer(format == "gt-png" ? out : out.parent_path());
    ctx.feedback.setStage("export roi");
    std::int64_t files = 0, regions = 0, unsplit = 0;
    if (format == "gt-png") {
        const std::vector<db::RoiFrameRecord> done =
            exportMasks(repo, frames, writer, ctx.feedback);
        for (const db::RoiFrameRecord& f : done) {
            regions += std::int64_t(repo.regions(f.id).size());
            unsplit += f.split.empty();
        }
        files = std::int64_t(done.size() * core::gtLayerIds().size());
        const std::string index = annotatedFramesJson(done);
        writer.update("annotated_frames.json", index, Fingerprint().add(index).hex());
    } else {
        // Streamed frame by frame: one frame's regions and raster are in memory at a time.
        ExportStream file = writer.stream(out.filename().string(), Fingerprint().add("coco"));
        core::CocoWriter coco([&](std::string_view piece) { file.write(piece); });
        std::vector<core::CocoImage> images;
        images.reserve(frames.size());
        for (const db::RoiFrameRecord& f : frames) {
            ctx.feedback.throwIfCanceled();
            ctx.feedback.setProgress(double(images.size()), double(frames.size()), "frames");
            images.push_back({f.id, f.name + ".png", f.width, f.height, f.split});
            for (const db::RoiRegionRecord& r : repo.regions(f.id)) {
                coco.addRegion(images.back(), {f.id, r.uid, r.region});
                ++regions;
            }
            if (const cv::Mat raster = repo.importedRaster(f.id); !raster.empty())
                coco.addRaster(images.back(), raster);
        }
        coco.finish(images);
        file.commit();
        files = 1;
    }
    ctx.feedback.finishLine();
    if (!ctx.json) {
        ctx.out << "export roi: " << frames.size() << " frames, " << regions << " drawn regions, "
                << files << " files in " << out.string() << " (" << format << ", "
                << core::formatDuration(secondsSince(start)) << ")\n";
        if (unsplit)
            ctx.out << "  " << unsplit
                    << " frames have no split and are not listed in annotated_frames.json\n";
    }
    return writer.finish(ctx, {{"export", format},
                               {"out", out.string()},
                               {"frames", frames.size()},
                               {"regions", regions},
                               {"files", files},
                               {"frames_without_split", unsplit}});
}

// ---- import coco --------------------------------------------------------------------------

int importCoco(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::open(args.value("project"));
    ImportReport report("coco");
    const std::string file = args.positionals().at(0);
    core::CocoDocument doc;
    try {
        doc = core::readCoco(core::readFile(file, std::uint64_t(2) << 30), file);
    } catch (const core::Error& e) {
        report.rejected(ctx, file, e.what());
        return report.finish(ctx);
    }
    db::Connection& c = project.connection();
    db::RoiRepository repo(c);
    ctx.feedback.setStage("import coco");
    for (std::size_t k = 0; k < doc.images.size(); ++k) {
        ctx.feedback.throwIfCanceled();
        ctx.feedback.setProgress(double(k), double(doc.images.size()), "images");
        const core::CocoImage& im = doc.images[k];
        const std::string name = fs::path(im.fileName).stem().string();
        const auto existing = repo.frameByName(name);
        if (existing && (existing->width != im.width || existing->height != im.height)) {
            report.rejected(ctx, name,
                            core::str("is ", im.width, "x", im.height, " in the file but ",
                                      existing->width, "x", existing->height, " in the project"));
            continue;
        }
        std::int64_t added = 0, same = 0, conflicts = 0;
        bool rasterAdded = false;
        std::string firstConflict;
        db::writeTransaction(c, [&] {
            added = same = conflicts = 0;
            rasterAdded = false;
            const auto parsed = core::parseRoiFrameName(name);
            db::RoiFrameRecord frame{0,
                                     name,
                                     parsed ? parsed->video : std::string(),
                                     parsed ? parsed->frame : 0,
                                     im.width,
                                     im.height,
                                     {},
                                     im.split};
            const std::int64_t frameId = repo.ensureFrame(frame);
            for (const core::CocoRegion& r : doc.regions) {
                if (r.imageId != im.id)
                    continue;
                if (!r.uid.empty()) {
                    if (const auto mine = repo.regionByUid(r.uid)) {
                        if (mine->frameId == frameId && mine->region == r.region) {
                            ++same;
                        } else if (conflicts++ == 0) {
                            firstConflict = r.uid;
                        }
                        continue;
                    }
                }
                db::RoiRegionRecord record{0, frameId, r.uid, r.region};
                repo.insertRegion(record);
                ++added;
            }
            for (const core::CocoRaster& r : doc.rasters)
                if (r.imageId == im.id && repo.rasterLayerCount(frameId) == 0) {
                    repo.setRaster(frameId, r.raster);
                    rasterAdded = true;
                }
        });
        if (added || rasterAdded)
            report.added(name, {{"regions", added}, {"raster", rasterAdded}});
        if (same)
            report.skipped(name, core::str(same, " regions already in the project"));
        if (conflicts)
            report.rejected(ctx, name,
                            core::str(conflicts,
                                      " regions differ from the project's regions "
                                      "with the same uid (first ",
                                      firstConflict,
                                      "); they were not imported (use `handprobe merge` to "
                                      "combine edited copies)"));
        report.count("regions", added);
    }
    return report.finish(ctx);
}

// ---- registration -------------------------------------------------------------------------

const CommandRegistration exportStatesCommand{{
    "export states",
    "Export EPIC-STATES labels (epic-states-annotations.csv or epic-states.json).",
    [] {
        return CommandLine("export states",
                           "Write the project's state labels in the exact form of the released "
                           "EPIC-STATES files: epic-states-annotations.csv (index, object, state, "
                           "file, split, pid; one row per label) or epic-states.json (the crop "
                           "boxes, keyed by crop file, as Python's json.dumps writes them). "
                           "Cleared and ambiguous labels are left out, as are labels rejected "
                           "in review unless --include-rejected.")
            .required("project", "FILE.handprobe", "The project.")
            .required("format", "FORMAT", "epic-states-csv or epic-states-json.")
            .required("out", "FILE",
                      "The file to write (replaced atomically; left alone when up to date).")
            .option("split", "train|val|test", "Only crops of this split.")
            .flag("include-rejected", "Also write labels rejected in review.");
    },
    exportStates,
    true,
}};

const CommandRegistration exportRoiCommand{{
    "export roi",
    "Export EPIC-ROI regions as ground-truth masks (gt-png) or COCO JSON.",
    [] {
        return CommandLine("export roi",
                           "Rasterise the project's ROI frames to the EPIC-ROI ground truth: "
                           "OUT/GT{0,20}_cat{1,2,3,4,1234}/<frame>.png (8-bit greyscale, 0/64/"
                           "128/255, the 20 px slack band from the geometry) with OUT/"
                           "annotated_frames.json, ready for `handprobe eval roi`; or write "
                           "COCO JSON (polygons, categories, attributes; imported masks as RLE) "
                           "that `handprobe import coco` reads back losslessly.")
            .required("project", "FILE.handprobe", "The project.")
            .required("format", "FORMAT", "gt-png or coco.")
            .required("out", "DIR|FILE",
                      "Folder (gt-png) or file (coco) to write; a rerun rewrites only the "
                      "frames (files) whose data changed.")
            .option("split", "val|test", "Only frames of this split.")
            .repeated("frame", "NAME",
                      "Only this frame (repeatable); default: every annotated "
                      "frame.");
    },
    exportRoi,
    true,
}};

const CommandRegistration importCocoCommand{{
    "import coco",
    "Import EPIC-ROI regions from COCO JSON.",
    [] {
        return CommandLine("import coco",
                           "Add the regions of a COCO JSON file to the project's ROI frames "
                           "(matched by file name, created when new). Files written by `export "
                           "roi --format coco` come back exactly; others are read from their "
                           "polygons and RLE masks. Regions already present (same uid) are "
                           "skipped; ones that differ are listed and not imported.")
            .required("project", "FILE.handprobe", "The project to import into.")
            .positionals("FILE", "The COCO JSON file.", 1, 1);
    },
    importCoco,
    true,
}};

} // namespace
} // namespace hp::app
