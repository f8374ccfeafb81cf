// SPDX-License-Identifier: GPL-3.0-or-later
// ACP dense-inference throughput on the CPU (or a CUDA device):
//   1. the bare network rate: trunk + ROI decoder on random 128x128 tensors, batch B;
//   2. the full protocol of §5.7 on a 1920x1080 frame (3 scales x 80 x 50 = 12,000 patches):
//      patches/s including patch extraction, masking, normalisation and pasting, its ratio to
//      (1) (goal >= 0.9), seconds per frame; also the fast path;
//   3. the progressive predictor's coarse preview: seconds from the request to the first
//      heatmap (goal <= 3 s), with the model already loaded.
// Rates are given per wall second and per process CPU second (with the load average): on a
// shared machine the CPU rate is the one that compares between runs.
// With --checkpoint and --image it instead compares the slow and fast paths of a trained model
// on one image: max and mean |slow - fast| and the correlation of the maps over the pixels both
// paths cover, raw and smoothed inside that support (σ = 25 px at 1920 wide, the evaluator's),
// and for comparison the earlier figure, both whole maps blurred.
// Usage: bench_acp_inference [--backbone resnet50] [--batch 256] [--threads 2] [--device cpu]
//                            [--grid 80x50] [--scales 30,50,80] [--skip-full] [--skip-slow]
//                            [--skip-fast]
//                            [--checkpoint acp.pth --image frame.jpg]
#include "../benchsupport.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/heatmappredictor.h"
#include "ml/acp/roievaluation.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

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

/// Wall and CPU seconds of one timed stage.
struct Timer {
    Clock::time_point wall = Clock::now();
    double cpu = cpuSeconds();
    double wallSeconds() const { return since(wall); }
    double cpuSecondsSince() const { return cpuSeconds() - cpu; }
};

void printRate(const char* what, std::int64_t patches, const Timer& t, double bare)
{
    const double wall = t.wallSeconds(), cpu = t.cpuSecondsSince();
    std::printf("%s: %lld patches in %.1f s wall (%.1f s CPU, load %s) = %.1f patches/s, %.2f "
                "patches/CPU-s",
                what, static_cast<long long>(patches), wall, cpu, loadAverage().c_str(),
                patches / wall, patches / cpu);
    if (bare > 0)
        std::printf(", ratio to bare (per CPU-s) %.3f", patches / cpu / bare);
    std::printf("\n");
}

/// The trained-model check: slow and fast path of `checkpoint` on `imageFile`.
int compareTrained(const fs::path& checkpoint, const fs::path& imageFile,
                   const ml::InferenceGrid& grid, const ml::PredictorOptions& options)
{
    cv::Mat bgr = cv::imread(imageFile.string(), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::FileError(imageFile, "not a readable image");
    cv::Mat image;
    cv::cvtColor(bgr, image, cv::COLOR_BGR2RGB);
    ml::AcpPredictor predictor(checkpoint, options);
    core::Feedback feedback;
    Timer ts;
    // Without the red rule: it zeroes the same pixels in both maps, so leaving it out compares
    // the network outputs only.
    const ml::RoiResult slow = predictor.predictRoi(image, grid, nullptr, false, feedback);
    printRate("slow path", slow.patches, ts, 0);
    Timer tf;
    const ml::RoiResult fast = predictor.predictRoiFast(image, grid, nullptr, false, feedback);
    printRate("fast path", fast.patches, tf, 0);
    const cv::Mat both = (slow.count > 0) & (fast.count > 0);
    const double sigma = 25.0 * image.cols / 1920;
    const ml::MapAgreement a = ml::compareHeatmaps(slow.heatmap, fast.heatmap, both, sigma);
    // The figure of earlier runs: both whole maps blurred, then correlated over the support.
    // The fast path's uncovered strips (0) leak into its blurred map there.
    cv::Mat slowBlur, fastBlur;
    cv::GaussianBlur(slow.heatmap, slowBlur, {0, 0}, sigma);
    cv::GaussianBlur(fast.heatmap, fastBlur, {0, 0}, sigma);
    const ml::MapAgreement plain = ml::compareHeatmaps(slowBlur, fastBlur, both, 1e-3);
    std::printf("%dx%d image, %.1f %% of pixels covered by both (no red rule): max |slow - fast| "
                "%.4f, mean %.4f; slow %.4f +- %.4f, fast %.4f +- %.4f; correlation %.4f raw\n"
                "smoothed inside the common support (sigma %.1f px): slow +- %.4f, fast +- %.4f, "
                "mean |diff| %.4f, correlation %.4f\n"
                "plain blur of the whole maps (earlier figure): slow +- %.4f, fast +- %.4f, "
                "correlation %.4f\n",
                image.cols, image.rows, 100 * a.supportFraction, a.maxAbsDiff, a.meanAbsDiff,
                a.meanA, a.stdA, a.meanB, a.stdB, a.correlation, sigma, a.smoothedStdA,
                a.smoothedStdB, a.smoothedMeanAbsDiff, a.smoothedCorrelation, plain.stdA,
                plain.stdB, plain.correlation);
    return 0;
}

/// A kitchen-like 1920x1080 test frame: smooth colour fields, edges and blobs.
cv::Mat testFrame()
{
    cv::Mat image(1080, 1920, CV_8UC3);
    cv::RNG rng(7);
    rng.fill(image, cv::RNG::UNIFORM, cv::Scalar::all(20), cv::Scalar::all(235));
    cv::GaussianBlur(image, image, {0, 0}, 9);
    for (int i = 0; i < 60; ++i)
        cv::rectangle(image, {rng.uniform(0, 1900), rng.uniform(0, 1060)},
                      {rng.uniform(0, 1920), rng.uniform(0, 1080)},
                      cv::Scalar(rng.uniform(30, 250), rng.uniform(30, 250), rng.uniform(30, 250)),
                      -1);
    return image;
}

} // namespace

int main(int argc, char** argv)
{
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // each result as it comes, also into a pipe
    std::string backbone = "resnet50", device = "cpu", gridText = "80x50", scalesText;
    std::string checkpoint, imageFile;
    int batch = 256, threads = 2;
    bool full = true, slow = true, fast = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
        if (a == "--backbone")
            backbone = next();
        else if (a == "--batch")
            batch = std::stoi(next());
        else if (a == "--threads")
            threads = std::stoi(next());
        else if (a == "--device")
            device = next();
        else if (a == "--grid")
            gridText = next();
        else if (a == "--scales")
            scalesText = next();
        else if (a == "--checkpoint")
            checkpoint = next();
        else if (a == "--image")
            imageFile = next();
        else if (a == "--skip-full")
            full = false;
        else if (a == "--skip-slow")
            slow = false;
        else if (a == "--skip-fast")
            fast = false;
        else {
            std::fprintf(stderr, "unknown option %s\n", a.c_str());
            return 2;
        }
    }
    try {
        ml::configureRuntime(threads);
        const ml::RuntimeInfo info = ml::runtimeInfo();
        std::printf("runtime: %s\n%s", ml::describeRuntime(info).c_str(),
                    ml::runtimeWarnings(info).c_str());
        ml::InferenceGrid grid;
        ml::parseGrid(gridText, grid.columns, grid.rows);
        if (!scalesText.empty())
            grid.scales = ml::parseScales(scalesText);
        const ml::PredictorOptions options{device, batch, threads};
        if (!checkpoint.empty() || !imageFile.empty())
            return compareTrained(checkpoint, imageFile, grid, options);

        // A random network saved as a checkpoint, so the predictor path is the real one.
        torch::manual_seed(0);
        const ml::ResNetDepth depth = ml::parseResNetDepth(backbone);
        ml::detail::AcpNet net(depth);
        const fs::path ckpt = fs::temp_directory_path() / "bench_acp_random.pth";
        {
            ml::AcpTrainConfig config;
            config.backbone = depth;
            ml::detail::ModelCheckpoint c;
            c.info.config = config.toJson();
            c.model = ml::detail::moduleState(*net);
            ml::detail::writeModelCheckpoint(ckpt, c);
        }

        // 1. Bare network rate: the module as trained, then the predictor's inference set-up.
        {
            const torch::Device d = ml::detail::parseDevice(device);
            net->to(d);
            net->eval();
            const torch::Tensor x = torch::randn({batch, 3, 128, 128}).to(d);
            const int reps = 2;
            {
                torch::NoGradGuard noGrad;
                net->roiLogits(x); // warm-up
                const Timer t;
                for (int r = 0; r < reps; ++r)
                    torch::sigmoid(net->roiLogits(x)).cpu();
                printRate("bare trunk+decoder, module (eval)", reps * batch, t, 0);
            }
            ml::detail::AcpInference inference(net);
            inference.forward(x, false); // warm-up
            const Timer t0;
            for (int r = 0; r < reps; ++r)
                torch::sigmoid(inference.forward(x, false).roi).cpu();
            const double rate = reps * batch / t0.cpuSecondsSince();
            printRate("bare trunk+decoder, inference set-up", reps * batch, t0, 0);
            std::printf("(%s, batch %d)\n", backbone.c_str(), batch);

            const cv::Mat image = testFrame();
            core::Feedback feedback;
            if (full) {
                // 2. Full protocol, slow path, then the fast path.
                ml::AcpPredictor predictor(ckpt, options);
                if (slow) {
                    const Timer t1;
                    const ml::RoiResult r =
                        predictor.predictRoi(image, grid, nullptr, true, feedback);
                    printRate("full protocol (slow path)", r.patches, t1, rate);
                }
                if (fast) {
                    const Timer t2;
                    const ml::RoiResult f =
                        predictor.predictRoiFast(image, grid, nullptr, true, feedback);
                    printRate("full protocol (fast path)", f.patches, t2, rate);
                }
            }
            // 3. Coarse preview latency, model loaded.
            const auto tl = Clock::now();
            ml::HeatmapPredictor progressive(ckpt, {}, options);
            const double load = since(tl);
            double first = -1;
            ml::HeatmapSettings settings;
            settings.grid = grid;
            const Timer t3;
            struct Stop {};
            try {
                progressive.compute(
                    image, "bench", settings, nullptr, feedback, [&](const ml::HeatmapUpdate& u) {
                        if (first < 0) {
                            first = t3.wallSeconds();
                            std::printf("coarse preview: pass 1 of %d, %lld patches, "
                                        "coverage %.0f %%, after %.2f s wall (%.2f s CPU, load "
                                        "%s; model load %.2f s)\n",
                                        u.passes, static_cast<long long>(u.patchesDone),
                                        100 * u.coverage, first, t3.cpuSecondsSince(),
                                        loadAverage().c_str(), load);
                            throw Stop{};
                        }
                    });
            } catch (const Stop&) {
            }
        }
        fs::remove(ckpt);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_acp_inference: %s\n", e.what());
        return 1;
    }
    return 0;
}
