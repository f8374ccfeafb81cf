// SPDX-License-Identifier: GPL-3.0-or-later
// A short ACP training run on a synthetic world and its EPIC-ROI-style AP (§6.3 resampling and
// trapezoid AP, ACP's blur) on the ROI-annotated frames of a held-out participant, against a
// uniform and a centre-bias heatmap. The synthetic world's ROI ground truth marks the parts
// hands interact with (handles, lids, knobs), which is what ACP should learn to predict.
// Usage: bench_acp_synth [--out DIR] [--participants 3] [--videos 2] [--seconds 20]
//   [--backbone resnet18] [--epochs 8] [--iters 32] [--batch 32] [--lr 3e-4] [--seed 0]
//   [--threads 2] [--scales 30,50,80] [--grid 40x25] [--max-frames 4000]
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

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

using namespace hp;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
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
    world.participants = 3;
    world.videosPerParticipant = 2;
    world.seconds = 20;
    ml::AcpTrainConfig config;
    config.backbone = ml::ResNetDepth::ResNet18;
    config.epochs = 8;
    config.itersPerEpoch = 32;
    config.batch = 32;
    config.lr = 3e-4;
    config.threads = 2;
    config.checkpointEvery = 0;
    ml::InferenceGrid grid{{30, 50, 80}, 40, 25};
    std::int64_t maxFrames = 4000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
        if (a == "--out")
            out = next();
        else if (a == "--participants")
            world.participants = std::stoi(next());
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
        const fs::path dir = out / "world";
        const core::SynthSummary summary = core::generateWorld(world, dir, feedback);
        std::printf("world: %zu videos, %lld frames in %.0f s\n", summary.videos.size(),
                    static_cast<long long>(summary.frames()), since(t0));

        // The last participant is held out.
        const std::string heldOut = summary.videos.back().participantId;
        std::vector<ml::AcpVideoSource> train;
        std::vector<const core::SynthVideoSummary*> test;
        for (const core::SynthVideoSummary& v : summary.videos) {
            if (v.participantId == heldOut) {
                test.push_back(&v);
                continue;
            }
            train.push_back({v.videoId, v.participantId, dir / v.video,
                             core::readHoaPickle(dir / v.detections)});
        }
        ml::AcpDatasetOptions data;
        data.maxItems = maxFrames;
        const ml::AcpDataset trainSet = ml::AcpDataset::build(train, data, feedback);
        std::printf("training: %zu frames of %zu videos (%zu participants), %s in memory\n",
                    trainSet.size(), train.size(), trainSet.participants().size(),
                    core::formatBytes(double(trainSet.memoryBytes())).c_str());

        const fs::path ckpt = out / "acp.pth";
        ml::TrainingObserver observer;
        const auto t1 = Clock::now();
        const ml::AcpTrainResult r =
            ml::trainAcp(config, trainSet, {}, ckpt, {}, observer, feedback);
        std::printf(
            "trained %s: %d epochs x %d steps of %d in %.0f s (%.1f img/s), loss %.4f -> %.4f\n",
            std::string(ml::resnetName(config.backbone)).c_str(), r.epochs, config.itersPerEpoch,
            config.batch, since(t1), r.imagesPerSecond, r.epochLoss.front(), r.epochLoss.back());

        // Held-out ROI frames.
        ml::AcpPredictor predictor(ckpt, {"cpu", 256, config.threads});
        core::ScoreHistogram acp, acpSharp, uniform, centre;
        int frames = 0;
        const auto t2 = Clock::now();
        for (const core::SynthVideoSummary* v : test) {
            const auto reader = core::VideoReader::open(dir / v->video);
            for (const auto& entry : fs::directory_iterator(dir / "ground_truth" / "roi")) {
                const std::string stem = entry.path().stem().string();
                if (!core::startsWith(stem, v->videoId + "_frame_") ||
                    stem.find("_o") != std::string::npos)
                    continue;
                const std::int64_t index =
                    core::parseInt(stem.substr(v->videoId.size() + 7), "frame") - 1;
                cv::Mat rgb;
                cv::cvtColor(reader->frame(index), rgb, cv::COLOR_BGR2RGB);
                const cv::Mat gt = core::readPng(entry.path());
                const cv::Mat pred = ml::heatmapToGray8(
                    predictor.predictRoi(rgb, grid, nullptr, true, feedback).heatmap);
                cv::imwrite((out / ("final_" + stem + ".png")).string(), pred);
                ml::poolRoiFrame(acp, gt, pred, ml::kAcpBlurRadius);
                ml::poolRoiFrame(acpSharp, gt, pred, 0);
                ml::poolRoiFrame(uniform, gt, ml::uniformHeatmap(gt.size()), 0);
                ml::poolRoiFrame(centre, gt, ml::centreBiasHeatmap(gt.size()), 0);
                ++frames;
            }
        }
        const nlohmann::json result{
            {"held_out_participant", heldOut},
            {"frames", frames},
            {"patches_per_frame", grid.patchCount(world.width, world.height)},
            {"inference_seconds", since(t2)},
            {"ap",
             {{"acp_blur25", ml::roiAveragePrecision(acp)},
              {"acp", ml::roiAveragePrecision(acpSharp)},
              {"centre_bias", ml::roiAveragePrecision(centre)},
              {"uniform", ml::roiAveragePrecision(uniform)}}},
            {"positive_rate", double(uniform.positiveCount()) /
                                  double(uniform.positiveCount() + uniform.negativeCount())},
            {"train",
             {{"config", nlohmann::json::parse(config.toJson())},
              {"epoch_loss", r.epochLoss},
              {"images_per_second", r.imagesPerSecond}}},
            {"total_seconds", since(t0)}};
        core::writeFileAtomic(out / "results.json", result.dump(2));
        std::printf("EPIC-ROI-style AP on %d held-out frames of %s (%s):\n", frames,
                    heldOut.c_str(), (out / "results.json").string().c_str());
        for (const auto& [name, ap] : result["ap"].items())
            std::printf("  %-12s %.1f\n", name.c_str(), 100 * ap.get<double>());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_acp_synth: %s\n", e.what());
        return 1;
    }
    return 0;
}
