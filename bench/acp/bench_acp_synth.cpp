// SPDX-License-Identifier: GPL-3.0-or-later
// A short ACP training run on a synthetic world and its EPIC-ROI-style AP (§6.3 resampling and
// trapezoid AP, ACP's blur) on the ROI-annotated frames of held-out participants (kitchens the
// network never saw), against a uniform and a centre-bias heatmap. The synthetic world's ROI
// ground truth marks the parts hands interact with (handles, lids, knobs), which is what ACP
// should learn to predict. The exact metric is the headline; since its appended (R = 0, P = 1)
// point gives any constant map (1 + positive rate) / 2, the same curves are also given without
// that point (trapezoid, and sklearn's step AP, where a constant map scores the positive rate)
// as labelled diagnostics. Wall and process CPU seconds per stage, with the load average.
// Usage: bench_acp_synth [--out DIR] [--participants 4] [--held-out 1] [--videos 2]
//   [--seconds 20] [--backbone resnet18] [--epochs 6] [--iters 32] [--batch 32] [--lr 3e-4]
//   [--seed 0] [--threads 2] [--scales 30,50,80] [--grid 16x9] [--eval-frames 24]
//   [--max-frames 4000] [--fast] [--world DIR] [--checkpoint acp.pth]
// --world evaluates on (and trains on) an existing synth world instead of generating one;
// --checkpoint skips the training and evaluates that model (its training world must not hold
// the held-out participants' kitchens: a world of another seed, or participants it never had).
#include "../benchsupport.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/imaging/pngreader.h"
#include "core/io/hoa.h"
#include "core/synth/worldgenerator.h"
#include "core/video/videoreader.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/heatmapaccumulator.h"
#include "ml/acp/roievaluation.h"
#include "ml/base/runtime.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

using namespace hp;
using bench::cpuSeconds;
using bench::loadAverage;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The AP figures of one pooled method: the exact metric and the two diagnostics.
nlohmann::json apFigures(const core::ScoreHistogram& h)
{
    const ml::RoiCurveDiagnostics d = ml::roiCurveDiagnostics(h);
    return {{"ap", ml::roiAveragePrecision(h)},
            {"trapezoid_no_end_point", d.trapezoidNoEndPoint},
            {"step_ap", d.stepAveragePrecision}};
}

class PrintFeedback final : public core::Feedback {
protected:
    void onProgress(const core::Progress& p) override
    {
        if (p.stage != m_stage || p.done >= p.total ||
            Clock::now() - m_last > std::chrono::seconds(20)) {
            std::fprintf(stderr, "  %s: %.0f / %.0f %s\n", p.stage.c_str(), p.done, p.total,
                         p.unit.c_str());
            m_stage = p.stage;
            m_last = Clock::now();
        }
    }
    void onMessage(core::LogLevel, std::string_view text) override
    {
        std::fprintf(stderr, "  %.*s\n", int(text.size()), text.data());
    }

private:
    std::string m_stage;
    Clock::time_point m_last = Clock::now();
};

} // namespace

int main(int argc, char** argv)
{
    fs::path out = fs::temp_directory_path() / "bench_acp_synth";
    core::SynthConfig world;
    world.participants = 4;
    world.videosPerParticipant = 2;
    world.seconds = 20;
    ml::AcpTrainConfig config;
    config.backbone = ml::ResNetDepth::ResNet18;
    config.epochs = 6;
    config.itersPerEpoch = 32;
    config.batch = 32;
    config.lr = 3e-4;
    config.threads = 2;
    config.checkpointEvery = 0;
    ml::InferenceGrid grid{{30, 50, 80}, 16, 9};
    std::int64_t maxFrames = 4000;
    int heldOutCount = 1, evalFrames = 24;
    bool fastPath = false;
    fs::path worldDir, checkpoint;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
        if (a == "--out")
            out = next();
        else if (a == "--participants")
            world.participants = std::stoi(next());
        else if (a == "--held-out")
            heldOutCount = std::stoi(next());
        else if (a == "--eval-frames")
            evalFrames = std::stoi(next());
        else if (a == "--fast")
            fastPath = true;
        else if (a == "--world")
            worldDir = next();
        else if (a == "--checkpoint")
            checkpoint = next();
        else if (a == "--videos")
            world.videosPerParticipant = std::stoi(next());
        else if (a == "--seconds")
            world.seconds = std::stod(next());
        else if (a == "--backbone")
            config.backbone = ml::parseResNetDepth(next());
        else if (a == "--epochs")
            config.epochs = std::stoi(next());
        else if (a == "--iters")
            config.itersPerEpoch = std::stoi(next());
        else if (a == "--batch")
            config.batch = std::stoi(next());
        else if (a == "--lr")
            config.lr = std::stod(next());
        else if (a == "--seed")
            config.seed = world.seed = std::stoull(next());
        else if (a == "--threads")
            config.threads = std::stoi(next());
        else if (a == "--scales")
            grid.scales = ml::parseScales(next());
        else if (a == "--grid")
            ml::parseGrid(next(), grid.columns, grid.rows);
        else if (a == "--max-frames")
            maxFrames = std::stoll(next());
        else {
            std::fprintf(stderr, "unknown option %s\n", a.c_str());
            return 2;
        }
    }
    try {
        PrintFeedback feedback;
        ml::configureRuntime(config.threads);
        std::printf("runtime: %s\n", ml::describeRuntime(ml::runtimeInfo()).c_str());
        const auto t0 = Clock::now();
        fs::create_directories(out);
        const fs::path dir = worldDir.empty() ? out / "world" : worldDir;
        core::SynthSummary summary;
        if (worldDir.empty()) {
            summary = core::generateWorld(world, dir, feedback);
        } else {
            const auto manifest = nlohmann::json::parse(core::readFile(dir / "manifest.json"));
            for (const auto& v : manifest.at("per_video")) {
                core::SynthVideoSummary video;
                video.videoId = v.at("video_id").get<std::string>();
                video.participantId = v.at("participant_id").get<std::string>();
                video.video = v.at("video").get<std::string>();
                video.detections = v.at("detections").get<std::string>();
                summary.videos.push_back(std::move(video));
            }
            world.participants = manifest.at("participants").get<int>();
            world.width = manifest.at("width").get<int>();
            world.height = manifest.at("height").get<int>();
        }
        std::printf("world %s: %zu videos in %.0f s\n", dir.string().c_str(), summary.videos.size(),
                    since(t0));

        // The last participants are held out.
        if (heldOutCount < 1 || heldOutCount >= world.participants)
            throw core::InvalidArgument("--held-out", "must leave at least one participant to "
                                                      "train on");
        std::set<std::string> heldOut;
        for (int p = world.participants - heldOutCount; p < world.participants; ++p)
            heldOut.insert(core::participantId(p));
        std::vector<ml::AcpVideoSource> train;
        std::vector<const core::SynthVideoSummary*> test;
        for (const core::SynthVideoSummary& v : summary.videos) {
            if (heldOut.count(v.participantId)) {
                test.push_back(&v);
                continue;
            }
            train.push_back({v.videoId, v.participantId, dir / v.video,
                             core::readHoaPickle(dir / v.detections)});
        }
        const fs::path ckpt = checkpoint.empty() ? out / "acp.pth" : checkpoint;
        ml::AcpTrainResult r;
        double trainWall = 0, trainCpu = 0;
        if (checkpoint.empty()) {
            ml::AcpDatasetOptions data;
            data.maxItems = maxFrames;
            const ml::AcpDataset trainSet = ml::AcpDataset::build(train, data, feedback);
            std::printf("training: %zu frames of %zu videos (%zu participants), %s in memory\n",
                        trainSet.size(), train.size(), trainSet.participants().size(),
                        core::formatBytes(double(trainSet.memoryBytes())).c_str());
            ml::TrainingObserver observer;
            const auto t1 = Clock::now();
            const double cpu1 = cpuSeconds();
            r = ml::trainAcp(config, trainSet, {}, ckpt, {}, observer, feedback);
            trainWall = since(t1);
            trainCpu = cpuSeconds() - cpu1;
            std::printf("trained %s: %d epochs x %d steps of %d in %.0f s wall, %.0f s CPU (load "
                        "%s; %.1f img/s), loss %.4f -> %.4f\n",
                        std::string(ml::resnetName(config.backbone)).c_str(), r.epochs,
                        config.itersPerEpoch, config.batch, trainWall, trainCpu,
                        loadAverage().c_str(), r.imagesPerSecond, r.epochLoss.front(),
                        r.epochLoss.back());
        }

        // Held-out ROI frames, at most --eval-frames of them spread evenly in name order.
        std::vector<std::pair<const core::SynthVideoSummary*, fs::path>> masks;
        for (const core::SynthVideoSummary* v : test)
            for (const auto& entry : fs::directory_iterator(dir / "ground_truth" / "roi")) {
                const std::string stem = entry.path().stem().string();
                if (core::startsWith(stem, v->videoId + "_frame_") &&
                    stem.find("_o") == std::string::npos)
                    masks.emplace_back(v, entry.path());
            }
        std::sort(masks.begin(), masks.end(),
                  [](const auto& a, const auto& b) { return a.second < b.second; });
        if (evalFrames > 0 && masks.size() > std::size_t(evalFrames)) {
            std::vector<std::pair<const core::SynthVideoSummary*, fs::path>> kept;
            for (int k = 0; k < evalFrames; ++k)
                kept.push_back(masks[std::size_t(k) * masks.size() / std::size_t(evalFrames)]);
            masks = std::move(kept);
        }
        ml::AcpPredictor predictor(ckpt, {"cpu", 256, config.threads});
        core::ScoreHistogram acp, acpSharp, uniform, centre;
        int frames = 0;
        std::int64_t patches = 0;
        const auto t2 = Clock::now();
        const double cpu2 = cpuSeconds();
        std::map<std::string, std::unique_ptr<core::VideoReader>> readers;
        for (const auto& [v, maskFile] : masks) {
            auto& reader = readers[v->videoId];
            if (!reader)
                reader = core::VideoReader::open(dir / v->video);
            const std::string stem = maskFile.stem().string();
            const std::int64_t index =
                core::parseInt(stem.substr(v->videoId.size() + 7), "frame") - 1;
            cv::Mat rgb;
            cv::cvtColor(reader->frame(index), rgb, cv::COLOR_BGR2RGB);
            const cv::Mat gt = core::readPng(maskFile);
            const ml::RoiResult roi =
                fastPath ? predictor.predictRoiFast(rgb, grid, nullptr, true, feedback)
                         : predictor.predictRoi(rgb, grid, nullptr, true, feedback);
            patches += roi.patches;
            const cv::Mat pred = ml::heatmapToGray8(roi.heatmap);
            cv::imwrite((out / ("final_" + stem + ".png")).string(), pred);
            ml::poolRoiFrame(acp, gt, pred, ml::kAcpBlurRadius);
            ml::poolRoiFrame(acpSharp, gt, pred, 0);
            ml::poolRoiFrame(uniform, gt, ml::uniformHeatmap(gt.size()), 0);
            ml::poolRoiFrame(centre, gt, ml::centreBiasHeatmap(gt.size()), 0);
            ++frames;
        }
        const double evalWall = since(t2), evalCpu = cpuSeconds() - cpu2;
        std::string heldOutText;
        for (const std::string& p : heldOut)
            heldOutText += (heldOutText.empty() ? "" : ",") + p;
        const nlohmann::json result{
            {"held_out_participants", heldOutText},
            {"frames", frames},
            {"path", fastPath ? "fast" : "slow"},
            {"patches", patches},
            {"inference_seconds", evalWall},
            {"inference_cpu_seconds", evalCpu},
            {"ap",
             {{"acp_blur25", apFigures(acp)},
              {"acp", apFigures(acpSharp)},
              {"centre_bias", apFigures(centre)},
              {"uniform", apFigures(uniform)}}},
            {"positive_rate", double(uniform.positiveCount()) /
                                  double(uniform.positiveCount() + uniform.negativeCount())},
            {"checkpoint", ckpt.string()},
            {"train",
             {{"config",
               checkpoint.empty() ? nlohmann::json::parse(config.toJson()) : nlohmann::json()},
              {"epoch_loss", r.epochLoss},
              {"images_per_second", r.imagesPerSecond},
              {"seconds", trainWall},
              {"cpu_seconds", trainCpu}}},
            {"load_average_end", loadAverage()},
            {"total_seconds", since(t0)},
            {"total_cpu_seconds", cpuSeconds()}};
        core::writeFileAtomic(out / "results.json", result.dump(2));
        std::printf("inference (%s path): %lld patches on %d frames in %.0f s wall, %.0f s CPU "
                    "(load %s)\n",
                    fastPath ? "fast" : "slow", static_cast<long long>(patches), frames, evalWall,
                    evalCpu, loadAverage().c_str());
        std::printf("EPIC-ROI-style AP (%%) on %d held-out frames of %s, positive rate %.2f %% "
                    "(%s):\n  %-12s %6s   diagnostics: %s %s\n",
                    frames, heldOutText.c_str(), 100 * result["positive_rate"].get<double>(),
                    (out / "results.json").string().c_str(), "method", "AP",
                    "trapezoid w/o end point", "step AP");
        for (const auto& [name, ap] : result["ap"].items())
            std::printf("  %-12s %6.1f   %23.1f %7.1f\n", name.c_str(),
                        100 * ap["ap"].get<double>(),
                        100 * ap["trapezoid_no_end_point"].get<double>(),
                        100 * ap["step_ap"].get<double>());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_acp_synth: %s\n", e.what());
        return 1;
    }
    return 0;
}
