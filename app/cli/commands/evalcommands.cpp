// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe eval roi|gao|states`: the paper's three benchmarks on predictions on disk.
#include "app/cli/commands/evalcommands.h"

#include "app/cli/commands/shardparts.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/cli/orderedregistry.h"
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/gaobenchmark.h"
#include "core/eval/roibenchmark.h"
#include "core/eval/statesbenchmark.h"
#include "core/imaging/pngreader.h"
#include "core/roi/greypng.h"
#include "db/connection.h"
#include "db/evalrunrepository.h"
#include "db/project.h"
#include "widgets/plots/benchmarkplots.h"
#include "widgets/plots/evalplot.h"

#include <QApplication>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace hp::app {
namespace {

std::vector<StatesEvalMode>& statesModes()
{
    static std::vector<StatesEvalMode> modes;
    return modes;
}

std::string split(const Args& args)
{
    const std::string s = args.value("split");
    if (s != "val" && s != "test")
        throw UsageError("--split: expected val or test, got '" + s + "'");
    return s;
}

int intOption(const Args& args, const std::string& name, int min)
{
    const long long v = args.intValue(name);
    if (v < min || v > 1000000)
        throw UsageError(core::str("--", name, ": expected a number >= ", min));
    return int(v);
}

/// The absolute form of an input path for the stored run; "" stays "" (an option not given).
std::string absolutePath(const fs::path& path)
{
    return path.empty() ? std::string() : fs::absolute(path).lexically_normal().string();
}

/// AP in percent with one decimal, as the paper's tables print it.
std::string percent(double ap)
{
    if (!std::isfinite(ap))
        return "n/a";
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << 100 * ap;
    return out.str();
}

/// Appends one run to the project's eval_runs table (the GUI dashboard lists them).
void storeRun(const std::string& projectFile, std::string_view benchmark, const std::string& s,
              const nlohmann::json& inputs, const nlohmann::json& result, CommandContext& ctx)
{
    db::Project project = db::Project::open(projectFile);
    const std::int64_t id = db::EvalRunRepository(project.connection())
                                .add({std::string(benchmark), s, inputs.dump(), result.dump()});
    ctx.err << "stored as evaluation run " << id << " in " << project.file().string() << "\n";
}

/// Renders a benchmark figure offscreen (headless: never needs a display) to PNG or SVG.
void writePlot(const std::string& path, QSize size, const std::function<void(ui::EvalPlot&)>& fill)
{
    std::optional<QApplication> app;
    if (!QCoreApplication::instance()) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
        static int argc = 1;
        static char name[] = "handprobe";
        static char* argv[] = {name, nullptr};
        app.emplace(argc, argv);
    }
    ui::EvalPlot plot;
    fill(plot);
    QString error;
    if (!plot.save(QString::fromStdString(path), size, &error))
        throw core::Error(error.toStdString());
}

/// Common tail of every eval command: --json or the table, --plot, --project.
void finish(const Args& args, CommandContext& ctx, std::string_view benchmark, const std::string& s,
            const nlohmann::json& inputs, const nlohmann::json& result,
            const std::function<void()>& printTable, const std::function<void(ui::EvalPlot&)>& plot,
            QSize plotSize)
{
    if (ctx.json)
        ctx.printJson(result);
    else
        printTable();
    if (args.has("plot"))
        writePlot(args.value("plot"), plotSize, plot);
    if (args.has("project"))
        storeRun(args.value("project"), benchmark, s, inputs, result, ctx);
}

CommandLine& commonOptions(CommandLine& line)
{
    return line
        .option("plot", "OUT",
                "Also draw the result: OUT.png (raster), OUT.svg or OUT.pdf (vector).")
        .option("project", "FILE", "Also store the result in this project (eval_runs).");
}

// ---- eval roi ------------------------------------------------------------------------------

/// The --shard of a sharded eval: with N > 1 it needs --partial (and --partial needs it);
/// `mergeOnly` are options that belong to the merge, refused on a shard.
core::Shard evalShard(const Args& args, std::initializer_list<const char*> mergeOnly)
{
    const core::Shard shard = shardOption(args);
    if (shard.whole() == args.has("partial"))
        throw UsageError("--shard K/N with N > 1 needs --partial FILE, and --partial needs it");
    if (!shard.whole())
        for (const char* name : mergeOnly)
            if (args.has(name))
                throw UsageError(core::str("--", name,
                                           " belongs to `merge-shards --kind eval`, "
                                           "not to a shard"));
    return shard;
}

/// A merge covers the whole split: throws listing (the first ten of) the frames in no part.
void requireEveryFrame(const std::vector<std::string>& absent, const std::string& split)
{
    if (absent.empty())
        return;
    const auto shown = std::ptrdiff_t(std::min<std::size_t>(10, absent.size()));
    throw core::Error(core::str(
        absent.size(), " frame(s) of the ", split,
        " split are in no part: ", core::join({absent.begin(), absent.begin() + shown}, ", ")));
}

/// Prints, plots and stores an EPIC-ROI report (the tail of `eval roi` and of merged shards).
void finishRoi(const Args& args, CommandContext& ctx, const core::RoiReport& report,
               const nlohmann::json& inputs, const std::string& method)
{
    if (!report.missing.empty())
        ctx.err << "warning: " << report.missing.size()
                << " frame(s) without predictions left out: " << core::join(report.missing, ", ")
                << "\n";
    if (args.has("curves"))
        core::writeFileAtomic(args.value("curves"), core::roiCurvesJson(report).dump(1) + "\n");
    // The stored run names its curves file, so the dashboard can draw them.
    nlohmann::json stored = inputs;
    if (args.has("curves"))
        stored["curves"] = absolutePath(args.value("curves"));
    finish(
        args, ctx, "roi", report.split, stored, core::roiReportJson(report),
        [&] {
            // Table 2 of the paper: one row per method, AP (%) per category at 0 % / 1 % slack.
            ctx.out << "method,split";
            for (const core::RoiCategory& c : core::kRoiCategories)
                ctx.out << "," << c.name << " 0%," << c.name << " 1%";
            ctx.out << "\n" << method << "," << report.split;
            for (const core::RoiCategory& c : core::kRoiCategories)
                for (int d : core::kRoiDilations)
                    ctx.out << "," << percent(report.at(c.id, d).ap);
            ctx.out << "\n";
        },
        [&](ui::EvalPlot& plot) {
            ui::showRoiReport(plot, report, QString::fromStdString(method));
        },
        QSize(1500, 600));
}

/// The partial result of `eval roi --shard K/N`: the shard's frames and, per curve, the
/// score histograms and counts (sums over frames), from which the merge computes the exact
/// AP of the whole split.
nlohmann::json roiPartial(const core::RoiReport& report, const nlohmann::json& inputs,
                          const std::string& method)
{
    nlohmann::json curves = nlohmann::json::array();
    for (const core::RoiCurve& c : report.curves)
        curves.push_back({{"category", c.category},
                          {"dilation", c.dilation},
                          {"ignored", c.counts.ignored},
                          {"hands", c.counts.hands},
                          {"positives", c.histogram.positives},
                          {"negatives", c.histogram.negatives}});
    return {{"benchmark", "roi"}, {"split", report.split},   {"inputs", inputs},
            {"method", method},   {"frames", report.frames}, {"missing", report.missing},
            {"curves", curves}};
}

int evalRoi(const Args& args, CommandContext& ctx)
{
    core::RoiOptions o;
    o.gtRoot = args.value("gt");
    o.framesJson = args.value("frames");
    o.predictions = args.value("pred");
    o.split = split(args);
    o.blurRadius = args.has("blur") ? intOption(args, "blur", 0) : 0;
    o.maskRcnn = args.value("mask-rcnn");
    if (args.has("mask-rcnn-weight") && o.maskRcnn.empty())
        throw UsageError("--mask-rcnn-weight needs --mask-rcnn");
    o.maskRcnnWeight = args.doubleValue("mask-rcnn-weight");
    o.allowMissing = args.has("allow-missing");
    o.threads = args.has("threads") ? intOption(args, "threads", 1) : 0;
    const core::Shard shard = evalShard(args, {"curves", "plot", "project"});

    const std::string method = o.predictions.filename().empty()
                                   ? o.predictions.parent_path().filename().string()
                                   : o.predictions.filename().string();
    const nlohmann::json inputs = {
        {"gt", absolutePath(o.gtRoot)},          {"frames", absolutePath(o.framesJson)},
        {"pred", absolutePath(o.predictions)},   {"blur", o.blurRadius},
        {"mask_rcnn", absolutePath(o.maskRcnn)}, {"mask_rcnn_weight", o.maskRcnnWeight},
        {"allow_missing", o.allowMissing}};
    if (shard.whole()) {
        const core::RoiReport report = core::evaluateRoi(o, ctx.feedback);
        ctx.feedback.finishLine();
        finishRoi(args, ctx, report, inputs, method);
        return 0;
    }

    // A shard evaluates its frames of the split through a frames file listing only them.
    const fs::path partial = shardedPath(fs::absolute(args.value("partial")), shard);
    std::vector<std::string> mine;
    for (std::string& frame : core::readBenchmarkSplit(o.framesJson, o.split, ".png"))
        if (shard.contains(frame))
            mine.push_back(std::move(frame));
    core::RoiReport report;
    report.split = o.split;
    if (mine.empty()) {
        for (const core::RoiCategory& c : core::kRoiCategories)
            for (int d : core::kRoiDilations)
                report.curves.push_back({std::string(c.id), d, {}, {}, {}, NAN});
    } else {
        const fs::path framesFile = core::str(partial.string(), ".frames.tmp");
        core::writeFileAtomic(framesFile,
                              nlohmann::json{{o.split + "_images", mine}}.dump() + "\n");
        o.framesJson = framesFile;
        try {
            report = core::evaluateRoi(o, ctx.feedback);
        } catch (...) {
            fs::remove(framesFile);
            throw;
        }
        fs::remove(framesFile);
    }
    ctx.feedback.finishLine();
    writePartManifest(partial, "eval", shard, roiPartial(report, inputs, method));
    if (ctx.json)
        ctx.printJson({{"partial", partial.string()},
                       {"shard", shard.text()},
                       {"frames", report.frames.size()},
                       {"missing", report.missing.size()}});
    else
        ctx.out << "eval roi shard " << shard.text() << ": " << report.frames.size()
                << " frame(s) -> " << partial.string() << "\n";
    return 0;
}

/// The histogram of `values` (256 counts) from a partial, with the file for errors.
std::array<std::int64_t, 256> histogramCounts(const nlohmann::json& values, const fs::path& file)
{
    if (!values.is_array() || values.size() != 256)
        throw core::FileError(file, "a curve's histogram does not have 256 counts");
    std::array<std::int64_t, 256> out{};
    for (std::size_t i = 0; i < 256; ++i) {
        if (!values[i].is_number_integer() || values[i].get<std::int64_t>() < 0)
            throw core::FileError(file, "a curve's histogram holds a value that is not a count");
        out[i] = values[i].get<std::int64_t>();
    }
    return out;
}

/// `merge-shards --kind eval` for `eval roi` parts: sums the histograms and counts, so the
/// curves and APs are exactly those of the unsharded run over the same frames.
void mergeRoiParts(const std::vector<EvalPart>& parts, const Args& args, CommandContext& ctx)
{
    const nlohmann::json& first = parts.front().content;
    core::RoiReport report;
    report.split = first.value("split", "");
    for (const core::RoiCategory& c : core::kRoiCategories)
        for (int d : core::kRoiDilations)
            report.curves.push_back({std::string(c.id), d, {}, {}, {}, NAN});
    std::map<std::string, std::string> owner; // frame -> the part that evaluated it
    for (const EvalPart& part : parts) {
        const nlohmann::json& j = part.content;
        if (j.value("split", "") != report.split || j["inputs"] != first["inputs"])
            throw core::FileError(
                part.file, core::str("evaluates other inputs than ", parts.front().file.string(),
                                     " (another split, prediction or ground-truth "
                                     "folder, or other options)"));
        for (const char* list : {"frames", "missing"})
            for (const nlohmann::json& frame : j.at(list)) {
                const auto [at, added] = owner.emplace(frame.get<std::string>(), part.file);
                if (!added)
                    throw core::FileError(part.file,
                                          core::str("overlaps ", at->second, ": both hold frame ",
                                                    frame.get<std::string>()));
            }
        const nlohmann::json& curves = j.at("curves");
        if (!curves.is_array() || curves.size() != report.curves.size())
            throw core::FileError(part.file, "does not hold every category's curves");
        for (std::size_t v = 0; v < curves.size(); ++v) {
            core::RoiCurve& curve = report.curves[v];
            if (curves[v].value("category", "") != curve.category ||
                curves[v].value("dilation", -1) != curve.dilation)
                throw core::FileError(part.file, "holds its curves in another order");
            core::ScoreHistogram h;
            h.positives = histogramCounts(curves[v].at("positives"), part.file);
            h.negatives = histogramCounts(curves[v].at("negatives"), part.file);
            curve.histogram += h;
            curve.counts.ignored += curves[v].value("ignored", std::int64_t(0));
            curve.counts.hands += curves[v].value("hands", std::int64_t(0));
        }
    }
    // Frames in the split's order, as the unsharded run lists them; every one in some part.
    const fs::path framesJson = first["inputs"].value("frames", "");
    std::vector<std::string> absent;
    std::set<std::string> missing;
    for (const EvalPart& part : parts)
        for (const nlohmann::json& frame : part.content.at("missing"))
            missing.insert(frame.get<std::string>());
    for (const std::string& frame : core::readBenchmarkSplit(framesJson, report.split, ".png")) {
        if (!owner.count(frame))
            absent.push_back(frame);
        else
            (missing.count(frame) ? report.missing : report.frames).push_back(frame);
    }
    requireEveryFrame(absent, report.split);
    if (owner.size() != report.frames.size() + report.missing.size())
        throw core::Error(core::str("the parts hold frames that are not in the ", report.split,
                                    " split of ", framesJson.string()));
    if (report.frames.empty())
        throw core::Error("no part evaluated any frame");
    for (core::RoiCurve& curve : report.curves) {
        curve.counts.positives = curve.histogram.positiveCount();
        curve.counts.negatives = curve.histogram.negativeCount();
        curve.curve = core::precisionRecallCurve(curve.histogram);
        curve.ap = core::trapezoidAveragePrecision(curve.curve);
    }
    finishRoi(args, ctx, report, first["inputs"], first.value("method", ""));
}

const CommandRegistration roi{{
    "eval roi",
    "EPIC-ROI average precision of region-of-interaction maps.",
    [] {
        CommandLine line("eval roi",
                         "Evaluate predicted regions of interaction on EPIC-ROI (reference.md "
                         "§6.3): every category (overall, COCO/non-COCO objects and parts) at "
                         "0 % and 1 % slack, at 384x216 with the reference's Pillow resampling. "
                         "Prints a CSV row like the paper's Table 2 (AP in %).");
        line.required("gt", "ROI_DATA",
                      "Ground truth: the folder with GT{0,20}_cat{1,2,3,4,1234}/.")
            .required("frames", "JSON", "annotated_frames.json (the split lists).")
            .required("pred", "DIR", "Predictions final_<frame>.png, 8-bit greyscale, any size.")
            .required("split", "val|test", "Which frames to evaluate.")
            .option("blur", "RADIUS",
                    "Gaussian blur of the predictions with the reference's bradius in 1920x1080 "
                    "pixels (25): radius/5 after the resize, or at full resolution before the "
                    "Mask R-CNN combination.")
            .option("mask-rcnn", "DIR", "Combine with Mask R-CNN predictions (final_<frame>.png).")
            .option("mask-rcnn-weight", "W", "Weight w of (w*MaskRCNN + X)/(w + 1).", "2")
            .option("curves", "OUT.json", "Also write the precision-recall points of every curve.")
            .flag("allow-missing", "Evaluate the frames that have predictions; list the others.")
            .option("threads", "N", "Frames decoded in parallel (default: the CPU count, up to 8).")
            .option("shard", "K/N",
                    "Evaluate only part K of N of the split's frames (a fixed split by frame "
                    "name) and write their partial result (score histograms) to --partial; "
                    "`handprobe merge-shards --kind eval` combines the N parts into the exact "
                    "metric of the whole split.",
                    "1/1")
            .option("partial", "FILE.json",
                    "With --shard: where the part goes (as FILE.shardKofN.json).");
        commonOptions(line).epilog(
            "Example:\n  handprobe eval roi --gt epic-roi/roi-data --frames "
            "epic-roi/annotated_frames.json --pred out/acp --split test --blur 25 --plot acp.png");
        return line;
    },
    evalRoi,
    true,
}};

// ---- eval gao ------------------------------------------------------------------------------

/// Prints, plots and stores a GAO report (the tail of `eval gao` and of merged shards).
void finishGao(const Args& args, CommandContext& ctx, const core::GaoReport& report,
               const nlohmann::json& inputs, const std::string& method)
{
    finish(
        args, ctx, "gao", report.split, inputs, core::gaoReportJson(report),
        [&] {
            ctx.out << "grasp,name,positives,AP,chance AP\n";
            for (const core::GaoGraspAp& g : report.grasps)
                ctx.out << "G" << std::setw(2) << std::setfill('0') << g.grasp << std::setfill(' ')
                        << "," << core::gaoGraspName(g.grasp) << "," << g.positives << ","
                        << percent(g.ap) << "," << percent(g.chance) << "\n";
            ctx.out << "mAP,,," << report.objects << " objects," << percent(report.mAP) << "\n";
        },
        [&](ui::EvalPlot& plot) {
            ui::showGaoReport(plot, report, QString::fromStdString(method));
        },
        QSize(1000, 560));
}

core::GaoOptions gaoOptions(const nlohmann::json& inputs, const std::string& split)
{
    core::GaoOptions o;
    o.dataset = inputs.value("dataset", "");
    o.predictions = inputs.value("pred", "");
    o.chance = inputs.value("chance", false);
    o.split = split;
    return o;
}

int evalGao(const Args& args, CommandContext& ctx)
{
    core::GaoOptions o;
    o.dataset = args.value("dataset");
    o.predictions = args.value("pred");
    o.split = split(args);
    o.chance = args.has("chance");
    if (!o.chance && o.predictions.empty())
        throw UsageError("give --pred DIR, or --chance for the random baseline");
    o.threads = args.has("threads") ? intOption(args, "threads", 1) : 0;
    const core::Shard shard = evalShard(args, {"plot", "project"});
    const std::string method = o.chance ? "chance" : o.predictions.filename().string();
    const nlohmann::json inputs = {{"dataset", absolutePath(o.dataset)},
                                   {"pred", absolutePath(o.predictions)},
                                   {"chance", o.chance}};
    if (shard.whole()) {
        const core::GaoReport report = core::evaluateGao(o, ctx.feedback);
        ctx.feedback.finishLine();
        finishGao(args, ctx, report, inputs, method);
        return 0;
    }

    // A shard scores the objects of its frames; the APs need every object of the split,
    // so the part keeps the scores and the merge computes them.
    std::vector<std::string> mine;
    for (std::string& frame : core::gaoSplitFrames(o))
        if (shard.contains(frame))
            mine.push_back(std::move(frame));
    const auto scored = core::scoreGaoFrames(o, mine, ctx.feedback);
    ctx.feedback.finishLine();
    nlohmann::json frames = nlohmann::json::array();
    std::size_t objects = 0;
    for (std::size_t f = 0; f < mine.size(); ++f) {
        nlohmann::json rows = nlohmann::json::array();
        for (const core::GaoObjectScores& object : scored[f])
            rows.push_back({{"grasps", object.grasps}, {"scores", object.scores}});
        objects += rows.size();
        frames.push_back({{"frame", mine[f]}, {"objects", std::move(rows)}});
    }
    const fs::path partial = shardedPath(fs::absolute(args.value("partial")), shard);
    writePartManifest(partial, "eval", shard,
                      {{"benchmark", "gao"},
                       {"split", o.split},
                       {"inputs", inputs},
                       {"method", method},
                       {"frames", std::move(frames)}});
    if (ctx.json)
        ctx.printJson({{"partial", partial.string()},
                       {"shard", shard.text()},
                       {"frames", mine.size()},
                       {"objects", objects}});
    else
        ctx.out << "eval gao shard " << shard.text() << ": " << mine.size() << " frame(s), "
                << objects << " object(s) -> " << partial.string() << "\n";
    return 0;
}

/// `merge-shards --kind eval` for `eval gao` parts: the objects of every frame of the split,
/// in the split's order, give exactly the unsharded APs.
void mergeGaoParts(const std::vector<EvalPart>& parts, const Args& args, CommandContext& ctx)
{
    const nlohmann::json& first = parts.front().content;
    const std::string split = first.value("split", "");
    std::map<std::string, std::pair<const EvalPart*, const nlohmann::json*>> byFrame;
    for (const EvalPart& part : parts) {
        const nlohmann::json& j = part.content;
        if (j.value("split", "") != split || j["inputs"] != first["inputs"])
            throw core::FileError(
                part.file, core::str("evaluates other inputs than ", parts.front().file.string(),
                                     " (another split, dataset or prediction folder)"));
        for (const nlohmann::json& frame : j.at("frames")) {
            const auto [at, added] = byFrame.emplace(frame.at("frame").get<std::string>(),
                                                     std::pair{&part, &frame.at("objects")});
            if (!added)
                throw core::FileError(part.file,
                                      core::str("overlaps ", at->second.first->file.string(),
                                                ": both hold frame ", at->first));
        }
    }
    const core::GaoOptions o = gaoOptions(first["inputs"], split);
    const std::vector<std::string> stems = core::gaoSplitFrames(o);
    std::vector<std::string> absent;
    std::vector<core::GaoObjectScores> objects;
    for (const std::string& stem : stems) {
        const auto it = byFrame.find(stem);
        if (it == byFrame.end()) {
            absent.push_back(stem);
            continue;
        }
        for (const nlohmann::json& row : *it->second.second) {
            core::GaoObjectScores object;
            const nlohmann::json& scores = row.at("scores");
            if (!scores.is_array() || scores.size() != std::size_t(core::kGaoGraspCount))
                throw core::FileError(it->second.first->file,
                                      core::str("an object of frame ", stem, " does not have ",
                                                core::kGaoGraspCount, " scores"));
            object.grasps = row.at("grasps").get<std::uint64_t>();
            for (std::size_t c = 0; c < scores.size(); ++c)
                object.scores[c] = scores[c].get<double>();
            objects.push_back(object);
        }
    }
    requireEveryFrame(absent, split);
    if (byFrame.size() != stems.size())
        throw core::Error(core::str("the parts hold frames that are not in the ", split,
                                    " split of ", o.dataset.string()));
    const core::GaoReport report =
        core::gaoReportFromScores(o, std::int64_t(stems.size()), objects, o.dataset / split);
    finishGao(args, ctx, report, first["inputs"], first.value("method", ""));
}

const CommandRegistration gao{{
    "eval gao",
    "GAO mAP of grasp-affordance maps (or the chance baseline).",
    [] {
        CommandLine line("eval gao",
                         "Evaluate predicted grasp maps on GAO (reference.md §7.2): per-object "
                         "mean scores at 256x128, AP per grasp over the split's objects, mAP over "
                         "the grasps that occur (7). Reads the benchmark in its original form "
                         "(<split>/<stem>_proc.xz).");
        line.required("dataset", "GAO_ROOT", "annotated_frames.json and val/, test/.")
            .option("pred", "DIR", "Predictions final_<stem>.npy, float32 H x W x 33.")
            .required("split", "val|test", "Which frames to evaluate.")
            .flag("chance", "Report the chance baseline (AP = positive rate) instead.")
            .option("threads", "N", "Frames in parallel (default: the CPU count, up to 4).")
            .option("shard", "K/N",
                    "Score only part K of N of the split's frames (a fixed split by frame "
                    "name) and write their per-object scores to --partial; "
                    "`handprobe merge-shards --kind eval` computes the exact APs of the whole "
                    "split from the N parts.",
                    "1/1")
            .option("partial", "FILE.json",
                    "With --shard: where the part goes (as FILE.shardKofN.json).");
        commonOptions(line).epilog(
            "Example:\n  handprobe eval gao --dataset gao --split test --chance --json");
        return line;
    },
    evalGao,
    true,
}};

// ---- eval states ---------------------------------------------------------------------------

const StatesEvalModeRegistration scoresMode{{
    0,
    "--scores",
    [](CommandLine& line) {
        line.option("scores", "CSV",
                    "Precomputed scores: a `file` column and one column per state.");
    },
    [](const Args& args) { return args.has("scores"); },
    [](const Args& args, CommandContext&) {
        StatesEvalResult r;
        r.report =
            core::evaluateStatesScores(args.value("labels"), args.value("scores"), split(args));
        return r;
    },
}};

int evalStates(const Args& args, CommandContext& ctx)
{
    const StatesEvalMode* mode = nullptr;
    std::vector<std::string> names;
    for (const StatesEvalMode& m : statesModes()) {
        names.push_back(m.name);
        if (!m.selected(args))
            continue;
        if (mode)
            throw UsageError("give only one of " + core::join(names, ", ") + " and the like");
        mode = &m;
    }
    if (!mode)
        throw UsageError("say where the scores come from: " + core::join(names, " or "));
    split(args);
    const StatesEvalResult result = mode->run(args, ctx);
    ctx.feedback.finishLine();
    nlohmann::json json = core::statesReportJson(result.report);
    json.update(result.extra);
    nlohmann::json inputs = {{"labels", absolutePath(args.value("labels"))}, {"mode", mode->name}};
    if (args.has("scores"))
        inputs["scores"] = absolutePath(args.value("scores"));
    finish(
        args, ctx, "states", result.report.split, inputs, json,
        [&] {
            ctx.out << "state,positives,negatives,AP\n";
            for (std::size_t k = 0; k < core::kObjectStateCount; ++k) {
                const core::StateAp& s = result.report.result.states[k];
                ctx.out << core::stateName(core::ObjectState(k)) << "," << s.positives << ","
                        << s.negatives << "," << (s.ap ? percent(*s.ap) : "skipped") << "\n";
            }
            ctx.out << "mAP,,," << percent(result.report.result.mAP.value_or(NAN)) << "\n";
            if (!result.note.empty())
                ctx.out << result.note << "\n";
        },
        [&](ui::EvalPlot& plot) {
            ui::showStatesReport(plot, result.report, QString::fromStdString(mode->name));
        },
        QSize(1000, 500));
    return 0;
}

const CommandRegistration states{{
    "eval states",
    "EPIC-STATES mAP with opposite-state negatives.",
    [] {
        CommandLine line("eval states",
                         "Evaluate state scores on EPIC-STATES (reference.md §4.3): AP per state "
                         "with the opposite state's samples as negatives, states without "
                         "positives or negatives skipped, mAP = unweighted mean.");
        line.required("labels", "CSV", "epic-states-annotations.csv.")
            .required("split", "val|test", "Which rows of the CSV to evaluate.");
        for (const StatesEvalMode& m : statesModes())
            m.addOptions(line);
        commonOptions(line).epilog(
            "Example:\n  handprobe eval states --labels epic-states-annotations.csv --scores "
            "scores.csv --split test --json");
        return line;
    },
    evalStates,
    true,
}};

// ---- demo stage 800 ------------------------------------------------------------------------

/// The GT20 layer of a synthetic mask, which has no slack band: the 0 pixels within the
/// reference's 20 px of 1920 (scaled to the mask's width) of a positive become 64.
cv::Mat withSlackBand(const cv::Mat& gt0)
{
    const int radius = std::max(1, int(std::lround(20.0 * gt0.cols / 1920)));
    cv::Mat near;
    cv::dilate(gt0 == 255, near,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * radius + 1, 2 * radius + 1}));
    cv::Mat gt20 = gt0.clone();
    gt20.setTo(64, near & (gt0 == 0));
    return gt20;
}

/// Demo stage 800: `eval roi` of stage 700's ACP heatmaps against the synthetic world's ROI
/// masks, laid out as an EPIC-ROI tree in <demo>/eval/ (all frames form the "test" split).
/// Synthetic objects have no COCO/non-COCO split, so only "Overall" has positives; the other
/// categories are written without any and report n/a.
void demoEvaluate(DemoContext& demo)
{
    const fs::path heatmaps = demo.outDir / "heatmaps" / "roi";
    const fs::path masks = demo.outDir / "synth" / "ground_truth" / "roi";
    const fs::path out = demo.outDir / "eval";
    const fs::path gt = out / "roi-data";
    nlohmann::json names = nlohmann::json::array();
    if (fs::is_directory(heatmaps))
        for (const auto& e : fs::directory_iterator(heatmaps)) {
            const std::string file = e.path().filename().string();
            if (file.rfind("final_", 0) == 0 && e.path().extension() == ".png" &&
                fs::exists(masks / file.substr(6)))
                names.push_back(file.substr(6));
        }
    if (names.empty()) {
        demo.summary.emplace_back("EPIC-ROI evaluation", "skipped (no ROI heatmaps)");
        return;
    }
    std::sort(names.begin(), names.end());
    for (const nlohmann::json& name : names) {
        demo.feedback.throwIfCanceled();
        const cv::Mat gt0 = core::readPng(masks / name.get<std::string>());
        const cv::Mat gt20 = withSlackBand(gt0);
        cv::Mat none = gt0.clone();
        none.setTo(0, gt0 == 255);
        for (const core::RoiCategory& c : core::kRoiCategories)
            for (int d : core::kRoiDilations) {
                // Without positives there is no band either.
                const cv::Mat& layer = c.id == "1234" ? (d == 0 ? gt0 : gt20) : none;
                const fs::path dir = gt / core::str("GT", d, "_cat", c.id);
                fs::create_directories(dir);
                core::writeFileAtomic(dir / name.get<std::string>(), core::encodeGreyPng(layer));
            }
    }
    core::writeFileAtomic(
        out / "annotated_frames.json",
        nlohmann::json{{"val_images", nlohmann::json::array()}, {"test_images", names}}.dump(1) +
            "\n");
    const nlohmann::json result = runSubcommand(
        {"eval", "roi", "--gt", gt.string(), "--frames", (out / "annotated_frames.json").string(),
         "--pred", heatmaps.string(), "--split", "test", "--blur", "25", "--curves",
         (out / "roi-curves.json").string(), "--plot", (out / "roi.png").string(), "--project",
         demo.project.file().string()},
        demo.cli);
    const nlohmann::json& ap = result["ap"]["1234"];
    demo.summary.emplace_back(
        "EPIC-ROI AP (synthetic)",
        core::str("ACP ", percent(ap["0"].is_number() ? ap["0"].get<double>() : NAN), " / ",
                  percent(ap["20"].is_number() ? ap["20"].get<double>() : NAN),
                  " at 0 % / 1 % slack over ", names.size(), " frames -> ",
                  (out / "roi.png").string()));
    demo.summary.emplace_back("evaluation runs",
                              core::str(db::EvalRunRepository(demo.project.connection()).count(),
                                        " stored in the project (eval_runs)"));
    demo.json["evaluate"] = {{"roi", result}, {"plot", (out / "roi.png").string()}};
}

const DemoStageRegistration evaluateStage{{800, "evaluate", demoEvaluate}};

} // namespace

void mergeEvalParts(const std::vector<EvalPart>& parts, const Args& args, CommandContext& ctx)
{
    if (parts.empty())
        throw core::Error("no parts to merge");
    const std::string benchmark = parts.front().content.value("benchmark", "");
    for (const EvalPart& part : parts)
        if (part.content.value("benchmark", "") != benchmark)
            throw core::FileError(part.file, core::str("is a part of `eval ",
                                                       part.content.value("benchmark", ""),
                                                       "`, not of `eval ", benchmark, "`"));
    if (benchmark == "roi")
        mergeRoiParts(parts, args, ctx);
    else if (benchmark == "gao")
        mergeGaoParts(parts, args, ctx);
    else
        throw core::FileError(parts.front().file,
                              "is not a part of `eval roi` or `eval gao` (the sharded "
                              "benchmarks)");
}

void addEvalMergeOptions(CommandLine& line)
{
    line.option("curves", "OUT.json",
                "eval: also write the precision-recall points of every curve.")
        .option("plot", "OUT",
                "eval: also draw the result: OUT.png (raster), OUT.svg or OUT.pdf (vector).");
}

StatesEvalModeRegistration::StatesEvalModeRegistration(StatesEvalMode mode)
{
    insertByOrder(statesModes(), std::move(mode));
}

} // namespace hp::app
