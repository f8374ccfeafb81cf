// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe demo`: builds a demo project from data the project generates itself and runs
// every pipeline stage that exists (each stage registers itself in app/cli/demo.h).
#include "app/cli/command.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "app/cli/orderedregistry.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "db/project.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <ostream>

namespace fs = std::filesystem;

namespace hp::app {
namespace {

std::vector<DemoStage>& stageList()
{
    static std::vector<DemoStage> stages;
    return stages;
}

constexpr const char* kMarker = ".handprobe-demo";

/// The demo folder is ours to rebuild only if it is new or was made by a previous demo.
void prepareFolder(const fs::path& dir)
{
    if (fs::exists(dir)) {
        if (!fs::is_directory(dir))
            throw core::FileError(dir, "exists and is not a folder");
        if (!fs::is_empty(dir) && !fs::exists(dir / kMarker))
            throw core::FileError(dir, "is not empty and was not made by `handprobe demo`; "
                                       "choose another --out");
        for (const auto& entry : fs::directory_iterator(dir))
            fs::remove_all(entry.path());
    }
    fs::create_directories(dir);
    core::writeFileAtomic(dir / kMarker, "made by handprobe demo; safe to delete\n");
}

int runDemo(const Args& args, CommandContext& ctx)
{
    const fs::path dir = fs::absolute(args.value("out"));
    prepareFolder(dir);
    db::Project project = db::Project::create(dir / "demo.handprobe", "HandProbe demo");
    DemoContext demo{dir, project, ctx.feedback, ctx, 0, false, {}, {}};
    demo.seed = std::uint64_t(args.intValue("seed"));
    demo.fast = args.has("fast");

    const auto& stages = demoStages();
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json timings = nlohmann::json::object();
    for (std::size_t i = 0; i < stages.size(); ++i) {
        const DemoStage& stage = stages[i];
        ctx.feedback.throwIfCanceled();
        ctx.feedback.message(core::LogLevel::Info,
                             core::str("[", i + 1, "/", stages.size(), "] ", stage.name));
        const auto t0 = std::chrono::steady_clock::now();
        core::SubFeedback sub(ctx.feedback, 0.0, 1.0, stage.name);
        DemoContext stageContext{demo.outDir, project, sub, ctx, demo.seed, demo.fast, {}, {}};
        stage.run(stageContext);
        demo.summary.insert(demo.summary.end(), stageContext.summary.begin(),
                            stageContext.summary.end());
        for (auto& [key, value] : stageContext.json.items())
            demo.json[key] = value;
        timings[stage.name] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const db::ProjectInfo info = project.info();
    ctx.feedback.finishLine();

    if (ctx.json) {
        demo.json["project"] = project.file().string();
        demo.json["seconds"] = seconds;
        demo.json["stage_seconds"] = timings;
        ctx.printJson(demo.json);
        return 0;
    }
    ctx.out << "HandProbe demo: " << project.file().string() << "\n";
    std::size_t width = 0;
    for (const auto& [label, value] : demo.summary)
        width = std::max(width, label.size());
    for (const auto& [label, value] : demo.summary)
        ctx.out << "  " << std::left << std::setw(int(width) + 2) << label << value << "\n";
    ctx.out << "  project: " << info.videos << " videos, " << info.frames << " frames, "
            << info.objectTracks << " object tracks, " << info.models << " models ("
            << stages.size() << " stages in " << core::formatDuration(seconds) << ")\n"
            << "Open it with: handprobe gui --project " << project.file().string() << "\n";
    return 0;
}

const CommandRegistration demo{{
    "demo",
    "Build a demo project from generated data and run every pipeline stage.",
    [] {
        return CommandLine("demo",
                           "Generate a synthetic egocentric world, import it into a new project "
                           "and run every pipeline stage on it (mining, training, heatmaps, "
                           "evaluation), printing a short summary. Rebuilds --out if a previous "
                           "demo made it.")
            .option("out", "DIR", "Demo folder; the project is DIR/demo.handprobe.",
                    "handprobe-demo")
            .option("seed", "N", "Seed for the generated data and training.", "0")
            .flag("fast", "Smallest settings that still run every stage (for tests).");
    },
    runDemo,
    true,
}};

} // namespace

DemoStageRegistration::DemoStageRegistration(DemoStage stage)
{
    insertByOrder(stageList(), std::move(stage));
}

const std::vector<DemoStage>& demoStages()
{
    return stageList();
}

} // namespace hp::app
