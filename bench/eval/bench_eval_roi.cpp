// SPDX-License-Identifier: GPL-3.0-or-later
// bench_eval_roi --gt ROI_DATA --frames annotated_frames.json [--split test] [--work DIR]
//                [--blur 25] [--mask-rcnn] [--threads N] [--repeat R] [--python EXE]
//                [--no-python]
//
// EPIC-ROI evaluation speed (`handprobe eval roi`: one method, every category at both slacks,
// 71 test frames) against bench/eval/roi_reference.py, a Python + Pillow + NumPy
// implementation of the same protocol (per-pixel pooling and a sorting-based PR curve, as
// the reference evaluator), run side by side on the same files.
//
// Predictions are synthetic 1920x1080 8-bit maps derived from the ground truth (blurred truth
// plus noise, so the APs are neither trivial nor chance), written once into --work (default
// /tmp/hp-bench-eval-roi) and reused. Prints wall and CPU seconds for both (CPU time is the
// fairer measure on a busy machine; the C++ side uses --threads workers), the ratios, the
// peak memory of the C++ evaluation, and the largest AP difference between the two, which
// must stay below 1e-9 (exit status 1 otherwise).
#include "core/base/feedback.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/framepool.h"
#include "core/eval/roibenchmark.h"
#include "core/imaging/pngreader.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace hp;

namespace {

using Clock = std::chrono::steady_clock;

double cpuSeconds(int who)
{
    rusage u{};
    getrusage(who, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long peakRssKiB()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

/// A plausible heatmap: the frame's positives blurred (a soft ROI map) plus coarse noise.
cv::Mat syntheticPrediction(const cv::Mat& gt, int seed)
{
    cv::Mat positives = gt == 255;
    cv::Mat small, soft;
    cv::resize(positives, small, {240, 135}, 0, 0, cv::INTER_AREA);
    cv::GaussianBlur(small, small, {0, 0}, 4);
    cv::Mat noise(135, 240, CV_8UC1);
    cv::RNG rng(std::uint64_t(seed) + 1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 120);
    cv::GaussianBlur(noise, noise, {0, 0}, 2);
    cv::addWeighted(small, 0.35, noise, 1.1, 0, small);
    cv::resize(small, soft, gt.size(), 0, 0, cv::INTER_LINEAR);
    return soft;
}

struct Args {
    fs::path gt, frames, work = "/tmp/hp-bench-eval-roi";
    std::string split = "test", python = "/usr/bin/python3";
    int blur = 0, threads = 0, repeat = 3;
    bool maskRcnn = false, noPython = false;
};

Args parse(int argc, char** argv)
{
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", k.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (k == "--gt")
            a.gt = next();
        else if (k == "--frames")
            a.frames = next();
        else if (k == "--split")
            a.split = next();
        else if (k == "--work")
            a.work = next();
        else if (k == "--blur")
            a.blur = std::atoi(next().c_str());
        else if (k == "--threads")
            a.threads = std::atoi(next().c_str());
        else if (k == "--repeat")
            a.repeat = std::max(1, std::atoi(next().c_str()));
        else if (k == "--python")
            a.python = next();
        else if (k == "--mask-rcnn")
            a.maskRcnn = true;
        else if (k == "--no-python")
            a.noPython = true;
        else {
            std::fprintf(stderr, "usage: bench_eval_roi --gt ROI_DATA --frames JSON [--split test] "
                                 "[--work DIR] [--blur 25] [--mask-rcnn] [--threads N] "
                                 "[--repeat R] [--python EXE] [--no-python]\n");
            std::exit(2);
        }
    }
    if (a.gt.empty() || a.frames.empty()) {
        std::fprintf(stderr, "--gt and --frames are required\n");
        std::exit(2);
    }
    return a;
}

} // namespace

int main(int argc, char** argv)
{
    const Args a = parse(argc, argv);
    const fs::path pred = a.work / "pred";
    const fs::path mrcnn = a.work / "mrcnn";
    fs::create_directories(pred);
    fs::create_directories(mrcnn);
    const std::vector<std::string> frames = core::readBenchmarkSplit(a.frames, a.split, ".png");
    int written = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const fs::path p = pred / ("final_" + frames[i] + ".png");
        const fs::path m = mrcnn / ("final_" + frames[i] + ".png");
        if (fs::exists(p) && fs::exists(m))
            continue;
        const cv::Mat gt = core::readPng(a.gt / "GT0_cat1234" / (frames[i] + ".png"));
        cv::imwrite(p.string(), syntheticPrediction(gt, int(i)));
        cv::Mat objects = core::readPng(a.gt / "GT0_cat1" / (frames[i] + ".png")) == 255;
        cv::GaussianBlur(objects, objects, {0, 0}, 6);
        cv::imwrite(m.string(), objects);
        ++written;
    }
    if (written)
        std::printf("wrote %d synthetic 1920x1080 predictions into %s\n", written, a.work.c_str());

    core::RoiOptions o;
    o.gtRoot = a.gt;
    o.framesJson = a.frames;
    o.predictions = pred;
    o.split = a.split;
    o.blurRadius = a.blur;
    o.threads = a.threads;
    if (a.maskRcnn)
        o.maskRcnn = mrcnn;
    core::RoiReport report;
    std::vector<double> walls, cpus;
    for (int r = 0; r < a.repeat; ++r) {
        core::Feedback feedback;
        const double cpu0 = cpuSeconds(RUSAGE_SELF);
        const auto t0 = Clock::now();
        report = core::evaluateRoi(o, feedback);
        walls.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        cpus.push_back(cpuSeconds(RUSAGE_SELF) - cpu0);
    }
    std::sort(walls.begin(), walls.end());
    std::sort(cpus.begin(), cpus.end());
    const double wall = walls.front(), cpu = cpus.front();
    std::printf("C++    %zu frames x 10 masks: wall %.2f s (best of %d), CPU %.2f s, %d worker(s), "
                "peak RSS %.0f MiB\n",
                report.frames.size(), wall, a.repeat, cpu,
                core::workerCount(a.threads, report.frames.size()), double(peakRssKiB()) / 1024.0);
    std::printf("       AP overall 0%%/1%% slack: %.4f / %.4f\n", report.at("1234", 0).ap,
                report.at("1234", 20).ap);
    if (a.noPython)
        return 0;

    std::string command = a.python + " " HP_ROI_REFERENCE " --gt '" + a.gt.string() +
                          "' --frames '" + a.frames.string() + "' --pred '" + pred.string() +
                          "' --split " + a.split + " --blur " + std::to_string(a.blur);
    if (a.maskRcnn)
        command += " --mask-rcnn '" + mrcnn.string() + "'";
    const double childCpu0 = cpuSeconds(RUSAGE_CHILDREN);
    const auto t0 = Clock::now();
    FILE* pipe = popen(command.c_str(), "r");
    std::string out;
    char buffer[4096];
    while (pipe && std::fgets(buffer, sizeof buffer, pipe))
        out += buffer;
    const int status = pipe ? pclose(pipe) : -1;
    const double pyWall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double pyCpu = cpuSeconds(RUSAGE_CHILDREN) - childCpu0;
    if (status != 0) {
        std::fprintf(stderr, "the Python reference failed (%s)\n", command.c_str());
        return 1;
    }
    const nlohmann::json python = nlohmann::json::parse(out);
    double worst = 0;
    for (const core::RoiCurve& c : report.curves)
        worst = std::max(
            worst,
            std::abs(c.ap - python["ap"][c.category][std::to_string(c.dilation)].get<double>()));
    std::printf("Python %d frames x 10 masks: wall %.2f s, CPU %.2f s (Pillow + NumPy, 1 thread)\n",
                python["frames"].get<int>(), pyWall, pyCpu);
    std::printf("ratio  wall %.1fx, CPU %.1fx; largest AP difference %.2g\n", pyWall / wall,
                pyCpu / cpu, worst);
    return worst < 1e-9 ? 0 : 1;
}
