// SPDX-License-Identifier: GPL-3.0-or-later
// ACP dense-inference throughput on the CPU (or a CUDA device):
//   1. the bare network rate: trunk + ROI decoder on random 128x128 tensors, batch B;
//   2. the full protocol of §5.7 on a 1920x1080 frame (3 scales x 80 x 50 = 12,000 patches):
//      patches/s including patch extraction, masking, normalisation and pasting, its ratio to
//      (1) (goal >= 0.9), seconds per frame; also the fast path;
//   3. the progressive predictor's coarse preview: seconds from the request to the first
//      heatmap (goal <= 3 s), with the model already loaded.
// Usage: bench_acp_inference [--backbone resnet50] [--batch 256] [--threads 2] [--device cpu]
//                            [--grid 80x50] [--skip-full] [--skip-fast]
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/heatmappredictor.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

using namespace hp;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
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
    std::string backbone = "resnet50", device = "cpu", gridText = "80x50";
    int batch = 256, threads = 2;
    bool full = true, fast = true;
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
        else if (a == "--skip-full")
            full = false;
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

        // 1. Bare network rate.
        {
            const torch::Device d = ml::detail::parseDevice(device);
            net->to(d);
            net->eval();
            torch::NoGradGuard noGrad;
            const torch::Tensor x = torch::randn({batch, 3, 128, 128}).to(d);
            net->roiLogits(x); // warm-up
            const int reps = 3;
            const auto t0 = Clock::now();
            for (int r = 0; r < reps; ++r)
                torch::sigmoid(net->roiLogits(x)).cpu();
            const double rate = reps * batch / since(t0);
            std::printf("bare trunk+decoder (%s, batch %d): %.1f patches/s\n", backbone.c_str(),
                        batch, rate);

            const cv::Mat image = testFrame();
            ml::InferenceGrid grid;
            ml::parseGrid(gridText, grid.columns, grid.rows);
            ml::PredictorOptions options{device, batch, threads};
            core::Feedback feedback;
            if (full) {
                // 2. Full protocol, slow path.
                ml::AcpPredictor predictor(ckpt, options);
                const auto t1 = Clock::now();
                const ml::RoiResult r = predictor.predictRoi(image, grid, nullptr, true, feedback);
                const double s = since(t1);
                std::printf("full protocol (slow path): %lld patches in %.1f s = %.1f patches/s, "
                            "ratio to bare %.3f\n",
                            static_cast<long long>(r.patches), s, r.patches / s,
                            r.patches / s / rate);
                if (fast) {
                    const auto t2 = Clock::now();
                    const ml::RoiResult f =
                        predictor.predictRoiFast(image, grid, nullptr, true, feedback);
                    const double sf = since(t2);
                    std::printf(
                        "full protocol (fast path): %lld patches in %.1f s = %.1f patches/s\n",
                        static_cast<long long>(f.patches), sf, f.patches / sf);
                }
            }
            // 3. Coarse preview latency, model loaded.
            const auto tl = Clock::now();
            ml::HeatmapPredictor progressive(ckpt, {}, options);
            const double load = since(tl);
            double first = -1;
            ml::HeatmapSettings settings;
            settings.grid = grid;
            const auto t3 = Clock::now();
            struct Stop {};
            try {
                progressive.compute(
                    image, "bench", settings, nullptr, feedback, [&](const ml::HeatmapUpdate& u) {
                        if (first < 0) {
                            first = since(t3);
                            std::printf("coarse preview: pass 1 of %d, %lld patches, "
                                        "coverage %.0f %%, after %.2f s (model load %.2f s)\n",
                                        u.passes, static_cast<long long>(u.patchesDone),
                                        100 * u.coverage, first, load);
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
