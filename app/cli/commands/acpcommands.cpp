// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe train acp`, `train grasp` and `infer roi|grasp|affordance` (reference §5), and the
// demo stages 600 (train ACP) and 700 (infer and evaluate heatmaps).
#include "app/cli/commands/acpcommands.h"

#include "app/cli/command.h"
#include "app/cli/commands/shardparts.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/cli/framelist.h"
#include "app/cli/trainingjob.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/eval/averageprecision.h"
#include "core/imaging/pngreader.h"
#include "core/io/npy.h"
#include "core/roi/roiregion.h"
#include "core/video/videoreader.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/handmask.h"
#include "db/project.h"
#include "db/videorepository.h"
#include "ml/acp/acpcheckpoint.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/graspclassifier.h"
#include "ml/acp/heatmapaccumulator.h"
#include "ml/acp/heatmappredictor.h"
#include "ml/acp/roievaluation.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

// ---- helpers -------------------------------------------------------------------------------

int intIn(const Args& args, const std::string& name, long long lo, long long hi)
{
    const long long v = args.intValue(name);
    if (v < lo || v > hi)
        throw UsageError(core::str("--", name, ": expected ", lo, "..", hi, ", not ", v));
    return int(v);
}

std::string fixed(double value, int decimals)
{
    std::ostringstream out;
    out << std::fixed << std::setprecision(decimals) << value;
    return out.str();
}

/// Usage errors for option values the engine rejects (exit 2, not 1).
template <typename F>
auto asUsage(F&& f)
{
    try {
        return f();
    } catch (const core::InvalidArgument& e) {
        throw UsageError(e.what());
    }
}

/// RGB image from a file; FileError when it is not one.
cv::Mat readRgbImage(const fs::path& file)
{
    const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::FileError(file, "not a readable image");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

void writePng(const fs::path& file, const cv::Mat& image)
{
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(".png", image, bytes))
        throw core::FileError(file, "could not encode the PNG");
    core::writeFileAtomic(file, {reinterpret_cast<const char*>(bytes.data()), bytes.size()});
}

// ---- project data --------------------------------------------------------------------------

/// Every video of the project with imported detections (all, or the codes in `only`).
std::vector<ml::AcpVideoSource> projectVideos(db::Project& project,
                                              const std::vector<std::string>& only)
{
    db::VideoRepository videos(project.connection());
    db::DetectionRepository detections(project.connection());
    std::vector<ml::AcpVideoSource> out;
    for (const db::VideoRecord& v : videos.list()) {
        if (!only.empty() && std::find(only.begin(), only.end(), v.code) == only.end())
            continue;
        if (!detections.source(v.id))
            continue;
        out.push_back(
            {v.code, v.participant, project.resolvePath(v.path), detections.frames(v.id)});
    }
    for (const std::string& code : only)
        if (std::none_of(out.begin(), out.end(), [&](const auto& s) { return s.videoId == code; }))
            throw core::InvalidArgument(
                "--video", core::str("no video ", code, " with detections in the project"));
    return out;
}

/// §2.3 `--split_with videos`: round(fraction · n) videos, drawn with a seeded shuffle, are
/// held out for validation.
void splitVideos(std::vector<ml::AcpVideoSource> all, double fraction, std::uint64_t seed,
                 std::vector<ml::AcpVideoSource>& train,
                 std::vector<ml::AcpVideoSource>& validation)
{
    std::vector<std::size_t> order(all.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    const auto held = std::size_t(std::lround(fraction * double(all.size())));
    for (std::size_t k = 0; k < order.size(); ++k)
        (k < held ? validation : train).push_back(std::move(all[order[k]]));
}

/// Both trainers resume the same way (ml/acp/detail/modelcheckpoint.h).
constexpr const char* kResumeHelp =
    "Continue a run from its --out or .resume file: weights, optimiser, learning rate and "
    "schedule; --epochs counts from the start of the run.";

// ---- train acp -----------------------------------------------------------------------------

struct AcpTrainRequest {
    fs::path project;
    fs::path out;
    ml::AcpTrainConfig config;
    double valFraction = 0.05;
    std::int64_t maxFrames = 20000;
    std::optional<fs::path> resume;
    std::vector<std::string> videos;
};

/// The ablation switches in effect, as their command-line flags in --help order.
std::vector<std::string> ablationFlags(const ml::AcpTrainConfig& c)
{
    std::vector<std::string> flags;
    if (!c.sampling.hideHand)
        flags.push_back("no-hand-hiding");
    if (c.sampling.context == ml::ContextLayout::Centre)
        flags.push_back("symmetric-context");
    if (!c.contactFilter)
        flags.push_back("no-contact-filter");
    if (!c.sampling.useObjects)
        flags.push_back("no-object");
    if (!c.sampling.useHands)
        flags.push_back("no-hand");
    return flags;
}

/// The ablations in effect, "full" when none (models.method).
std::string ablationName(const ml::AcpTrainConfig& c)
{
    const std::vector<std::string> flags = ablationFlags(c);
    return flags.empty() ? "full" : core::join(flags, "+");
}

json trainAcpInProject(const AcpTrainRequest& request, core::Feedback& feedback)
{
    db::Project project = db::Project::open(request.project);
    std::vector<ml::AcpVideoSource> train, validation;
    splitVideos(projectVideos(project, request.videos), request.valFraction, request.config.seed,
                train, validation);
    if (train.empty())
        throw core::InvalidArgument("--project", core::str(request.project.string(),
                                                           " has no video with detections to "
                                                           "train on (import detections first)"));
    json settings{{"out", request.out.string()},
                  {"val_fraction", request.valFraction},
                  {"max_frames", request.maxFrames}};
    for (std::string flag : ablationFlags(request.config)) {
        std::replace(flag.begin(), flag.end(), '-', '_');
        settings[flag] = true;
    }
    JobScope job(project, "train-acp", core::str("train ACP (", ablationName(request.config), ")"),
                 jobConfig(request.config.toJson(), settings));
    JobFeedback jobFeedback(feedback, job);
    JobRecorder recorder(project, job, "acp", ablationName(request.config), request.config.toJson(),
                         ModelRows::EveryCheckpoint);
    return recordJob(job, [&] {
        ml::AcpDatasetOptions data;
        data.contactOnly = request.config.contactFilter;
        data.maxItems = request.maxFrames;
        jobFeedback.setStage("read ACP frames");
        const ml::AcpDataset trainSet = ml::AcpDataset::build(train, data, jobFeedback);
        data.maxItems = std::max<std::int64_t>(1, request.maxFrames / 10);
        const ml::AcpDataset validationSet = ml::AcpDataset::build(validation, data, jobFeedback);
        const ml::AcpTrainResult r =
            ml::trainAcp(request.config, trainSet, validationSet, request.out, request.resume,
                         recorder, jobFeedback);
        return json{{"checkpoint", r.checkpoint.string()},
                    {"job", job.id()},
                    {"epochs", r.epochs},
                    {"steps", r.steps},
                    {"resumed_from_epoch", r.resumedFromEpoch},
                    {"grasp_trained", r.graspTrained},
                    {"ablation", ablationName(request.config)},
                    {"train_frames", trainSet.size()},
                    {"validation_frames", validationSet.size()},
                    {"train_videos", train.size()},
                    {"validation_videos", validation.size()},
                    {"epoch_loss", r.epochLoss},
                    {"images_per_second", r.imagesPerSecond}};
    });
}

/// " (resumed after epoch N)" for a training summary that continued a run, else "".
std::string resumedNote(const json& r)
{
    const int from = r.value("resumed_from_epoch", 0);
    return from > 0 ? core::str(" (resumed after epoch ", from, ")") : std::string();
}

void printTrainSummary(const json& r, CommandContext& ctx, const char* what)
{
    if (ctx.json) {
        ctx.printJson(r);
        return;
    }
    ctx.out << what << ": " << r["checkpoint"].get<std::string>() << "\n"
            << "  epochs " << r["epochs"] << resumedNote(r) << ", steps " << r["steps"];
    if (r.contains("images_per_second"))
        ctx.out << ", " << fixed(r["images_per_second"].get<double>(), 1) << " img/s";
    ctx.out << "\n";
    const auto& losses = r["epoch_loss"];
    if (!losses.empty())
        ctx.out << "  loss " << fixed(losses.front().get<double>(), 4) << " -> "
                << fixed(losses.back().get<double>(), 4) << "\n";
    ctx.out << "  job " << r["job"] << " in the project\n";
}

int runTrainAcp(const Args& args, CommandContext& ctx)
{
    AcpTrainRequest request;
    request.project = args.value("project");
    request.out = fs::absolute(args.value("out"));
    ml::AcpTrainConfig& c = request.config;
    c.epochs = intIn(args, "epochs", 1, 100000);
    c.itersPerEpoch = intIn(args, "iters-per-epoch", 1, 1000000);
    c.batch = intIn(args, "batch", 1, 4096);
    c.lr = args.doubleValue("lr");
    c.seed = std::uint64_t(intIn(args, "seed", 0, 2147483647));
    c.device = args.value("device");
    c.threads = intIn(args, "threads", 0, 1024);
    c.init = args.has("init") ? fs::absolute(args.value("init")).string() : "";
    c.graspModel = args.has("grasp-model") ? fs::absolute(args.value("grasp-model")).string() : "";
    c.backbone =
        asUsage([&] { return ml::parseResNetDepth(args.value("backbone"), "--backbone"); });
    c.sampling.hideHand = !args.has("no-hand-hiding");
    c.sampling.context =
        args.has("symmetric-context") ? ml::ContextLayout::Centre : ml::ContextLayout::BottomCentre;
    c.contactFilter = !args.has("no-contact-filter");
    c.sampling.useObjects = !args.has("no-object");
    c.sampling.useHands = !args.has("no-hand");
    c.checkpointEvery = intIn(args, "checkpoint-every", 0, 100000);
    c.validationEvery = intIn(args, "validation-every", 0, 100000);
    c.validationItems = intIn(args, "validation-items", 0, 10000000);
    request.valFraction = args.doubleValue("val-fraction");
    if (!(request.valFraction >= 0 && request.valFraction < 1))
        throw UsageError("--val-fraction: expected a fraction in [0, 1)");
    request.maxFrames = intIn(args, "max-frames", 1, 100000000);
    if (args.has("resume"))
        request.resume = fs::absolute(args.value("resume"));
    request.videos = args.values("video");
    asUsage([&] {
        c.validate();
        return 0;
    });
    const json result = trainAcpInProject(request, ctx.feedback);
    ctx.feedback.finishLine();
    printTrainSummary(result, ctx, "ACP checkpoint");
    return 0;
}

const CommandRegistration trainAcpCommand{{
    "train acp",
    "Train the ACP affordance model (context prediction, ROI and grasp heads).",
    [] {
        return CommandLine("train acp",
                           "Train ACP (reference §5): context patches around contact hands and "
                           "objects of the project's frames with the square hidden, a ResNet "
                           "encoder with an ROI decoder and a grasp head, L = L_roi + "
                           "0.5·L_grasp (the grasp term needs a GUN-71 model from `train "
                           "grasp`). Participant-balanced batches, Adam, plateau schedule. The "
                           "run is recorded in the project (job, loss curves, models).")
            .required("project", "FILE.handprobe", "Project with videos and detections.")
            .required("out", "CKPT", "Final checkpoint; snapshots are written beside it.")
            .option("epochs", "N", "Epochs.", "400")
            .option("iters-per-epoch", "N", "Optimiser steps per epoch.", "256")
            .option("batch", "N", "Patches per step.", "64")
            .option("lr", "X", "Adam learning rate (weight decay 1e-4).", "1e-4")
            .option("seed", "N", "Seed of sampling and initialisation.", "0")
            .option("device", "DEV", "cpu, cuda or cuda:N.", "cpu")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0")
            .option("backbone", "NET", "resnet50 (the paper) or resnet18.", "resnet50")
            .option("init", "resnet.pth", "torchvision ResNet state dict for the encoder.")
            .option("grasp-model", "GUN71.ckpt", "GUN-71 checkpoint for grasp labels.")
            .flag("no-hand-hiding", "Ablation: do not hide the square in the input.")
            .flag("symmetric-context", "Ablation: the square in the centre of its context.")
            .flag("no-contact-filter", "Ablation: frames with hands in any state.")
            .flag("no-object", "Ablation: no object patches, objects not in the target.")
            .flag("no-hand", "Ablation: object patches only, hands not in the target.")
            .option("checkpoint-every", "N", "Epochs between snapshots (0: none).", "25")
            .option("validation-every", "N", "Epochs between validation losses.", "5")
            .option("validation-items", "N", "Validation patches drawn.", "10000")
            .option("val-fraction", "F", "Fraction of videos held out for validation.", "0.05")
            .option("max-frames", "N", "Frames kept in memory at most (evenly spread).", "20000")
            .option("resume", "CKPT", kResumeHelp)
            .repeated("video", "ID", "Train on these videos only.")
            .epilog("Example:\n  handprobe train acp --project kitchen.handprobe --out acp.pth "
                    "--grasp-model gun71.pth\n");
    },
    runTrainAcp,
    true,
}};

// ---- train grasp ---------------------------------------------------------------------------

struct GraspTrainRequest {
    fs::path gun71;
    std::optional<fs::path> handTracks; ///< a project file or a folder of track folders
    fs::path out;
    ml::GraspTrainConfig config;
    std::string validationSubject = "S7";
    std::optional<fs::path> resume;
};

bool isProjectFile(const fs::path& p)
{
    return fs::is_regular_file(p) && p.extension() == ".handprobe";
}

json trainGraspRun(const GraspTrainRequest& request, core::Feedback& feedback)
{
    std::vector<ml::Gun71Image> train, validation;
    for (ml::Gun71Image& image : ml::readGun71Images(request.gun71))
        (image.subject == request.validationSubject ? validation : train)
            .push_back(std::move(image));
    std::vector<ml::HandTrackCrops> tracks;
    std::optional<db::Project> project;
    if (request.handTracks) {
        if (isProjectFile(*request.handTracks)) {
            project = db::Project::open(*request.handTracks);
            tracks = ml::collectHandTrackCrops(projectVideos(*project, {}), feedback);
        } else {
            tracks = ml::readHandTrackFolder(*request.handTracks);
        }
    }
    const auto run = [&](ml::TrainingObserver& observer, core::Feedback& fb, std::int64_t jobId) {
        const ml::GraspTrainResult r = ml::trainGraspClassifier(
            request.config, train, validation, tracks, request.out, request.resume, observer, fb);
        json j{{"checkpoint", r.checkpoint.string()},
               {"epochs", r.epochs},
               {"steps", r.steps},
               {"resumed_from_epoch", r.resumedFromEpoch},
               {"adapted", r.adapted},
               {"stopped_early", r.stoppedEarly},
               {"train_images", train.size()},
               {"validation_images", validation.size()},
               {"hand_tracks", tracks.size()},
               {"job", jobId}};
        if (r.bestValidationMap) {
            j["best_validation_map"] = *r.bestValidationMap;
            j["best_epoch"] = r.bestEpoch;
        }
        return j;
    };
    if (!project) {
        ml::TrainingObserver none;
        return run(none, feedback, 0);
    }
    JobScope job(
        *project, "train-grasp", "train GUN-71 grasp classifier",
        jobConfig(request.config.toJson(), {{"out", request.out.string()},
                                            {"gun71", request.gun71.string()},
                                            {"val_subject", request.validationSubject},
                                            {"no_adaptation", !request.config.adaptation}}));
    JobFeedback jobFeedback(feedback, job);
    JobRecorder recorder(*project, job, "grasp", request.config.adaptation ? "gun71+lt" : "gun71",
                         request.config.toJson(), ModelRows::EveryCheckpoint);
    return recordJob(job, [&] { return run(recorder, jobFeedback, job.id()); });
}

int runTrainGrasp(const Args& args, CommandContext& ctx)
{
    GraspTrainRequest request;
    request.gun71 = fs::absolute(args.value("gun71"));
    if (args.has("hand-tracks"))
        request.handTracks = fs::absolute(args.value("hand-tracks"));
    request.out = fs::absolute(args.value("out"));
    ml::GraspTrainConfig& c = request.config;
    c.epochs = intIn(args, "epochs", 1, 100000);
    c.batchesPerEpoch = intIn(args, "batches-per-epoch", 1, 1000000);
    c.batch = intIn(args, "batch", 2, 4096);
    c.lr = args.doubleValue("lr");
    c.seed = std::uint64_t(intIn(args, "seed", 0, 2147483647));
    c.device = args.value("device");
    c.threads = intIn(args, "threads", 0, 1024);
    c.init = args.has("init") ? fs::absolute(args.value("init")).string() : "";
    c.adaptation = !args.has("no-adaptation");
    c.snapshotEvery = intIn(args, "snapshot-every", 0, 100000);
    c.patience = intIn(args, "patience", 1, 100000);
    request.validationSubject = args.value("val-subject");
    if (args.has("resume"))
        request.resume = fs::absolute(args.value("resume"));
    asUsage([&] {
        c.validate();
        return 0;
    });
    json result = trainGraspRun(request, ctx.feedback);
    ctx.feedback.finishLine();
    if (ctx.json) {
        ctx.printJson(result);
        return 0;
    }
    ctx.out << "GUN-71 checkpoint: " << result["checkpoint"].get<std::string>() << "\n"
            << "  " << result["train_images"] << " training / " << result["validation_images"]
            << " validation images, " << result["hand_tracks"] << " hand tracks"
            << (result["adapted"].get<bool>() ? " (L_t on)" : " (no L_t)") << "\n"
            << "  epochs " << result["epochs"] << resumedNote(result) << ", steps "
            << result["steps"];
    if (result.contains("best_validation_map"))
        ctx.out << ", best validation mAP "
                << fixed(100 * result["best_validation_map"].get<double>(), 1) << " % at epoch "
                << result["best_epoch"];
    ctx.out << "\n";
    return 0;
}

const CommandRegistration trainGraspCommand{{
    "train grasp",
    "Train the GUN-71 grasp classifier that labels ACP's hand patches.",
    [] {
        return CommandLine("train grasp",
                           "Train the GUN-71 hand-grasp classifier (reference §5.5): a ResNet-18 "
                           "with a 128-d embedding, class-weighted cross-entropy on GUN-71 "
                           "crops plus the NT-Xent adaptation loss L_t on EPIC-style hand "
                           "tracks. Subject S7 is the validation set (early stopping on its "
                           "mAP).")
            .required("gun71", "DIR",
                      "GUN-71 crops: a CSV (file,grasp,subject) or G01..G73 folders.")
            .option("hand-tracks", "F",
                    "Project (tracks mined from its detections) or a folder "
                    "of <track>/<k>.jpg for L_t.")
            .required("out", "CKPT", "Final checkpoint; snapshots are written beside it.")
            .option("epochs", "N", "Epochs.", "60")
            .option("batches-per-epoch", "N", "Steps per epoch.", "64")
            .option("batch", "N", "Images (and track pairs) per step.", "128")
            .option("lr", "X", "Adam learning rate (weight decay 0.05).", "1e-4")
            .option("seed", "N", "Seed.", "0")
            .option("device", "DEV", "cpu, cuda or cuda:N.", "cpu")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0")
            .option("init", "resnet18.pth", "torchvision ResNet-18 state dict for the trunk.")
            .option("val-subject", "S", "GUN-71 subject held out for validation.", "S7")
            .option("snapshot-every", "N", "Epochs between snapshots.", "3")
            .option("patience", "N", "Stop after N epochs without a better validation mAP.", "20")
            .flag("no-adaptation", "Ablation: no L_t (ACP without L_t in the paper).")
            .option("resume", "CKPT", kResumeHelp);
    },
    runTrainGrasp,
    true,
}};

// ---- infer ---------------------------------------------------------------------------------

/// One frame to run: its output name, where its pixels come from, its cache id.
struct InferFrame {
    std::string name;
    fs::path image;          ///< --image
    fs::path video;          ///< --project: the media file
    std::int64_t index = -1; ///< --project: the 0-based frame index
    std::string cacheId;
    std::string videoCode; ///< --project: the video's code
};

struct InferRequest {
    ml::HeatmapKind kind = ml::HeatmapKind::Roi;
    fs::path checkpoint;
    fs::path out;
    std::vector<InferFrame> frames;
    ml::InferenceGrid grid;
    bool fast = false;
    bool npy = false;
    bool redRule = true;
    std::optional<fs::path> handMask;       ///< a mask file, or a folder of <name>.png
    db::Connection* projectHands = nullptr; ///< --project-hands: the project's stored hands
    fs::path cacheDir;                      ///< empty: no cache
    ml::PredictorOptions predictor;
    /// Where the run records its settings and frames (--project); empty: nowhere, and no
    /// frame is skipped. Frames whose outputs exist are skipped when the recorded settings
    /// equal this run's (outputs are written atomically, so an existing file is complete).
    fs::path manifest;
    nlohmann::json manifestContent; ///< "settings" (what the maps depend on) and the selection
    bool keepGoing = false;         ///< a failing frame is reported and the others go on
};

/// What the maps of `request` depend on: a frame's outputs written under other settings are
/// not this run's and are computed again.
json inferSettings(const InferRequest& request)
{
    std::error_code ec;
    const auto size = fs::file_size(request.checkpoint, ec);
    const auto time = fs::last_write_time(request.checkpoint, ec).time_since_epoch().count();
    return {{"kind", std::string(ml::heatmapKindName(request.kind))},
            {"checkpoint", request.checkpoint.lexically_normal().string()},
            {"checkpoint_bytes", ec ? 0 : std::uint64_t(size)},
            {"checkpoint_time", std::int64_t(time)},
            {"scales", request.grid.scales},
            {"grid", {request.grid.columns, request.grid.rows}},
            {"fast", request.fast},
            {"npy", request.npy},
            {"red_rule", request.redRule},
            {"hand_mask", request.projectHands ? std::string("<project hands>")
                          : request.handMask   ? request.handMask->string()
                                               : std::string()}};
}

/// Whether `manifest` exists and records `settings`.
bool sameSettings(const fs::path& manifest, const json& settings)
{
    std::error_code ec;
    if (manifest.empty() || !fs::exists(manifest, ec))
        return false;
    try {
        const json j = json::parse(core::readFile(manifest, std::uint64_t(64) << 20));
        return j.is_object() && j.contains("settings") && j["settings"] == settings;
    } catch (const std::exception&) {
        return false; // unreadable: compute everything again and replace it
    }
}

/// The hand mask of `frame`, or an empty Mat.
cv::Mat handMaskFor(const InferRequest& request, const InferFrame& frame, cv::Size size)
{
    if (request.projectHands)
        return db::storedHandMask(*request.projectHands, frame.videoCode, frame.index, size);
    if (!request.handMask)
        return {};
    fs::path file = *request.handMask;
    if (fs::is_directory(file)) {
        file /= frame.name + ".png";
        if (!fs::exists(file))
            return {};
    }
    cv::Mat mask = core::readPng(file);
    if (mask.type() != CV_8UC1)
        throw core::FileError(file, "hand mask must be an 8-bit greyscale PNG");
    if (mask.size() != size)
        cv::resize(mask, mask, size, 0, 0, cv::INTER_NEAREST);
    return mask;
}

json inferFrames(const InferRequest& request, core::Feedback& feedback)
{
    fs::create_directories(request.out);
    ml::HeatmapPredictor predictor(request.checkpoint, request.cacheDir, request.predictor);
    if (request.kind != ml::HeatmapKind::Roi && !predictor.predictor().graspTrained())
        feedback.message(core::LogLevel::Warning,
                         core::str(request.checkpoint.string(), ": the grasp head was trained "
                                                                "without GUN-71 labels; its maps "
                                                                "are not meaningful"));
    json frames = json::array();
    json failed = json::array();
    std::size_t skipped = 0;
    const json settings = inferSettings(request);
    const bool resume = sameSettings(request.manifest, settings);
    if (!request.manifest.empty()) {
        json manifest = request.manifestContent;
        manifest["settings"] = settings;
        core::writeFileAtomic(request.manifest, manifest.dump(1) + "\n");
    }
    std::unique_ptr<core::VideoReader> reader;
    fs::path readerPath;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < request.frames.size(); ++i) {
        const InferFrame& frame = request.frames[i];
        feedback.throwIfCanceled();
        const std::vector<fs::path> outputs = inferOutputs(settings, request.out, frame.name);
        if (resume && std::all_of(outputs.begin(), outputs.end(), [](const fs::path& f) {
                std::error_code ec;
                return fs::exists(f, ec);
            })) {
            ++skipped;
            frames.push_back(
                {{"name", frame.name}, {"file", outputs.front().string()}, {"skipped", true}});
            feedback.setProgress(double(i + 1), double(request.frames.size()), "frames");
            continue;
        }
        try {
            cv::Mat rgb;
            if (!frame.image.empty()) {
                rgb = readRgbImage(frame.image);
            } else {
                if (!reader || readerPath != frame.video) {
                    reader.reset();
                    readerPath = frame.video;
                    reader = core::VideoReader::open(frame.video);
                }
                cv::cvtColor(reader->frame(frame.index), rgb, cv::COLOR_BGR2RGB);
            }
            const cv::Mat mask = handMaskFor(request, frame, rgb.size());
            core::SubFeedback sub(feedback, double(i) / request.frames.size(),
                                  double(i + 1) / request.frames.size(), frame.name + ": ");
            ml::HeatmapResult result;
            ml::RoiResult fast;
            if (request.fast && request.kind == ml::HeatmapKind::Roi) {
                fast = predictor.predictor().predictRoiFast(
                    rgb, request.grid, mask.empty() ? nullptr : &mask, request.redRule, sub);
                result.roi = fast.heatmap;
                result.patches = fast.patches;
                result.seconds = fast.seconds;
            } else {
                ml::HeatmapSettings settings;
                settings.kind = request.kind;
                settings.grid = request.grid;
                settings.redRule = request.redRule;
                result = predictor.compute(rgb, frame.cacheId, settings,
                                           mask.empty() ? nullptr : &mask, sub);
            }
            json entry{{"name", frame.name},
                       {"patches", result.patches},
                       {"seconds", result.seconds},
                       {"cached", result.fromCache}};
            // The PNG last: a frame counts as done when all its files exist.
            if (request.kind == ml::HeatmapKind::Roi) {
                if (request.npy) {
                    const cv::Mat m = result.roi.isContinuous() ? result.roi : result.roi.clone();
                    core::writeNpy(
                        outputs.at(1),
                        core::NdArray::from<float>({m.rows, m.cols}, {m.ptr<float>(), m.total()}));
                }
                writePng(outputs.front(), ml::heatmapToGray8(result.roi));
            } else {
                core::writeNpy(
                    outputs.front(),
                    core::NdArray::from<float>({rgb.rows, rgb.cols, ml::kGraspCount}, result.maps));
            }
            entry["file"] = outputs.front().string();
            frames.push_back(std::move(entry));
        } catch (const core::CanceledError&) {
            throw;
        } catch (const std::exception& e) {
            if (!request.keepGoing)
                throw core::Error(core::str(frame.name, ": ", e.what()));
            failed.push_back({{"name", frame.name}, {"error", e.what()}});
            feedback.message(core::LogLevel::Error, core::str(frame.name, ": ", e.what()));
        }
    }
    return {{"kind", std::string(ml::heatmapKindName(request.kind))},
            {"checkpoint", request.checkpoint.string()},
            {"out", request.out.string()},
            {"fast", request.fast},
            {"frames", frames},
            {"skipped", skipped},
            {"failed", failed},
            {"seconds",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
}

int runInfer(ml::HeatmapKind kind, const Args& args, CommandContext& ctx)
{
    InferRequest request;
    request.kind = kind;
    request.checkpoint = fs::absolute(args.value("checkpoint"));
    request.out = fs::absolute(args.value("out"));
    request.fast = args.has("fast");
    if (request.fast && kind != ml::HeatmapKind::Roi)
        throw UsageError("--fast: only `infer roi` has a fast path");
    request.npy = args.has("npy");
    request.redRule = !args.has("no-red-rule");
    if (kind == ml::HeatmapKind::Grasp)
        request.grid = ml::InferenceGrid::gao();
    asUsage([&] {
        if (args.has("scales"))
            request.grid.scales = ml::parseScales(args.value("scales"));
        if (args.has("grid"))
            ml::parseGrid(args.value("grid"), request.grid.columns, request.grid.rows);
        return 0;
    });
    if (args.has("hand-mask"))
        request.handMask = fs::absolute(args.value("hand-mask"));
    if (args.has("project-hands") && (args.has("hand-mask") || !args.has("project")))
        throw UsageError("--project-hands: needs --project, and no --hand-mask");
    request.predictor.device = args.value("device");
    request.predictor.batch = intIn(args, "batch", 0, 65536);
    request.predictor.threads = intIn(args, "threads", 0, 1024);

    std::optional<db::Project> project; // open for the run: --project-hands reads it
    const bool image = args.has("image");
    if (image == args.has("project"))
        throw UsageError("give either --image or --project with --video and --frames");
    if (image) {
        const fs::path file = fs::absolute(args.value("image"));
        std::error_code ec;
        const auto time = fs::last_write_time(file, ec).time_since_epoch().count();
        request.frames.push_back(
            {file.stem().string(), file, {}, -1, core::str(file.string(), "@", time), {}});
    } else {
        if (!args.has("frames"))
            throw UsageError("--project needs --frames LIST");
        const core::Shard shard = shardOption(args);
        project.emplace(db::Project::open(args.value("project")));
        for (ProjectInferFrame& f :
             projectInferFrames(*project, args.value("video"), args.value("frames")))
            if (shard.contains(f.name))
                request.frames.push_back({f.name,
                                          {},
                                          std::move(f.media),
                                          f.index,
                                          core::str(f.video, ":", f.index),
                                          f.video});
        if (!args.has("no-cache"))
            request.cacheDir = project->dataDir() / "heatmaps";
        if (args.has("project-hands"))
            request.projectHands = &project->connection();
        request.keepGoing = args.has("keep-going");
        request.manifest = request.out / shardedPath(kInferManifest, shard);
        request.manifestContent = {{"kind", "infer"},
                                   {"project", project->file().string()},
                                   {"video", args.value("video")},
                                   {"frames", args.value("frames")},
                                   {"shard", shard.text()},
                                   {"frame_names", [&] {
                                        json names = json::array();
                                        for (const InferFrame& f : request.frames)
                                            names.push_back(f.name);
                                        return names;
                                    }()}};
    }
    const json result = inferFrames(request, ctx.feedback);
    ctx.feedback.finishLine();
    const int code = result["failed"].empty() ? 0 : 1;
    if (ctx.json) {
        ctx.printJson(result);
    } else {
        ctx.out << "infer " << result["kind"].get<std::string>() << ": " << result["frames"].size()
                << " frame(s) in " << core::formatDuration(result["seconds"].get<double>());
        if (result["skipped"].get<std::size_t>())
            ctx.out << " (" << result["skipped"] << " already done)";
        ctx.out << "\n";
        for (const json& f : result["frames"]) {
            ctx.out << "  " << f["file"].get<std::string>();
            if (f.value("skipped", false))
                ctx.out << "  (already done)\n";
            else
                ctx.out << "  (" << f["patches"] << " patches, "
                        << fixed(f["seconds"].get<double>(), 1) << " s"
                        << (f["cached"].get<bool>() ? ", cached" : "") << ")\n";
        }
    }
    for (const json& f : result["failed"])
        ctx.err << "failed " << f["name"].get<std::string>() << ": "
                << f["error"].get<std::string>() << "\n";
    return code;
}

CommandLine inferOptions(const std::string& kind, const std::string& summary,
                         const std::string& defaults)
{
    CommandLine line("infer " + kind, summary);
    line.required("checkpoint", "CKPT", "ACP checkpoint from `train acp`.")
        .option("image", "IMG", "One image (JPEG or PNG).")
        .option("project", "FILE.handprobe", "Project whose video frames to run.")
        .option("video", "ID",
                "Video code in the project (with --project; default: every "
                "video, each up to its length).")
        .option("frames", "LIST", "0-based frame indices: 12,40-60,100-200:10 (with --project).")
        .required("out", "DIR",
                  "Output folder. With --project it is resumable: a rerun skips the frames "
                  "whose files exist from a run with the same settings (recorded in "
                  "DIR/handprobe-infer[.shardKofN].json).")
        .option("shard", "K/N",
                "With --project: only part K of N of the frames (a fixed split by frame name); "
                "`handprobe merge-shards --kind infer` checks that the N parts are complete.",
                "1/1")
        .flag("keep-going",
              "A frame that cannot be read (missing video file, decoding error) is reported "
              "and the others go on; the exit code is then 1. Without it the first failure "
              "stops the run.")
        .option("scales", "S,S,...",
                "Square sizes in pixels of the input (" + defaults +
                    "). The reference's sizes are for 1920x1080 frames: on 456x256 frames "
                    "(EPIC rgb_frames) the same squares are 7.125,11.875,19.")
        .option("grid", "CxR", "Squares per row and column of each size.")
        .option("hand-mask", "PNG|DIR",
                "Skip patches whose context touches 128 (hands) in "
                "this mask, or DIR/<name>.png per frame.")
        .flag("project-hands",
              "With --project: skip patches whose context touches the frame's hands as the "
              "project stores them (the EPIC-ROI hand layer of an annotated frame, else the "
              "hand detections scoring above 0.1), as the heatmap view does.")
        .option("device", "DEV", "cpu, cuda or cuda:N.", "cpu")
        .option("batch", "N", "Patches per network call (0: by device).", "0")
        .option("threads", "N", "LibTorch threads (0: all cores).", "0")
        .flag("no-cache", "Do not read or write the project's heatmap cache.");
    return line;
}

const CommandRegistration inferRoiCommand{{
    "infer roi",
    "Regions-of-interaction heatmaps (final_<name>.png for the EPIC-ROI evaluator).",
    [] {
        return inferOptions("roi",
                            "Dense ROI inference (reference §5.7): squares of each size on a "
                            "grid, their hidden-square context patches through the network, the "
                            "64x64 maps pasted and averaged, pixels with red 0 set to 0. Writes "
                            "8-bit final_<name>.png at the input's size.",
                            "30,50,80 on 80x50")
            .flag("fast", "The rescale-and-unfold path of inference_ROIfast.py.")
            .flag("npy", "Also write the float map as final_<name>.npy.")
            .flag("no-red-rule", "Keep the map where the image's red channel is 0.");
    },
    [](const Args& a, CommandContext& c) { return runInfer(ml::HeatmapKind::Roi, a, c); },
    true,
}};

const CommandRegistration inferGraspCommand{{
    "infer grasp",
    "Per-pixel grasp maps (H x W x 33 final_<name>.npy for the GAO evaluator).",
    [] {
        return inferOptions("grasp",
                            "Dense grasp inference (reference §5.8): each square's 33 grasp "
                            "probabilities painted over it and averaged. Writes float32 "
                            "final_<name>.npy, H x W x 33, at the input's size.",
                            "80 on 40x40");
    },
    [](const Args& a, CommandContext& c) { return runInfer(ml::HeatmapKind::Grasp, a, c); },
    true,
}};

const CommandRegistration inferAffordanceCommand{{
    "infer affordance",
    "Affordance maps: ROI x grasp per pixel (H x W x 33 final_<name>.npy).",
    [] {
        return inferOptions("affordance",
                            "Affordances (reference §5.8): the ROI map times each grasp map, "
                            "from one network pass over the multi-scale grid.",
                            "30,50,80 on 80x50");
    },
    [](const Args& a, CommandContext& c) { return runInfer(ml::HeatmapKind::Affordance, a, c); },
    true,
}};

} // namespace

std::vector<ProjectInferFrame> projectInferFrames(db::Project& project, const std::string& video,
                                                  const std::string& frames)
{
    db::VideoRepository videos(project.connection());
    std::vector<db::VideoRecord> selected;
    if (!video.empty()) {
        std::optional<db::VideoRecord> v = videos.findByCode(video);
        if (!v)
            throw core::InvalidArgument("--video",
                                        core::str("no video ", video, " in the project"));
        selected.push_back(std::move(*v));
    } else {
        selected = videos.list();
    }
    const std::vector<std::int64_t> indices = asUsage([&] { return parseFrameList(frames); });
    std::vector<ProjectInferFrame> out;
    for (const db::VideoRecord& v : selected)
        for (const std::int64_t index : indices) {
            if (index >= v.frameCount) {
                if (!video.empty())
                    throw core::InvalidArgument("--frames",
                                                core::str("frame ", index, " is beyond the ",
                                                          v.frameCount, " frames of ", v.code));
                break; // every video: the list applies up to each one's length
            }
            out.push_back(
                {core::roiFrameName(v.code, index), v.code, index, project.resolvePath(v.path)});
        }
    return out;
}

std::vector<fs::path> inferOutputs(const json& settings, const fs::path& out,
                                   const std::string& name)
{
    if (settings.value("kind", "") != "roi")
        return {out / ("final_" + name + ".npy")};
    std::vector<fs::path> files{out / ("final_" + name + ".png")};
    if (settings.value("npy", false))
        files.push_back(out / ("final_" + name + ".npy"));
    return files;
}

namespace {

// ---- demo ----------------------------------------------------------------------------------

/// A stand-in for GUN-71 (not available here): stylised hand crops of four of GAO's grasps,
/// each class a different finger arrangement around a different object shape. Only there to
/// run the grasp pipeline end to end.
void writeSyntheticGun71(const fs::path& dir, int perClass, std::uint64_t seed)
{
    const std::vector<std::string> classes{"G01", "G03", "G11", "G28"};
    cv::RNG rng(seed + 17);
    for (std::size_t c = 0; c < classes.size(); ++c) {
        fs::create_directories(dir / classes[c]);
        for (int i = 0; i < perClass; ++i) {
            cv::Mat img(128, 128, CV_8UC3,
                        cv::Scalar(rng.uniform(40, 90), rng.uniform(40, 90), rng.uniform(40, 90)));
            const cv::Scalar skin(rng.uniform(150, 200), rng.uniform(110, 150),
                                  rng.uniform(90, 120));
            const cv::Point centre(64 + rng.uniform(-8, 8), 64 + rng.uniform(-8, 8));
            if (c == 0 || c == 1) // a cylinder held by wrapped fingers
                cv::rectangle(img, {centre.x - 12 - 6 * int(c == 0), 10},
                              {centre.x + 12 + 6 * int(c == 0), 118}, cv::Scalar(60, 90, 200), -1);
            else // a ball held by spread fingers
                cv::circle(img, centre, c == 2 ? 34 : 22, cv::Scalar(200, 80, 60), -1);
            const int fingers = c == 3 ? 3 : 4;
            for (int f = 0; f < fingers; ++f) {
                const double a = (c < 2 ? 0.0 : -0.9) + f * (c < 2 ? 0.0 : 0.6);
                const cv::Point base(centre.x - 40, centre.y - 30 + 20 * f);
                const cv::Point tip = c < 2 ? cv::Point(centre.x + 20, base.y)
                                            : cv::Point(centre.x + int(40 * std::cos(a)),
                                                        centre.y + int(40 * std::sin(a)));
                cv::line(img, base, tip, skin, 9);
            }
            cv::ellipse(img, {centre.x - 45, centre.y}, {18, 30}, 0, 0, 360, skin, -1);
            cv::imwrite(
                (dir / classes[c] / core::str(classes[c], "S", 1 + i % 7, "Obj1Fr", i, ".jpg"))
                    .string(),
                img);
        }
    }
}

fs::path demoCheckpoint(const DemoContext& demo)
{
    return demo.outDir / "acp" / "acp.pth";
}

void demoTrainAcp(DemoContext& demo)
{
    db::DetectionRepository detections(demo.project.connection());
    db::VideoRepository videos(demo.project.connection());
    bool any = false;
    for (const db::VideoRecord& v : videos.list())
        any = any || detections.source(v.id).has_value();
    if (!any) {
        demo.summary.emplace_back("ACP", "skipped (no detections in the project)");
        return;
    }
    const fs::path dir = demo.outDir / "acp";
    fs::create_directories(dir);
    core::SubFeedback graspFeedback(demo.feedback, 0.0, 0.25, "GUN-71: ");
    writeSyntheticGun71(dir / "gun71", demo.fast ? 6 : 12, demo.seed);
    GraspTrainRequest grasp;
    grasp.gun71 = dir / "gun71";
    grasp.handTracks = demo.project.file();
    grasp.out = dir / "gun71.pth";
    grasp.config.epochs = demo.fast ? 1 : 3;
    grasp.config.batchesPerEpoch = demo.fast ? 2 : 6;
    grasp.config.batch = demo.fast ? 8 : 16;
    grasp.config.seed = demo.seed;
    grasp.config.snapshotEvery = 0;
    const json g = trainGraspRun(grasp, graspFeedback);

    core::SubFeedback acpFeedback(demo.feedback, 0.25, 1.0, "ACP: ");
    AcpTrainRequest request;
    request.project = demo.project.file();
    request.out = demoCheckpoint(demo);
    request.valFraction = 0;
    request.maxFrames = demo.fast ? 400 : 2000;
    ml::AcpTrainConfig& c = request.config;
    c.backbone = ml::ResNetDepth::ResNet18;
    c.epochs = demo.fast ? 2 : 6;
    c.itersPerEpoch = demo.fast ? 3 : 12;
    c.batch = demo.fast ? 8 : 24;
    c.lr = 3e-4;
    c.seed = demo.seed;
    c.graspModel = g["checkpoint"].get<std::string>();
    c.checkpointEvery = 0;
    const json r = trainAcpInProject(request, acpFeedback);
    const auto& losses = r["epoch_loss"];
    demo.summary.emplace_back(
        "GUN-71 (synthetic crops)",
        core::str(g["train_images"].get<int>() + g["validation_images"].get<int>(), " images, ",
                  g["hand_tracks"], " hand tracks for L_t"));
    demo.summary.emplace_back("ACP model",
                              core::str("resnet18, ", r["epochs"], " epochs x ", c.itersPerEpoch,
                                        " steps of ", c.batch, " on ", r["train_frames"],
                                        " frames, loss ", fixed(losses.front().get<double>(), 3),
                                        " -> ", fixed(losses.back().get<double>(), 3), ", ",
                                        fixed(r["images_per_second"].get<double>(), 1), " img/s"));
    demo.json["acp_train"] = r;
    demo.json["grasp_train"] = g;
}

/// The synthetic world's ROI-annotated frames of the project's videos: name -> mask file.
std::map<std::string, fs::path> synthRoiFrames(const DemoContext& demo)
{
    std::map<std::string, fs::path> out;
    const fs::path dir = demo.outDir / "synth" / "ground_truth" / "roi";
    if (!fs::is_directory(dir))
        return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string stem = e.path().stem().string();
        if (e.path().extension() == ".png" && stem.find("_o") == std::string::npos)
            out[stem] = e.path();
    }
    return out;
}

void demoInfer(DemoContext& demo)
{
    const fs::path checkpoint = demoCheckpoint(demo);
    if (!fs::exists(checkpoint)) {
        demo.summary.emplace_back("heatmaps", "skipped (no ACP model)");
        return;
    }
    db::VideoRepository videos(demo.project.connection());
    const std::map<std::string, fs::path> masks = synthRoiFrames(demo);
    const std::size_t wanted = demo.fast ? 2 : 6;
    InferRequest roi;
    roi.checkpoint = checkpoint;
    roi.out = demo.outDir / "heatmaps" / "roi";
    roi.grid =
        demo.fast ? ml::InferenceGrid{{40, 64}, 16, 9} : ml::InferenceGrid{{30, 50, 80}, 32, 18};
    roi.cacheDir = demo.project.dataDir() / "heatmaps";
    // Spread the frames over the videos: every k-th annotated frame.
    std::vector<std::pair<std::string, fs::path>> all(masks.begin(), masks.end());
    const std::size_t step = std::max<std::size_t>(1, all.size() / wanted);
    for (std::size_t i = 0; i < all.size() && roi.frames.size() < wanted; i += step) {
        const std::string& name = all[i].first;
        const std::optional<core::RoiFrameName> parsed = core::parseRoiFrameName(name);
        const std::optional<db::VideoRecord> video =
            parsed ? videos.findByCode(parsed->video) : std::nullopt;
        if (!video)
            continue;
        const std::int64_t index = parsed->frame - 1;
        roi.frames.push_back({name,
                              {},
                              demo.project.resolvePath(video->path),
                              index,
                              core::str(video->code, ":", index),
                              video->code});
    }
    if (roi.frames.empty()) {
        demo.summary.emplace_back("heatmaps", "skipped (no ROI-annotated frames)");
        return;
    }
    core::SubFeedback roiFeedback(demo.feedback, 0.0, 0.8, "ROI: ");
    const json roiResult = inferFrames(roi, roiFeedback);

    InferRequest grasp = roi;
    grasp.kind = ml::HeatmapKind::Grasp;
    grasp.out = demo.outDir / "heatmaps" / "grasp";
    grasp.grid = {{80}, 20, 12};
    grasp.frames.resize(1);
    core::SubFeedback graspFeedback(demo.feedback, 0.8, 1.0, "grasp: ");
    const json graspResult = inferFrames(grasp, graspFeedback);

    // EPIC-ROI-style AP (§6.3: 384x216, ACP's blur) against two maps that know nothing.
    core::ScoreHistogram acp, uniform, centre;
    for (const InferFrame& f : roi.frames) {
        const cv::Mat gt = core::readPng(masks.at(f.name));
        const cv::Mat pred = core::readPng(roi.out / ("final_" + f.name + ".png"));
        ml::poolRoiFrame(acp, gt, pred, ml::kAcpBlurRadius);
        ml::poolRoiFrame(uniform, gt, ml::uniformHeatmap(gt.size()), 0);
        ml::poolRoiFrame(centre, gt, ml::centreBiasHeatmap(gt.size()), 0);
    }
    const double apAcp = ml::roiAveragePrecision(acp), apUniform = ml::roiAveragePrecision(uniform),
                 apCentre = ml::roiAveragePrecision(centre);
    std::int64_t patches = 0;
    for (const json& f : roiResult["frames"])
        patches += f["patches"].get<std::int64_t>();
    demo.summary.emplace_back("ROI heatmaps",
                              core::str(roi.frames.size(), " frames, ", patches, " patches in ",
                                        core::formatDuration(roiResult["seconds"].get<double>()),
                                        " -> ", roi.out.string()));
    demo.summary.emplace_back(
        "grasp maps", core::str(graspResult["frames"].size(), " frame(s) -> ", grasp.out.string()));
    demo.summary.emplace_back("ROI AP (synthetic)",
                              core::str("ACP ", fixed(100 * apAcp, 1), ", centre bias ",
                                        fixed(100 * apCentre, 1), ", constant map ",
                                        fixed(100 * apUniform, 1),
                                        " (the trapezoid AP of any constant map is (1 + "
                                        "positive rate) / 2; ",
                                        roi.frames.size(), " frames seen in training)"));
    demo.json["heatmaps"] = {
        {"roi", roiResult},
        {"grasp", graspResult},
        {"roi_ap", {{"acp", apAcp}, {"centre_bias", apCentre}, {"uniform", apUniform}}}};
}

const DemoStageRegistration trainAcpStage{{600, "train ACP", demoTrainAcp}};
const DemoStageRegistration inferStage{{700, "infer heatmaps", demoInfer}};

} // namespace
} // namespace hp::app
