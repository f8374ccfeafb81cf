// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe merge-shards`: joins the parts of a sharded batch run (`--shard K/N` of embed,
// infer, eval roi|gao and mine) and checks that together they cover the whole job exactly once.
#include "app/cli/command.h"
#include "app/cli/commands/acpcommands.h"
#include "app/cli/commands/embeddingfiles.h"
#include "app/cli/commands/evalcommands.h"
#include "app/cli/commands/shardparts.h"
#include "app/cli/consolefeedback.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "db/detectionrepository.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <ostream>
#include <set>
#include <tuple>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::app {
namespace {

/// A part as read: its output file, its manifest and its shard.
struct Part {
    fs::path file;
    json manifest;
    core::Shard shard;
};

/// --shards N, or 0 when not given.
int shardCount(const Args& args)
{
    if (!args.has("shards"))
        return 0;
    const long long n = args.intValue("shards");
    if (n < 1 || n > 100000)
        throw UsageError(core::str("--shards: expected 1..100000, not ", n));
    return int(n);
}

/// The part of N that owns `key`.
core::Shard shardOf(std::string_view key, int count)
{
    for (int k = 1; k < count; ++k)
        if (core::Shard{k, count}.contains(key))
            return {k, count};
    return {count, count};
}

/// The part files: the PART arguments, or BASE's N part names (BASE as given to the shards).
std::vector<fs::path> partFiles(const Args& args, const fs::path& base, int count)
{
    std::vector<fs::path> files;
    for (const std::string& p : args.positionals())
        files.emplace_back(p);
    if (!files.empty())
        return files;
    if (base.empty() || count < 1)
        throw UsageError("name the parts (PART...), or give --shards N and the file the shards "
                         "were given (--out for embed, --base for eval)");
    for (int k = 1; k <= count; ++k)
        files.push_back(shardedPath(base, {k, count}));
    return files;
}

/// Reads the parts' manifests (`manifestOf(file)`) and checks that they are the N parts of
/// one job: the same N (and --shards N when given), every K exactly once.
std::vector<Part> readParts(const std::vector<fs::path>& files, std::string_view kind, int count,
                            const std::function<fs::path(const fs::path&)>& manifestOf)
{
    std::vector<Part> parts;
    for (const fs::path& file : files) {
        Part p{file, {}, {}};
        p.manifest = readPartManifest(manifestOf(file), kind, p.shard);
        parts.push_back(std::move(p));
    }
    const int n = count ? count : parts.front().shard.count;
    std::map<int, const Part*> byIndex;
    for (const Part& p : parts) {
        if (p.shard.count != n)
            throw core::FileError(p.file, core::str("is part ", p.shard.text(), ", not of ", n,
                                                    " parts like ", parts.front().file.string()));
        const auto [at, added] = byIndex.emplace(p.shard.index, &p);
        if (!added)
            throw core::FileError(p.file, core::str("is part ", p.shard.text(), " again (so is ",
                                                    at->second->file.string(), ")"));
    }
    std::vector<std::string> missing;
    for (int k = 1; k <= n; ++k)
        if (!byIndex.count(k))
            missing.push_back(core::str(k, "/", n));
    if (!missing.empty())
        throw core::Error(core::str("missing part(s) ", core::join(missing, ", "), " of ", n));
    std::sort(parts.begin(), parts.end(),
              [](const Part& a, const Part& b) { return a.shard.index < b.shard.index; });
    return parts;
}

/// The manifest without what differs between the parts of one job.
json jobSettings(json manifest, std::initializer_list<const char*> perPart)
{
    for (const char* key : perPart)
        manifest.erase(key);
    return manifest;
}

void requireSameSettings(const std::vector<Part>& parts, std::initializer_list<const char*> perPart,
                         std::string_view what)
{
    const json first = jobSettings(parts.front().manifest, perPart);
    for (const Part& p : parts)
        if (jobSettings(p.manifest, perPart) != first)
            throw core::FileError(p.file, core::str("was made with other ", what, " than ",
                                                    parts.front().file.string()));
}

/// Prints the problems (one per line on stderr, or as JSON) and returns the exit code.
int report(CommandContext& ctx, const std::vector<std::string>& problems, json result,
           const std::string& done)
{
    result["complete"] = problems.empty();
    result["problems"] = problems;
    if (ctx.json)
        ctx.printJson(result);
    else if (problems.empty())
        ctx.out << done << "\n";
    for (const std::string& p : problems)
        ctx.err << p << "\n";
    return problems.empty() ? 0 : 1;
}

// ---- embed ---------------------------------------------------------------------------------

/// The row order of an unsharded `embed`: strips by name, crops in strip order (folder
/// images by name).
auto rowKey(const EmbeddingIndexRow& r)
{
    return std::tie(r.track, r.sample, r.id);
}

int mergeEmbed(const Args& args, CommandContext& ctx)
{
    if (!args.has("out"))
        throw UsageError("--kind embed needs --out X.npy");
    const fs::path out = fs::absolute(args.value("out"));
    const std::vector<Part> parts =
        readParts(partFiles(args, out, shardCount(args)), "embed", shardCount(args),
                  [](const fs::path& f) { return partManifestPath(f); });
    requireSameSettings(parts, {"shard", "rows", "videos"}, "embedding settings or checkpoint");

    struct Row {
        const EmbeddingIndexRow* index;
        const float* values;
    };
    std::vector<Embeddings> embeddings;
    embeddings.reserve(parts.size());
    std::map<std::string, const Part*> owner; // row id -> part
    std::map<std::string, const Part*> videoOwner;
    const int dim = parts.front().manifest.value("dim", 0);
    for (const Part& p : parts) {
        ctx.feedback.throwIfCanceled();
        embeddings.push_back(readEmbeddings(p.file));
        const Embeddings& e = embeddings.back();
        if (e.dim != dim || std::int64_t(e.index.size()) != e.rows ||
            e.rows != p.manifest.value("rows", std::int64_t(-1)))
            throw core::FileError(p.file, core::str("holds ", e.rows, " x ", e.dim,
                                                    " embeddings, its manifest says ",
                                                    p.manifest.value("rows", 0), " x ", dim));
        const bool images = p.manifest.contains("images");
        for (const EmbeddingIndexRow& r : e.index) {
            if (!p.shard.contains(images ? r.id : r.video))
                throw core::FileError(p.file,
                                      core::str("row ", r.id, " is not of part ", p.shard.text()));
            const auto [at, added] = owner.emplace(r.id, &p);
            if (!added)
                throw core::FileError(p.file, core::str("overlaps ", at->second->file.string(),
                                                        ": both hold row ", r.id));
        }
        for (const json& v : p.manifest.value("videos", json::array())) {
            const auto [at, added] = videoOwner.emplace(v.get<std::string>(), &p);
            if (!added)
                throw core::FileError(p.file,
                                      core::str("overlaps ", at->second->file.string(),
                                                ": both embedded video ", v.get<std::string>()));
        }
    }

    std::vector<std::string> problems;
    if (args.has("project")) {
        db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
        std::set<std::string> known;
        for (const db::VideoRecord& v : db::VideoRepository(project.connection()).list()) {
            known.insert(v.code);
            if (!videoOwner.count(v.code))
                problems.push_back(core::str("video ", v.code, " is in no part (it is part ",
                                             shardOf(v.code, int(parts.size())).text(), "'s)"));
        }
        for (const auto& [video, part] : videoOwner)
            if (!known.count(video))
                problems.push_back(core::str("video ", video, " of ", part->file.string(),
                                             " is not in ", project.file().string()));
    }
    if (!problems.empty())
        return report(ctx, problems, {{"out", out.string()}}, "");

    std::vector<Row> rows;
    for (std::size_t p = 0; p < parts.size(); ++p) {
        const Embeddings& e = embeddings[p];
        const std::span<const float> values = e.values();
        for (std::size_t r = 0; r < e.index.size(); ++r)
            rows.push_back({&e.index[r], values.data() + r * std::size_t(dim)});
    }
    std::sort(rows.begin(), rows.end(),
              [](const Row& a, const Row& b) { return rowKey(*a.index) < rowKey(*b.index); });
    std::vector<EmbeddingIndexRow> index;
    index.reserve(rows.size());
    for (const Row& r : rows)
        index.push_back(*r.index);
    if (index.empty())
        throw core::Error("the parts hold no embeddings");
    // Rows go from the parts straight into the file: no merged copy of the matrix.
    EmbeddingFileWriter file(out, dim, index);
    for (const Row& r : rows)
        file.append({r.values, std::size_t(dim)});
    file.commit();
    return report(
        ctx, {},
        {{"out", out.string()},
         {"index", indexPath(out).string()},
         {"rows", index.size()},
         {"parts", parts.size()}},
        core::str("merged ", parts.size(), " parts: ", index.size(), " rows -> ", out.string()));
}

// ---- infer ---------------------------------------------------------------------------------

int mergeInfer(const Args& args, CommandContext& ctx)
{
    if (!args.has("out") || !args.has("project"))
        throw UsageError("--kind infer needs --project FILE and --out DIR (the infer folder)");
    const fs::path dir = fs::absolute(args.value("out"));
    int count = shardCount(args);
    std::vector<fs::path> files;
    for (const std::string& p : args.positionals())
        files.emplace_back(p);
    if (files.empty()) {
        // Every part manifest in the folder (of N parts when --shards N is given).
        std::error_code ec;
        const std::string stem = kInferManifest.stem().string() + ".shard";
        for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
            const std::string name = e.path().filename().string();
            if (core::startsWith(name, stem) && e.path().extension() == ".json")
                files.push_back(e.path());
        }
        if (ec)
            throw core::FileError(dir, ec.message());
        std::sort(files.begin(), files.end());
        if (count)
            std::erase_if(files, [&](const fs::path& f) {
                return !core::endsWith(f.stem().string(), core::str("of", count));
            });
        if (files.empty())
            throw core::FileError(dir, "holds no part manifest " + stem +
                                           "KofN.json of `infer "
                                           "--project --shard K/N`");
    }
    const std::vector<Part> parts =
        readParts(files, "infer", count, [](const fs::path& f) { return f; });
    for (const Part& p : parts)
        if (!p.manifest.contains("settings") || !p.manifest["settings"].is_object())
            throw core::FileError(p.file, "records no infer settings");
    requireSameSettings(parts, {"shard", "frame_names"}, "settings or checkpoint");

    db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
    const json& first = parts.front().manifest;
    const std::vector<ProjectInferFrame> expected =
        projectInferFrames(project, first.value("video", ""), first.value("frames", ""));
    std::vector<std::string> problems;
    std::size_t done = 0;
    for (const ProjectInferFrame& f : expected) {
        const auto outputs = inferOutputs(first["settings"], dir, f.name);
        const auto absent = std::find_if(outputs.begin(), outputs.end(), [](const fs::path& o) {
            std::error_code ec;
            return !fs::exists(o, ec);
        });
        if (absent == outputs.end()) {
            ++done;
            continue;
        }
        for (const Part& p : parts)
            if (p.shard.contains(f.name))
                problems.push_back(core::str("missing ", absent->filename().string(), " (part ",
                                             p.shard.text(), ")"));
    }
    return report(ctx, problems,
                  {{"out", dir.string()},
                   {"frames", expected.size()},
                   {"done", done},
                   {"parts", parts.size()}},
                  core::str("complete: ", done, " of ", expected.size(), " frames in ",
                            parts.size(), " parts -> ", dir.string()));
}

// ---- eval ----------------------------------------------------------------------------------

int mergeEval(const Args& args, CommandContext& ctx)
{
    const fs::path base = args.has("base") ? fs::absolute(args.value("base")) : fs::path();
    const std::vector<Part> parts =
        readParts(partFiles(args, base, shardCount(args)), "eval", shardCount(args),
                  [](const fs::path& f) { return f; });
    std::vector<EvalPart> evalParts;
    for (const Part& p : parts)
        evalParts.push_back({p.file, p.manifest});
    mergeEvalParts(evalParts, args, ctx);
    return 0;
}

// ---- mine ----------------------------------------------------------------------------------

int mergeMine(const Args& args, CommandContext& ctx)
{
    if (!args.has("project"))
        throw UsageError("--kind mine needs --project FILE");
    const int count = std::max(1, shardCount(args));
    std::vector<std::string> kinds{"objects", "hands", "acp-frames"};
    const std::string kind = args.value("mine-kind");
    if (kind != "all") {
        if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
            throw UsageError("--mine-kind: must be objects, hands, acp-frames or all, not '" +
                             kind + "'");
        kinds = {kind};
    }
    db::Project project = db::Project::open(args.value("project"), /*readOnly=*/true);
    db::Connection& c = project.connection();
    db::TrackRepository tracks(c);
    db::DetectionRepository detections(c);
    std::vector<std::string> problems;
    std::map<std::string, std::pair<std::string, std::string>> settings; // kind -> (video, json)
    long long videos = 0, mined = 0, noDetections = 0;
    for (const db::VideoRecord& v : db::VideoRepository(c).list()) {
        ++videos;
        const std::optional<db::DetectionSource> source = detections.source(v.id);
        if (!source) {
            ++noDetections; // `mine` skips these too
            continue;
        }
        const core::Shard shard = shardOf(v.code, count);
        bool ok = true;
        for (const std::string& k : kinds) {
            const std::optional<db::MiningRunRecord> run = tracks.run(v.id, k);
            std::string why;
            if (!run)
                why = "not mined";
            else if (run->finishedAt < source->importedAt)
                why = "mined before its detections were imported again";
            else if (const auto [at, added] = settings.emplace(k, std::pair{v.code, run->settings});
                     !added && at->second.second != run->settings)
                why = "mined with other settings than " + at->second.first;
            if (!why.empty()) {
                problems.push_back(
                    core::str(v.code, " ", k, ": ", why, " (part ", shard.text(), ")"));
                ok = false;
            }
        }
        mined += ok;
    }
    return report(ctx, problems,
                  {{"project", project.file().string()},
                   {"videos", videos},
                   {"mined", mined},
                   {"without_detections", noDetections}},
                  core::str("complete: ", mined, " of ", videos, " videos mined (",
                            core::join(kinds, ", "), ")",
                            noDetections ? core::str(", ", noDetections, " without detections")
                                         : std::string()));
}

int runMergeShards(const Args& args, CommandContext& ctx)
{
    const std::string kind = args.value("kind");
    ctx.feedback.setStage("merge-shards " + kind);
    if (kind == "embed")
        return mergeEmbed(args, ctx);
    if (kind == "infer")
        return mergeInfer(args, ctx);
    if (kind == "eval")
        return mergeEval(args, ctx);
    if (kind == "mine")
        return mergeMine(args, ctx);
    throw UsageError("--kind: must be embed, infer, eval or mine, not '" + kind + "'");
}

const CommandRegistration mergeShards{{
    "merge-shards",
    "Join the parts of a sharded run (--shard K/N) and check that they are complete.",
    [] {
        CommandLine line(
            "merge-shards",
            "Combine the N parts of a batch command run with --shard K/N (K = 1..N) and check "
            "that together they cover the job exactly once. Parts of different N, a part "
            "missing or given twice, overlapping parts (a row, frame or video twice) and parts "
            "made with different settings or checkpoints are errors naming the file; an "
            "incomplete job lists what is missing and exits 1.\n\n"
            "  embed: PART... are X.shardKofN.npy (or --out X.npy --shards N); writes X.npy + "
            "X.index.csv byte-identical to an unsharded `embed`; with --project every video "
            "must be in exactly one part.\n"
            "  infer: --project F --out DIR checks that every frame of the run recorded in "
            "DIR/handprobe-infer.shardKofN.json has its files.\n"
            "  eval:  PART... are the --partial files of `eval roi|gao --shard` (or --base FILE "
            "--shards N); prints and stores the exact metric of the unsharded run.\n"
            "  mine:  --project F checks that every video with detections was mined, with "
            "one set of settings (--shards N names each missing video's part).");
        line.required("kind", "KIND", "embed, infer, eval or mine.")
            .option("out", "FILE|DIR", "embed: the merged X.npy; infer: the infer folder.")
            .option("project", "FILE",
                    "embed, infer, mine: the project to check against; eval: also store the "
                    "result in it (eval_runs).")
            .option("shards", "N", "The job's N (default: that of the parts).")
            .option("base", "FILE", "eval: the --partial FILE the shards were given.")
            .option("mine-kind", "KIND", "mine: objects, hands, acp-frames or all.", "all")
            .positionals("PART", "The parts' files.", 0, -1);
        addEvalMergeOptions(line);
        line.epilog("Examples:\n"
                    "  handprobe merge-shards --kind embed --out emb.npy --shards 4 --project "
                    "kitchen.handprobe\n"
                    "  handprobe merge-shards --kind eval roi.shard*of4.json --json\n"
                    "  handprobe merge-shards --kind mine --project kitchen.handprobe --shards "
                    "4\n");
        return line;
    },
    runMergeShards,
    true,
}};

} // namespace
} // namespace hp::app
