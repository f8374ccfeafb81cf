// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe project create|info|backup`, `handprobe check`.
#include "app/cli/command.h"
#include "app/cli/consolefeedback.h"
#include "db/project.h"

#include <nlohmann/json.hpp>

#include <ostream>

namespace hp::app {
namespace {

nlohmann::json infoJson(const db::Project& project, const db::ProjectInfo& i)
{
    return {
        {"file", project.file().string()},
        {"name", i.name},
        {"schema_version", i.schemaVersion},
        {"participants", i.participants},
        {"videos", i.videos},
        {"frames", i.frames},
        {"detection_frames", i.detectionFrames},
        {"detections", i.detections},
        {"object_tracks", i.objectTracks},
        {"hand_tracks", i.handTracks},
        {"track_segments", i.trackSegments},
        {"state_labels", i.stateLabels},
        {"roi_frames", i.roiFrames},
        {"roi_annotations", i.roiAnnotations},
        {"models", i.models},
        {"jobs", i.jobs},
        {"eval_runs", i.evalRuns},
    };
}

int createProject(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::create(args.positionals().at(0), args.value("name"));
    if (ctx.json)
        ctx.printJson(infoJson(project, project.info()));
    else
        ctx.out << "created " << project.file().string() << " (schema v"
                << project.info().schemaVersion << ")\n";
    return 0;
}

int showInfo(const Args& args, CommandContext& ctx)
{
    // Opened for writing so an older schema is migrated first; a write-protected project is
    // shown as it is.
    const std::filesystem::path file = args.positionals().at(0);
    db::Project project = db::Project::open(file, /*readOnly=*/!db::Project::isWritable(file));
    const db::ProjectInfo i = project.info();
    if (ctx.json) {
        ctx.printJson(infoJson(project, i));
        return 0;
    }
    ctx.out << "project          " << project.file().string() << "\n"
            << "name             " << i.name << "\n"
            << "schema version   " << i.schemaVersion << "\n"
            << "participants     " << i.participants << "\n"
            << "videos           " << i.videos << "\n"
            << "frames           " << i.frames << "\n"
            << "detection frames " << i.detectionFrames << "\n"
            << "detections       " << i.detections << "\n"
            << "object tracks    " << i.objectTracks << "\n"
            << "hand tracks      " << i.handTracks << "\n"
            << "track segments   " << i.trackSegments << "\n"
            << "state labels     " << i.stateLabels << "\n"
            << "ROI frames       " << i.roiFrames << "\n"
            << "ROI annotations  " << i.roiAnnotations << "\n"
            << "models           " << i.models << "\n"
            << "jobs             " << i.jobs << "\n"
            << "evaluation runs  " << i.evalRuns << "\n";
    return 0;
}

int backupProject(const Args& args, CommandContext& ctx)
{
    db::Project project = db::Project::open(args.positionals().at(0));
    const std::string target = args.value("out");
    project.backupTo(target, ctx.feedback);
    if (ctx.json)
        ctx.printJson({{"project", project.file().string()}, {"backup", target}});
    else
        ctx.out << "backed up " << project.file().string() << " to " << target << "\n";
    return 0;
}

int checkProject(const Args& args, CommandContext& ctx)
{
    // The quick open says whether it is a HandProbe project at all (and migrates an older
    // schema, as `project info` does); verify() then reads every page.
    const std::filesystem::path file = args.value("project");
    db::Project project =
        db::Project::open(file, /*readOnly=*/!db::Project::isWritable(file), db::OpenCheck::Quick);
    db::Project::verify(project.file(), ctx.feedback);
    if (ctx.json)
        ctx.printJson({{"project", project.file().string()}, {"ok", true}});
    else
        ctx.out << "ok: " << project.file().string() << " passed SQLite's integrity check\n";
    return 0;
}

const CommandRegistration create{{
    "project create",
    "Create an empty project file.",
    [] {
        return CommandLine("project create", "Create an empty HandProbe project file (SQLite).")
            .positionals("FILE.handprobe", "The project file to create; must not exist.", 1, 1)
            .option("name", "NAME", "Display name (default: the file name).");
    },
    createProject,
    true,
}};

const CommandRegistration info{{
    "project info",
    "Show what a project holds (counts and schema version).",
    [] {
        return CommandLine("project info",
                           "Open a project (checking its integrity and migrating an older schema) "
                           "and print its counts of videos, frames, detections, tracks, labels, "
                           "ROI annotations, models and jobs.")
            .positionals("FILE.handprobe", "The project file.", 1, 1);
    },
    showInfo,
    true,
}};

const CommandRegistration backup{{
    "project backup",
    "Copy a project safely while it is in use.",
    [] {
        return CommandLine("project backup",
                           "Copy a project with SQLite's online backup API: other programs may "
                           "keep reading and writing it; the copy is a consistent snapshot, "
                           "integrity-checked before it appears under its name.")
            .positionals("FILE.handprobe", "The project file.", 1, 1)
            .required("out", "BACKUP.handprobe", "The backup file to create (must not exist).");
    },
    backupProject,
    true,
}};

const CommandRegistration check{{
    "check",
    "Check a project file for damage (reads every page).",
    [] {
        return CommandLine("check",
                           "Run SQLite's full integrity check on a project file, the check the "
                           "GUI runs in the background after opening a project. Exits 1 with "
                           "one line naming the file and the first problem when it is damaged.")
            .required("project", "FILE.handprobe", "The project file.");
    },
    checkProject,
    true,
}};

} // namespace
} // namespace hp::app
