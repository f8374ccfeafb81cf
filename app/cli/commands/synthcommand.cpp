// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe synth`: the synthetic egocentric kitchen world (videos, HOA detections, ground
// truth), and the demo stage that makes the demo's data with it.
#include "app/cli/command.h"
#include "app/cli/consolefeedback.h"
#include "app/cli/demo.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/synth/worldgenerator.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iomanip>
#include <ostream>

namespace fs = std::filesystem;

namespace hp::app {
namespace {

/// The options as a config; a value out of range is a usage error (exit 2).
core::SynthConfig configFrom(const Args& args)
{
    core::SynthConfig config;
    try {
        config.participants = int(args.intValue("participants"));
        config.videosPerParticipant = int(args.intValue("videos-per-participant"));
        config.seconds = args.doubleValue("seconds");
        config.fps = core::parseFrameRate(args.value("fps"));
        core::parseVideoSize(args.value("size"), config.width, config.height);
        const long long seed = args.intValue("seed");
        if (seed < 0)
            throw core::InvalidArgument("--seed", core::str("must be 0 or more, not ", seed));
        config.seed = std::uint64_t(seed);
        config.contactDetector = args.has("contact-detector");
        if (args.has("roi-size"))
            core::parseVideoSize(args.value("roi-size"), config.roiWidth, config.roiHeight,
                                 "--roi-size");
        config.roiExtent = core::parseRoiExtent(args.value("roi-regions"));
        config.validate();
    } catch (const core::InvalidArgument& e) {
        throw UsageError(e.what());
    }
    return config;
}

int runSynth(const Args& args, CommandContext& ctx)
{
    const core::SynthConfig config = configFrom(args);
    const fs::path out = fs::absolute(args.value("out"));
    const auto start = std::chrono::steady_clock::now();
    const core::SynthSummary summary = core::generateWorld(config, out, ctx.feedback);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ctx.feedback.finishLine();

    const nlohmann::json manifest = nlohmann::json::parse(summary.manifest);
    if (ctx.json) {
        nlohmann::json result = manifest;
        result["out"] = out.string();
        result["elapsed_seconds"] = seconds;
        ctx.printJson(result);
        return 0;
    }
    const auto count = [&](const char* key) { return manifest.at(key).get<std::int64_t>(); };
    const std::vector<std::pair<std::string, std::string>> lines{
        {"videos", core::str(count("videos"), " (", config.participants, " participants x ",
                             config.videosPerParticipant, "), ", config.width, "x", config.height,
                             " at ", config.fps.label(), " fps")},
        {"frames", core::str(count("frames"))},
        {"detections", core::str(count("detections"), " (", count("hand_detections"), " hands, ",
                                 count("object_detections"), " objects)")},
        {"true tracks",
         core::str(count("true_tracks"), " object, ", count("true_hand_tracks"), " hand")},
        {"episodes", core::str(count("episodes"))},
        {"ROI frames", core::str(count("roi_frames"), " (", count("roi_masks"), " masks)")},
        {"state labels", core::str(count("state_labels"))},
        {"time",
         core::str(core::formatDuration(seconds), " (",
                   std::llround(double(summary.frames()) / std::max(seconds, 1e-9)), " frames/s)")},
    };
    ctx.out << "synthetic world: " << out.string() << "\n";
    for (const auto& [label, value] : lines)
        ctx.out << "  " << std::left << std::setw(14) << label << value << "\n";
    return 0;
}

const CommandRegistration synth{{
    "synth",
    "Generate a synthetic egocentric kitchen world with detections and ground truth.",
    [] {
        return CommandLine(
                   "synth",
                   "Generate synthetic egocentric kitchen videos in which two articulated hands "
                   "open drawers, cupboards and fridges, take lids off jars, cut vegetables and "
                   "move things, with HOA-style hand-object detections (the released pickle "
                   "format) and full ground truth: true hand and object boxes per frame, object "
                   "states, true tracks, ROI masks. Same seed, same world.")
            .required("out", "DIR",
                      "Output folder (new, empty, or an earlier synth world, which is replaced).")
            .option("participants", "N", "Participants (kitchens) P01.., 1..99.", "2")
            .option("videos-per-participant", "M", "Videos per participant, 1..99.", "2")
            .option("seconds", "S", "Length of each video in seconds, 1..600.", "20")
            .option("fps", "FPS", "Frame rate: 50 or 59.94 (60000/1001).", "50")
            .option("size", "WxH", "Video size: 456x256 or 1920x1080.", "456x256")
            .option("seed", "K", "Seed; the same seed gives the same world.", "0")
            .flag("contact-detector",
                  "Detector realism on contacted objects: an object a hand touches scores "
                  "0.85-0.98, as a hand-object contact detector scores it (default off).")
            .option("roi-size", "WxH",
                    "Also write each ROI-annotated frame as a still, ground_truth/roi/<name>.jpg, "
                    "with its masks at this size (456x256 or 1920x1080), as EPIC-ROI's "
                    "full-resolution stills are. Default: masks at the video size, no stills.")
            .option("roi-regions", "EXTENT",
                    "What the ROI masks mark: 'parts', the graspable parts (handles, knobs, "
                    "lids, rims) and whole vegetables; or 'objects', also the whole of every "
                    "portable object (jars, bottles, knives, spoons), as EPIC-ROI's object "
                    "categories do. Videos and detections are the same either way.",
                    "parts")
            .epilog("Writes videos/<PID>/<VID>.mp4, hand-objects/<PID>/<VID>.pkl, "
                    "EPIC_100_video_info.csv, ground_truth/ (per-video JSON, ROI masks, "
                    "states.csv) and manifest.json. See docs/synth.md.\n\n"
                    "Example:\n  handprobe synth --out world --participants 1 --seconds 10\n");
    },
    runSynth,
    true,
}};

/// Demo stage 100: the demo's data, in <demo>/synth/ (the import stage reads it from there).
void synthesise(DemoContext& demo)
{
    core::SynthConfig config;
    config.participants = demo.fast ? 1 : 2;
    config.videosPerParticipant = 2;
    config.seconds = demo.fast ? 6 : 12;
    config.seed = demo.seed;
    const fs::path out = demo.outDir / "synth";
    const core::SynthSummary summary = core::generateWorld(config, out, demo.feedback);
    demo.summary.emplace_back("synthetic videos",
                              core::str(summary.videos.size(), " (", config.width, "x",
                                        config.height, ", ", config.fps.label(), " fps)"));
    demo.summary.emplace_back("synthetic frames", core::str(summary.frames()));
    demo.summary.emplace_back("true tracks", core::str(summary.trueObjectTracks()));
    nlohmann::json json = nlohmann::json::parse(summary.manifest);
    json.erase("per_video");
    json["dir"] = out.string();
    demo.json["synth"] = json;
}

const DemoStageRegistration synthStage{{100, "synthesise data", synthesise}};

} // namespace
} // namespace hp::app
