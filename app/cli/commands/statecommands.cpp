// SPDX-License-Identifier: GPL-3.0-or-later
// State-sensitive features: `handprobe train states`, `embed`, `neighbours`, the linear-probe
// mode of `eval states`, and demo stages 400 (train) and 500 (embed and probe).
#include "app/cli/command.h"
#include "app/cli/commands/embeddingfiles.h"
#include "app/cli/commands/evalcommands.h"
#include "app/cli/commands/shardparts.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/cli/trainingjob.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/epic.h"
#include "core/io/npy.h"
#include "core/neighbours/cosineindex.h"
#include "core/neighbours/faissindex.h"
#include "db/project.h"
#include "db/videorepository.h"
#include "ml/embedding/cropembedding.h"
#include "ml/states/checkpoint.h"
#include "ml/states/embedder.h"
#include "ml/states/linearprobe.h"
#include "ml/states/statecrops.h"
#include "ml/states/strips.h"
#include "ml/states/trainer.h"
#include "widgets/neighbours/projectstrips.h"

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <ostream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

// ---- project data -------------------------------------------------------------------------

/// The disjoint participant split of the track datasets (reference §2.1).
std::string_view trackSplit(std::string_view participant)
{
    static const std::vector<std::string_view> validation{"P14", "P07", "P04"};
    static const std::vector<std::string_view> test{"P10", "P31", "P02", "P28", "P30", "P12",
                                                    "P24", "P15", "P19", "P20", "P16"};
    if (std::find(validation.begin(), validation.end(), participant) != validation.end())
        return "validation";
    if (std::find(test.begin(), test.end(), participant) != test.end())
        return "test";
    return "train"; // the train list, and participants the split does not name
}

ml::TrainData splitStrips(std::vector<ml::TrackStrip> strips)
{
    ml::TrainData data;
    for (auto& s : strips) {
        const std::string_view split = trackSplit(s.participant);
        if (split == "train")
            data.train.push_back(std::move(s));
        else if (split == "validation")
            data.validation.push_back(std::move(s));
    }
    return data;
}

// ---- train states -------------------------------------------------------------------------

/// Trains with the run recorded in the project (job row, loss curves, the final model's
/// `models` row); returns the result or rethrows after marking the job.
ml::TrainResult trainRecorded(db::Project& project, const ml::TrainConfig& config,
                              const fs::path& out, bool resume, core::Feedback& feedback)
{
    const ml::TrainData data = splitStrips(ui::projectStrips(project));
    std::optional<fs::path> from;
    if (resume) {
        from = ml::latestCheckpoint(out);
        if (!from)
            throw core::FileError(out, "--resume: no readable checkpoint of this run");
    }
    const std::string method(ml::methodName(config.method));
    JobScope job(project, "train-states", core::str("train ", method, " ", out.filename().string()),
                 jobConfig(config.toJson(), {{"out", out.string()}}));
    JobFeedback jobFeedback(feedback, job);
    JobRecorder recorder(project, job, "states", method, config.toJson(), ModelRows::FinalOnly);
    return recordJob(
        job, [&] { return ml::trainStates(config, data, out, from, recorder, jobFeedback); });
}

ml::TrainConfig trainConfig(const Args& args)
{
    ml::TrainConfig c;
    c.method = ml::parseStatesMethod(args.value("method"));
    c.depth = ml::parseResNetDepth(args.value("trunk"), "--trunk");
    c.epochs = int(args.intValue("epochs"));
    c.batch = int(args.intValue("batch"));
    c.imageSize = int(args.intValue("image-size"));
    c.lr = args.doubleValue("lr");
    c.seed = std::uint64_t(args.intValue("seed"));
    c.device = args.value("device");
    c.threads = int(args.intValue("threads"));
    c.workers = int(args.intValue("workers"));
    c.maxBatches = int(args.intValue("max-batches"));
    c.checkpointEvery = int(args.intValue("checkpoint-every"));
    c.keepEvery = int(args.intValue("keep-every"));
    if (args.has("init")) {
        c.init = fs::absolute(args.value("init")).string();
        ml::inspectResNetWeights(c.init); // fail before any work, naming the file
    }
    c.validate();
    return c;
}

int runTrainStates(const Args& args, CommandContext& ctx)
{
    const ml::TrainConfig config = trainConfig(args);
    db::Project project = db::Project::open(args.value("project"));
    const fs::path out = fs::absolute(args.value("out"));
    const ml::TrainResult r = trainRecorded(project, config, out, args.has("resume"), ctx.feedback);
    ctx.feedback.finishLine();
    const ml::CheckpointInfo info = ml::readCheckpointInfo(out);
    if (ctx.json) {
        json epochs = json::array();
        for (const auto& e : r.history)
            epochs.push_back({{"epoch", e.epoch + 1},
                              {"loss", e.trainLoss},
                              {"val_loss", e.validationLoss ? json(*e.validationLoss) : json()},
                              {"img_per_s", e.imagesPerSecond},
                              {"seconds", e.seconds}});
        ctx.printJson(
            {{"checkpoint", out.string()},
             {"method", ml::methodName(config.method)},
             {"epochs", r.epochs},
             {"steps", r.steps},
             {"resumed_from_epoch", r.resumedFromEpoch},
             {"history", epochs},
             {"final_loss", info.trainLoss.empty() ? json() : json(info.trainLoss.back())}});
        return 0;
    }
    ctx.out << "trained " << ml::methodName(config.method) << " for " << r.epochs << " epochs ("
            << r.steps << " steps) -> " << out.string() << "\n";
    if (!info.trainLoss.empty())
        ctx.out << "final loss " << info.trainLoss.back() << "\n";
    return 0;
}

const CommandRegistration trainStatesCommand{{
    "train states",
    "Pretrain state-sensitive features (TSC, TSC+OHC, SimCLR, TCN, SimCLR+TCN).",
    [] {
        return CommandLine("train states",
                           "Pretrain a ResNet trunk on the project's mined object-track strips "
                           "(reference.md §3) with one of the paper's methods. Tracks of the "
                           "disjoint split's train participants are trained on, validation "
                           "participants give a validation loss. Checkpoints alternate between "
                           "OUT.last-a/.last-b every --checkpoint-every epochs, snapshots "
                           "OUT.epoch-E every --keep-every epochs, and OUT at the end; the job "
                           "and its loss curve are stored in the project.")
            .required("method", "M", "tsc, tsc+ohc, simclr, tcn or simclr+tcn.")
            .required("project", "FILE", "The project with mined tracks.")
            .required("out", "CKPT", "The final checkpoint file.")
            .option("epochs", "N", "Epochs (reference: 200).", "200")
            .option("batch", "N", "Batch size (reference: 256).", "256")
            .option("image-size", "PX", "Input size of the network (reference: 128).", "128")
            .option("lr", "X", "Adam learning rate.", "1e-4")
            .option("seed", "K", "Seed of the initialisation, sampling and augmentation.", "0")
            .option("device", "cpu|cuda", "Where to train.", "cpu")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0")
            .option("workers", "N", "Loader threads building batches ahead of the step.", "1")
            .option("init", "FILE",
                    "A torchvision ResNet state dict (torch.save) for every "
                    "trunk, e.g. ImageNet weights; default: random init.")
            .option("trunk", "resnet18|resnet50", "The trunk architecture.", "resnet18")
            .option("max-batches", "N",
                    "num_batches: an epoch ends after batch N (0: the "
                    "method's 512, TCN 1024).",
                    "0")
            .option("checkpoint-every", "N",
                    "Epochs between validation and checkpoint (0: "
                    "10, TCN 1).",
                    "0")
            .option("keep-every", "N", "Epochs between kept snapshots (0: none).", "50")
            .flag("resume", "Continue from the newest readable checkpoint of OUT.")
            .epilog("Example:\n  handprobe train states --method tsc+ohc --project "
                    "kitchen.handprobe --out tsc-ohc.pt --epochs 20 --init resnet18.pth\n");
    },
    runTrainStates,
    true,
}};

// ---- embeddings files ---------------------------------------------------------------------

ml::EmbedderOptions embedderOptions(const Args& args)
{
    ml::EmbedderOptions o;
    o.layer = ml::parseEmbeddingLayer(args.value("layer"));
    o.network = ml::parseEmbeddingNetwork(args.value("network"));
    o.imageSize = int(args.intValue("image-size"));
    o.batch = int(args.intValue("batch"));
    o.device = args.value("device");
    o.threads = int(args.intValue("threads"));
    return o;
}

int runEmbed(const Args& args, CommandContext& ctx)
{
    if (args.has("project") == args.has("images"))
        throw UsageError("give exactly one of --project and --images");
    const core::Shard shard = shardOption(args);
    const ml::EmbedderOptions options = embedderOptions(args);
    ml::Embedder embedder = ml::Embedder::load(args.value("checkpoint"), options);
    const fs::path out = shardedPath(fs::absolute(args.value("out")), shard);
    // The part manifest: what `merge-shards --kind embed` checks the parts against.
    json part = {{"checkpoint", fs::absolute(args.value("checkpoint")).lexically_normal().string()},
                 {"model", embedder.describe()},
                 {"dim", embedder.dim()},
                 {"layer", args.value("layer")},
                 {"network", args.value("network")},
                 {"crops", args.value("crops")},
                 {"image_size", args.intValue("image-size")}};
    ctx.feedback.setStage("embed");
    // Rows stream into the file a batch at a time: memory holds one batch, not the matrix.
    std::vector<EmbeddingIndexRow> index;
    std::function<void(const ml::EmbeddingRowSink&)> embed;
    if (args.has("project")) {
        db::Project project = db::Project::open(args.value("project"));
        const bool hands = args.value("crops") == "hand" ||
                           (args.value("crops").empty() && args.value("network") == "hand");
        auto strips = ui::projectStrips(project);
        index = ml::stripCropIndex(strips, hands, shard);
        embed = [&, strips = std::move(strips), hands](const ml::EmbeddingRowSink& sink) {
            ml::embedStripCrops(embedder, options.batch, strips, hands, shard, sink, ctx.feedback);
        };
        json videos = json::array();
        for (const db::VideoRecord& v : db::VideoRepository(project.connection()).list())
            if (shard.contains(v.code))
                videos.push_back(v.code);
        part["project"] = project.file().string();
        part["videos"] = videos;
    } else {
        std::vector<fs::path> files = ml::listImageFiles(args.value("images"));
        std::erase_if(files,
                      [&](const fs::path& f) { return !shard.contains(f.filename().string()); });
        index = ml::imageFileIndex(files);
        embed = [&, files = std::move(files)](const ml::EmbeddingRowSink& sink) {
            ml::embedImageFiles(embedder, options.batch, files, sink, ctx.feedback);
        };
        part["images"] = fs::absolute(args.value("images")).lexically_normal().string();
    }
    // A shard may own no strip at all; the whole job must have some.
    if (index.empty() && shard.whole())
        throw core::Error("nothing to embed: the project has no track strips");
    EmbeddingFileWriter file(out, embedder.dim(), index);
    embed([&](std::span<const float> rows) { file.append(rows); });
    file.commit();
    if (!shard.whole()) {
        part["rows"] = index.size();
        writePartManifest(partManifestPath(out), "embed", shard, part);
    }
    ctx.feedback.finishLine();
    if (ctx.json) {
        ctx.printJson({{"embeddings", out.string()},
                       {"index", indexPath(out).string()},
                       {"rows", index.size()},
                       {"dim", embedder.dim()},
                       {"model", embedder.describe()},
                       {"shard", shard.text()}});
    } else {
        ctx.out << "embedded " << index.size() << " crops (" << embedder.dim() << "-d, "
                << embedder.describe() << ") -> " << out.string() << " + "
                << indexPath(out).filename().string() << "\n";
    }
    return 0;
}

CommandLine& embedderOptionLines(CommandLine& line)
{
    return line
        .option("image-size", "PX",
                "Network input size (0: the checkpoint's; 128 for a plain "
                "ResNet).",
                "0")
        .option("batch", "N", "Crops per forward pass.", "64")
        .option("device", "cpu|cuda", "Where to run.", "cpu")
        .option("threads", "N", "LibTorch threads (0: all cores).", "0");
}

const CommandRegistration embedCommand{{
    "embed",
    "Embed crops with a state-feature checkpoint or a torchvision ResNet.",
    [] {
        CommandLine line("embed",
                         "Embed the crops of the project's track strips (every crop of every "
                         "object strip, or of every hand strip) or the images of a folder (in "
                         "sorted name order) with a trained network, and write OUT.npy (rows x "
                         "dim float32) with the sidecar OUT.index.csv (row, id, track, video, "
                         "participant, sample). Crops are resized to the input size (unless "
                         "already at it), scaled to [0,1] and ImageNet-normalised.");
        line.required("checkpoint", "CKPT",
                      "A `train states` checkpoint, or a torchvision ResNet state dict "
                      "(trunk only).")
            .option("project", "FILE", "Embed the project's strip crops.")
            .option("images", "DIR", "Embed the .jpg/.png images of DIR.")
            .option("layer", "trunk|head",
                    "trunk: the 512-d ResNet output (the linear probe's); head: the "
                    "FeatureExtractor output (reference §8's neighbours).",
                    "trunk")
            .option("network", "object|hand",
                    "TSC+OHC: the object network φ_o or the hand "
                    "network φ_h.",
                    "object")
            .option("crops", "object|hand",
                    "Which strips of the project (default: those of "
                    "--network).")
            .required("out", "X.npy",
                      "Output embeddings. With --shard K/N (N > 1) the part goes to "
                      "X.shardKofN.npy (+ .index.csv, + .part.json for `merge-shards`).")
            .option("shard", "K/N",
                    "Embed only the crops of part K of N of the videos (a fixed split by video "
                    "id, or by file name with --images); `handprobe merge-shards --kind embed` "
                    "joins the N parts into the unsharded file.",
                    "1/1");
        embedderOptionLines(line).epilog(
            "Example:\n  handprobe embed --checkpoint tsc-ohc.pt --project kitchen.handprobe "
            "--layer head --out crops.npy\n");
        return line;
    },
    runEmbed,
    true,
}};

// ---- neighbours ---------------------------------------------------------------------------

/// Row `query` of `e`: a row number, or an id from its index.
std::int64_t resolveRow(const Embeddings& e, const std::string& query, const fs::path& file)
{
    for (std::size_t r = 0; r < e.index.size(); ++r)
        if (e.index[r].id == query)
            return std::int64_t(r);
    try {
        const std::int64_t row = core::parseInt(query, "--query");
        if (row >= 0 && row < e.rows)
            return row;
    } catch (const core::InvalidArgument&) {
    }
    throw core::InvalidArgument("--query",
                                core::str("'", core::printable(query), "' is neither an id in ",
                                          indexPath(file).filename().string(),
                                          " nor a row number below ", e.rows));
}

int runNeighbours(const Args& args, CommandContext& ctx)
{
    const bool useFaiss = args.has("faiss");
    if (useFaiss)
        core::requireFaiss(); // before reading a large file
    else if (args.has("faiss-parameters"))
        throw UsageError("--faiss-parameters needs --faiss");
    const fs::path file = args.value("embeddings");
    const Embeddings db = readEmbeddings(file);
    const fs::path queryFile =
        args.has("query-embeddings") ? fs::path(args.value("query-embeddings")) : file;
    const Embeddings queries =
        args.has("query-embeddings") ? readEmbeddings(queryFile) : Embeddings{};
    const Embeddings& q = args.has("query-embeddings") ? queries : db;
    if (q.dim != db.dim)
        throw core::InvalidArgument("--query-embeddings",
                                    core::str(q.dim, "-d queries for ", db.dim, "-d embeddings"));
    const std::int64_t queryRow = resolveRow(q, args.value("query"), queryFile);
    const int k = int(args.intValue("k"));
    if (k < 1)
        throw core::InvalidArgument("-k", "must be >= 1");

    // Exactly one of the two indexes; FAISS's is built (and trained) on every call, with its
    // parameters checked before the build (which says so on stderr and polls Ctrl+C).
    std::optional<core::CosineIndex> exact;
    std::unique_ptr<core::FaissIndex> faiss;
    const auto b0 = std::chrono::steady_clock::now();
    if (useFaiss) {
        faiss = std::make_unique<core::FaissIndex>(
            db.values(), db.rows, db.dim, args.value("faiss"), ctx.feedback,
            args.has("faiss-parameters") ? args.value("faiss-parameters") : std::string());
    } else {
        exact.emplace(db.values(), db.rows, db.dim);
    }
    const double buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();
    core::NeighbourQuery options;
    options.k = k;
    const bool sameFile = !args.has("query-embeddings");
    if (sameFile)
        options.excludeRow = queryRow;
    std::vector<std::int32_t> groups;
    const bool needGroups = args.has("one-per-video") || args.has("exclude-video");
    if (needGroups) {
        if (db.index.empty())
            throw core::FileError(indexPath(file), "is needed for --one-per-video and "
                                                   "--exclude-video (the videos of the rows)");
        std::map<std::string, std::int32_t> ids;
        for (const auto& row : db.index)
            groups.push_back(ids.emplace(row.video, std::int32_t(ids.size())).first->second);
        options.groups = groups;
        options.onePerGroup = args.has("one-per-video");
        if (args.has("exclude-video")) {
            const std::string video =
                q.index.empty() ? std::string() : q.index[std::size_t(queryRow)].video;
            const auto it = ids.find(video);
            options.excludeGroup = it == ids.end() ? -1 : it->second;
        }
    }
    const std::span<const float> query =
        q.values().subspan(std::size_t(queryRow) * q.dim, std::size_t(q.dim));
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<core::NeighbourHit> hits =
        faiss ? faiss->search(query, options) : exact->search(query, options);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    auto describe = [&](const core::NeighbourHit& h) {
        json j = {{"row", h.row}, {"score", h.score}};
        if (!db.index.empty()) {
            const auto& i = db.index[std::size_t(h.row)];
            j["id"] = i.id;
            j["track"] = i.track;
            j["video"] = i.video;
            j["participant"] = i.participant;
            if (i.sample >= 0)
                j["sample"] = i.sample;
        } else {
            j["id"] = std::to_string(h.row);
        }
        return j;
    };
    if (ctx.json) {
        json list = json::array();
        for (const auto& h : hits)
            list.push_back(describe(h));
        ctx.printJson(list);
        return 0;
    }
    ctx.out << "query row " << queryRow;
    if (!q.index.empty())
        ctx.out << " (" << q.index[std::size_t(queryRow)].id << ")";
    ctx.out << ": " << hits.size() << " neighbours of " << db.rows << " in " << std::setprecision(3)
            << ms << " ms";
    if (faiss)
        ctx.out << " (FAISS " << faiss->description() << ", built in " << buildSeconds << " s)";
    ctx.out << "\n";
    for (const auto& h : hits) {
        const json j = describe(h);
        ctx.out << "  " << std::setw(8) << h.row << "  " << std::fixed << std::setprecision(4)
                << h.score << "  " << j["id"].get<std::string>() << "\n"
                << std::defaultfloat;
    }
    return 0;
}

const CommandRegistration neighboursCommand{{
    "neighbours",
    "Cosine nearest neighbours of an embedding (object->object, hand->object).",
    [] {
        return CommandLine("neighbours",
                           "Rank the rows of an embeddings file by cosine similarity to a query "
                           "(reference.md §8), exactly (or through FAISS with --faiss). With "
                           "--one-per-video at most one result "
                           "per video; with --exclude-video the query's own video is left out "
                           "(the paper's figures use both). For hand->object, give the hand "
                           "embeddings as --query-embeddings.")
            .required("embeddings", "X.npy", "The database (from `handprobe embed`).")
            .required("query", "ID", "A row number or an id of the query's index.")
            .option("query-embeddings", "Q.npy", "Take the query from this file instead.")
            .option("k", "N", "Neighbours to return (-k or --k).", "10")
            .flag("one-per-video", "At most one result per video.")
            .flag("exclude-video", "Leave out the query's video.")
            .optionalValue("faiss", "KIND",
                           "Search with FAISS (when built in): flat is exact like the default "
                           "search but slower per query (prefer the default below millions of "
                           "rows); HNSW32, IVF1024,Flat, IVF256,PQ64, PCA128,HNSW32, ... are "
                           "approximate. The index is built on every call (Ctrl+C cancels): "
                           "flat and IVF take seconds; an HNSW build grows with rows x "
                           "efConstruction and is far slower on unstructured rows (512-d, 2 "
                           "cores: clustered rows like embeddings 20,000 in 6.5 CPU s, 61,000 "
                           "in 21 CPU s; random rows 20,000 in 47 CPU s, 61,000 over 400 s "
                           "wall; docs/states.md).",
                           "flat")
            .option("faiss-parameters", "P",
                    "FAISS parameters, comma-separated: efConstruction=N (HNSW build beam, "
                    "default 40, 1-4096; the build time grows about linearly with it), "
                    "efSearch=N (HNSW, default 128), nprobe=N (IVF, default lists/16).")
            .epilog("Example:\n  handprobe neighbours --embeddings crops.npy --query "
                    "P01_01_01_3_0/4 -k 10 --one-per-video --exclude-video --json\n");
    },
    runNeighbours,
    true,
}};

// ---- eval states: the linear probe -----------------------------------------------------------

ml::ProbeSplit probeSplit(const std::string& split, const fs::path& csv)
{
    if (split == "train")
        return ml::ProbeSplit::Train;
    if (split == "validation")
        return ml::ProbeSplit::Validation;
    if (split == "test")
        return ml::ProbeSplit::Test;
    throw core::FileError(csv, "unknown split '" + core::printable(split) + "'");
}

core::StateSet stateSet(const std::string& text, const fs::path& csv)
{
    core::StateSet set = 0;
    for (const std::string& name : core::split(text, ',')) {
        const auto state = core::parseStateName(core::trim(name));
        if (!state)
            throw core::FileError(csv, "unknown state '" + core::printable(name) + "'");
        set |= core::stateBit(*state);
    }
    return set;
}

/// Features of every labelled crop (one row per distinct file) and the probe samples.
struct ProbeInputs {
    std::vector<float> features;
    int dim = 0;
    std::vector<ml::ProbeSample> samples;
    std::string model;
};

ProbeInputs probeInputs(const Args& args, CommandContext& ctx)
{
    const fs::path labels = args.value("labels");
    const std::vector<core::EpicStatesRow> rows = core::readEpicStatesCsv(labels);
    std::vector<std::string> files;
    std::map<std::string, std::int64_t> fileRow;
    for (const auto& r : rows)
        if (fileRow.emplace(r.file, std::int64_t(files.size())).second)
            files.push_back(r.file);
    ProbeInputs in;
    if (args.has("features")) {
        const fs::path file = args.value("features");
        Embeddings e = readEmbeddings(file);
        if (e.index.empty())
            throw core::FileError(indexPath(file), "is needed to match the crops to the rows");
        std::map<std::string, std::int64_t> byId;
        for (std::size_t r = 0; r < e.index.size(); ++r)
            byId.emplace(e.index[r].id, std::int64_t(r));
        in.dim = e.dim;
        in.features.resize(files.size() * std::size_t(e.dim));
        const auto values = e.values();
        for (std::size_t f = 0; f < files.size(); ++f) {
            const auto it = byId.find(files[f]);
            if (it == byId.end())
                throw core::FileError(indexPath(file), "has no row for crop " + files[f]);
            std::copy_n(values.begin() + it->second * e.dim, e.dim,
                        in.features.begin() + std::ptrdiff_t(f) * e.dim);
        }
        in.model = "features " + file.string();
    } else {
        if (!args.has("crops"))
            throw UsageError("--checkpoint and --random-init need --crops DIR");
        ml::EmbedderOptions options;
        options.imageSize = int(args.intValue("image-size"));
        options.threads = int(args.intValue("threads"));
        options.device = args.value("device");
        ml::Embedder embedder =
            args.has("random-init")
                ? ml::Embedder::randomTrunk(ml::parseResNetDepth(args.value("trunk"), "--trunk"),
                                            std::uint64_t(args.intValue("seed")), options)
                : ml::Embedder::load(args.value("checkpoint"), options);
        const fs::path dir = args.value("crops");
        std::vector<fs::path> paths;
        for (const auto& f : files)
            paths.push_back(core::resolveInside(dir, f));
        ctx.feedback.setStage("embed crops");
        ml::embedImageFiles(
            embedder, options.batch, paths,
            [&](std::span<const float> rows) {
                in.features.insert(in.features.end(), rows.begin(), rows.end());
            },
            ctx.feedback);
        in.dim = embedder.dim();
        in.model = embedder.describe();
    }
    for (const auto& r : rows)
        in.samples.push_back(
            {fileRow.at(r.file), r.object, stateSet(r.state, labels), probeSplit(r.split, labels)});
    return in;
}

StatesEvalResult runProbeMode(const Args& args, CommandContext& ctx)
{
    const ProbeInputs in = probeInputs(args, ctx);
    ml::ProbeConfig config;
    config.setting = ml::parseProbeSetting(args.value("setting"));
    config.percent = args.doubleValue("percent");
    config.runs = int(args.intValue("runs"));
    config.epochs = int(args.intValue("probe-epochs"));
    config.threads = int(args.intValue("threads"));
    ctx.feedback.setStage("linear probe");
    const ml::ProbeResult probe =
        ml::runLinearProbe(in.features, in.dim, in.samples, config, ctx.feedback);
    const bool test = args.value("split") != "val";
    StatesEvalResult r;
    r.report.split = test ? "test" : "val";
    r.report.samples = test ? probe.testSamples : probe.validationSamples;
    r.report.result = test ? probe.meanTest : probe.meanValidation;
    json runs = json::array();
    for (const auto& run : probe.runs)
        runs.push_back({{"seed", run.seed},
                        {"best_epoch", run.bestEpoch},
                        {"train_examples", run.trainExamples},
                        {"val_mAP", run.validation.mAP.value_or(NAN)},
                        {"test_mAP", run.test.mAP.value_or(NAN)}});
    r.extra = {{"probe",
                {{"model", in.model},
                 {"setting", ml::probeSettingName(config.setting)},
                 {"percent", config.percent},
                 {"runs", runs},
                 {"train_samples", probe.trainSamples},
                 {"val_mAP", probe.meanValidation.mAP.value_or(NAN)}}}};
    r.note = core::str("linear probe on ", in.model, ": mean of ", config.runs, " runs (",
                       ml::probeSettingName(config.setting), ", ", config.percent,
                       " %), best validation epoch each");
    return r;
}

const StatesEvalModeRegistration probeMode{{
    1,
    "--checkpoint/--features",
    [](CommandLine& line) {
        line.option("checkpoint", "CKPT",
                    "Linear probe on this trunk (a `train states` "
                    "checkpoint or a torchvision ResNet state dict).")
            .option("features", "X.npy",
                    "Linear probe on precomputed trunk features whose "
                    "index ids are the crop file names.")
            .flag("random-init", "Linear probe on a randomly initialised trunk (baseline).")
            .option("crops", "DIR", "The crop images named in the CSV's file column.")
            .option("setting", "all|novel", "Objects to train and evaluate on.", "all")
            .option("percent", "P", "Training data per class: 100 or 12.5.", "100")
            .option("runs", "N", "Linear-probe seeds 0..N-1, averaged.", "5")
            .option("probe-epochs", "N", "Epochs per run (reference: 25).", "25")
            .option("image-size", "PX", "Input size for --checkpoint (0: the checkpoint's).", "0")
            .option("trunk", "resnet18|resnet50", "Architecture for --random-init.", "resnet18")
            .option("seed", "K", "Seed for --random-init.", "0")
            .option("device", "cpu|cuda", "Where to embed.", "cpu")
            .option("threads", "N", "LibTorch threads (0: all cores).", "0");
    },
    [](const Args& args) {
        return args.has("checkpoint") || args.has("features") || args.has("random-init");
    },
    runProbeMode,
}};

// ---- states crops --------------------------------------------------------------------------

/// The files of the project's videos, by video id.
std::function<fs::path(const std::string&)> projectVideoPaths(db::Project& project)
{
    db::VideoRepository videos(project.connection());
    auto paths = std::make_shared<std::map<std::string, fs::path>>();
    for (const auto& v : videos.list())
        (*paths)[v.code] = project.resolvePath(v.path);
    return [paths](const std::string& video) {
        const auto it = paths->find(video);
        if (it == paths->end())
            throw core::InvalidArgument("--labels", "video " + video + " is not in the project");
        return it->second;
    };
}

int runStateCrops(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::open(args.value("project"));
    const fs::path out = fs::absolute(args.value("out"));
    const int size = int(args.intValue("size"));
    if (size < 32 || size > 1024)
        throw core::InvalidArgument("--size", "must be 32..1024 pixels");
    ctx.feedback.setStage("crops");
    const ml::StateCropsSummary s = ml::writeStateCrops(
        ml::readSynthStateLabels(args.value("labels")), projectVideoPaths(project), out / "crops",
        out / "labels.csv", size, ctx.feedback);
    ctx.feedback.finishLine();
    if (ctx.json) {
        ctx.printJson({{"crops", s.crops},
                       {"train", s.train},
                       {"validation", s.validation},
                       {"test", s.test},
                       {"unassigned", s.unassigned},
                       {"labels", (out / "labels.csv").string()},
                       {"dir", (out / "crops").string()}});
    } else {
        ctx.out << "wrote " << s.crops << " crops (" << s.train << " train, " << s.validation
                << " validation, " << s.test << " test; " << s.unassigned
                << " of participants outside the EPIC-STATES split skipped) to "
                << (out / "crops").string() << " and " << (out / "labels.csv").string() << "\n";
    }
    return 0;
}

const CommandRegistration stateCropsCommand{{
    "states crops",
    "Cut EPIC-STATES-style crops from labelled boxes on the project's videos.",
    [] {
        return CommandLine("states crops",
                           "Cut one crop per labelled object box (a square of 1.2 x the box's "
                           "larger side about its centre, clipped, resized with Lanczos, as "
                           "EPIC-STATES, reference.md §4.1) from the project's videos and write "
                           "OUT/crops/*.jpg and OUT/labels.csv in the epic-states-annotations.csv "
                           "format, split by the EPIC-STATES participant lists, for `eval "
                           "states`. The labels are a CSV like the synthetic world's "
                           "ground_truth/states.csv (video_id, participant_id, frame (0-based), "
                           "object, state, left, top, right, bottom normalised).")
            .required("labels", "CSV", "The labelled boxes.")
            .required("project", "FILE", "The project whose videos the boxes are on.")
            .required("out", "DIR", "Output folder.")
            .option("size", "PX", "Crop size (EPIC-STATES: 256).", "256")
            .epilog("Example:\n  handprobe states crops --labels world/ground_truth/states.csv "
                    "--project kitchen.handprobe --out states --json\n");
    },
    runStateCrops,
    true,
}};

// ---- demo stages ----------------------------------------------------------------------------

fs::path demoCheckpoint(const DemoContext& demo)
{
    return demo.outDir / "states" / "tsc-ohc.pt";
}

std::string percentText(const json& value)
{
    return value.is_number() ? core::str(std::round(value.get<double>() * 1000) / 10, " %")
                             : std::string("n/a");
}

/// Stage 400: a short TSC+OHC run on the demo project's strips, with the headless command.
void demoTrainStates(DemoContext& demo)
{
    const int epochs = demo.fast ? 1 : 6;
    const json r = runSubcommand({"train",
                                  "states",
                                  "--method",
                                  "tsc+ohc",
                                  "--project",
                                  demo.project.file().string(),
                                  "--out",
                                  demoCheckpoint(demo).string(),
                                  "--epochs",
                                  std::to_string(epochs),
                                  "--batch",
                                  demo.fast ? "8" : "32",
                                  "--image-size",
                                  demo.fast ? "64" : "96",
                                  "--lr",
                                  "3e-4",
                                  "--seed",
                                  std::to_string(demo.seed),
                                  "--checkpoint-every",
                                  std::to_string(epochs),
                                  "--keep-every",
                                  "0"},
                                 demo.cli);
    double rate = 0, seconds = 0;
    for (const auto& e : r["history"]) {
        rate += e["img_per_s"].get<double>() / double(r["history"].size());
        seconds += e["seconds"].get<double>();
    }
    const auto& history = r["history"];
    demo.summary.emplace_back(
        "state features",
        core::str("TSC+OHC ", r["epochs"].get<int>(), " epochs, ", r["steps"].get<int>(),
                  " steps, loss ", std::round(history.front()["loss"].get<double>() * 100) / 100,
                  " -> ", std::round(history.back()["loss"].get<double>() * 100) / 100, ", ",
                  std::lround(rate), " img/s (", core::formatDuration(seconds), ")"));
    demo.json["train_states"] = r;
}

/// Stage 500: EPIC-STATES-style crops of the synthetic world's labelled boxes, the linear
/// probe on the trained trunk and on the same trunk at random init (test participants), and
/// the FeatureExtractor embeddings of every strip crop for `handprobe neighbours`.
void demoProbe(DemoContext& demo)
{
    const std::string project = demo.project.file().string();
    const fs::path states = demo.outDir / "states";
    const json crops =
        runSubcommand({"states", "crops", "--labels",
                       (demo.outDir / "synth" / "ground_truth" / "states.csv").string(),
                       "--project", project, "--out", states.string()},
                      demo.cli);
    json result = {{"crops", crops}};
    const std::vector<std::string> probe{"eval",           "states",
                                         "--labels",       (states / "labels.csv").string(),
                                         "--split",        "test",
                                         "--crops",        (states / "crops").string(),
                                         "--runs",         demo.fast ? "1" : "3",
                                         "--probe-epochs", demo.fast ? "5" : "25",
                                         "--project",      project};
    try {
        std::vector<std::string> trained = probe;
        trained.insert(trained.end(), {"--checkpoint", demoCheckpoint(demo).string()});
        std::vector<std::string> random = probe;
        random.insert(random.end(), {"--random-init", "--seed", std::to_string(demo.seed),
                                     "--image-size", demo.fast ? "64" : "96"});
        result["trained"] = runSubcommand(trained, demo.cli);
        result["random_init"] = runSubcommand(random, demo.cli);
        demo.summary.emplace_back("state probe mAP",
                                  core::str(percentText(result["trained"]["mAP"]), " TSC+OHC vs ",
                                            percentText(result["random_init"]["mAP"]),
                                            " random init (", crops["crops"].get<int>(),
                                            " synthetic crops, test participants)"));
    } catch (const core::Error& e) {
        // A world too small for all three EPIC-STATES splits: say so, do not fail the demo.
        demo.summary.emplace_back("state probe mAP", std::string("skipped: ") + e.what());
        result["skipped"] = e.what();
    }
    const fs::path embeddings = states / "crops-head.npy";
    result["embeddings"] =
        runSubcommand({"embed", "--checkpoint", demoCheckpoint(demo).string(), "--project", project,
                       "--layer", "head", "--out", embeddings.string()},
                      demo.cli);
    demo.summary.emplace_back("embeddings", core::str(result["embeddings"]["rows"].get<int>(),
                                                      " strip crops -> ", embeddings.string()));
    demo.json["probe_states"] = result;
}

const DemoStageRegistration trainStatesStage{{400, "train state features", demoTrainStates}};
const DemoStageRegistration probeStage{{500, "embed and probe states", demoProbe}};

} // namespace
} // namespace hp::app
