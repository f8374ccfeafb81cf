// SPDX-License-Identifier: GPL-3.0-or-later
// Training throughput of TSC and TSC+OHC (reference.md §3.4-§3.5), measured side by side:
//   end to end: trainStates on track strips (JPEG decoding, sampling, augmentation on the
//               loader thread, step), steps after the first;
//   pure:       the same model's forward/backward/step on random tensors;
//   PyTorch:    the same step in Python (bench/states/pytorch_step.py, /usr/bin/python3).
//   loader:     CPU-ms per training image of the loader (one thread, thread CPU time, so
//               the figure hardly depends on the machine's load) next to the step's CPU-ms
//               per image; --loader-only prints the loader's stages one by one.
// Goals: end to end / pure >= 0.9, C++ pure / PyTorch >= 1.0; on two cores the loader's CPU
// per image is what the step loses, so it must stay below ~10 % of the step's.
// Usage: bench_states_train [--methods tsc,tsc+ohc] [--batch 64] [--image-size 128]
//        [--threads 2] [--steps 4] [--workers 1] [--no-python] [--loader-only] [--json FILE]
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/imaging/pillowresample.h"
#include "ml/states/augment.h"
#include "ml/states/dataset.h"
#include "ml/states/loader.h"
#include "ml/states/samplers.h"
#include "ml/states/trainer.h"

#include "../benchsupport.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <random>
#include <string_view>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace hp;
using Clock = std::chrono::steady_clock;

namespace {

/// Tracks of `length` 128-px crops with textured content and hands on every other sample,
/// written as JPEG strips like the miner's.
std::vector<ml::TrackStrip> makeStrips(const fs::path& dir, int count, int length)
{
    std::mt19937 rng(1);
    std::vector<ml::TrackStrip> strips;
    for (int t = 0; t < count; ++t) {
        ml::TrackStrip s;
        s.name = core::str("P01_01_01_", t, "_0");
        s.video = "P01_01";
        s.participant = "P01";
        s.length = length;
        std::vector<cv::Mat> objects, hands;
        for (int k = 0; k < length; ++k) {
            cv::Mat crop(128, 128, CV_8UC3);
            cv::randu(crop, 0, 255);
            cv::GaussianBlur(crop, crop, {0, 0}, 3);
            cv::circle(crop, {64, 64}, 10 + 2 * k % 40, cv::Scalar(rng() % 255, 90, 200), -1);
            objects.push_back(crop);
            cv::Mat hand = cv::Mat::zeros(128, 128, CV_8UC3);
            if (k % 2 == 0)
                cv::ellipse(hand, {64, 70}, {40, 25}, 10, 0, 360, cv::Scalar(210, 160, 130), -1);
            hands.push_back(hand);
            s.objects.push_back({0.3, 0.3, 0.5, 0.6});
            if (k % 2 == 0) {
                s.hands.push_back(core::Box{0.35, 0.5, 0.55, 0.8});
                s.handValid.push_back(k);
            } else {
                s.hands.push_back(std::nullopt);
            }
        }
        s.objectStrip = dir / (s.name + ".jpg");
        s.handStrip = dir / (s.name + "_hand.jpg");
        ml::writeStrip(s.objectStrip, objects);
        ml::writeStrip(s.handStrip, hands);
        strips.push_back(std::move(s));
    }
    return strips;
}

/// Times the steps after the first (which pays for allocation and warm-up).
struct StepTimer final : ml::TrainingObserver {
    std::vector<Clock::time_point> at;
    void onMetric(std::string_view series, std::int64_t, double, double) override
    {
        if (series == "loss")
            at.push_back(Clock::now());
    }
};

double endToEnd(const ml::TrainConfig& base, const std::vector<ml::TrackStrip>& strips,
                const fs::path& dir, int steps)
{
    ml::TrainConfig c = base;
    c.epochs = 1;
    c.maxBatches = steps; // num_batches + 1 batches: one warm-up plus `steps` timed
    c.checkpointEvery = 1;
    c.keepEvery = 0;
    ml::TrainData data;
    data.train = strips;
    StepTimer timer;
    core::Feedback feedback;
    ml::trainStates(c, data, dir / "bench.pt", std::nullopt, timer, feedback);
    const int groups = c.method == ml::StatesMethod::TscOhc ? 4 : 2;
    const double seconds =
        std::chrono::duration<double>(timer.at.back() - timer.at.front()).count();
    return double(groups) * c.batch * double(timer.at.size() - 1) / seconds;
}

/// CPU seconds of the calling thread.
double threadCpuSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// The loader's CPU-ms per training image: `batches` batches built by one BatchLoader worker
/// while this thread only takes and recycles them (it sleeps in next(), so the process CPU
/// time is the worker's), every crop decoded (a cache that keeps nothing, as in a first epoch
/// over more strips than the cache holds).
double loaderCpuMsPerImage(const ml::TrainConfig& c, const std::vector<ml::TrackStrip>& strips,
                           int batchSize, int batches)
{
    const ml::StatesDataset dataset(c.method, strips, c.imageSize,
                                    std::make_shared<ml::StripCache>(0));
    const double start = bench::cpuSeconds();
    ml::BatchLoader loader(dataset, dataset.epochOrder(7, 0), batchSize, batches, 7, 0, 1, 2);
    std::int64_t images = 0;
    while (auto batch = loader.next()) {
        images += batch->imageCount();
        loader.recycle(std::move(batch));
    }
    return 1e3 * (bench::cpuSeconds() - start) / double(images);
}

/// The TSC loader's stages one by one (CPU-ms per training image): the public steps that
/// StatesDataset::build runs for a TSC item (one strip, two SimCLR views).
void printLoaderStages(const std::vector<ml::TrackStrip>& strips, int size, int items)
{
    enum Stage { Decode, Resize, ToFloat, Flip, Jitter, Gray, Blur, Normalise, Count };
    const char* names[Count] = {"strip read + JPEG decode of the 2 crops",
                                "crop + Pillow bilinear resize (uint8)",
                                "to float planes",
                                "flip",
                                "colour jitter",
                                "grayscale",
                                "Gaussian blur",
                                "normalise into the batch"};
    double spent[Count] = {};
    ml::StripCache cache(0);
    std::vector<float> out(std::size_t(3) * size * size);
    int images = 0;
    items = std::min<int>(items, int(strips.size()));
    for (int i = 0; i < items; ++i) {
        ml::SampleRng rng(7, 0, std::uint64_t(i));
        const ml::TrackStrip& s = strips[std::size_t(i)];
        double t = threadCpuSeconds();
        auto lap = [&](Stage stage) {
            const double now = threadCpuSeconds();
            spent[stage] += now - t;
            t = now;
        };
        const ml::FramePair pair = ml::drawTscPair(s.length, rng, 100);
        const auto crops = cache.crops(s.objectStrip, s.length, {pair.first, pair.second});
        lap(Decode);
        for (const cv::Mat& crop : crops) {
            const ml::SimClrParams p = ml::drawSimClrParams(crop.cols, crop.rows, rng);
            const cv::Mat resized = core::pillowResize(
                crop(cv::Rect(p.crop.left, p.crop.top, p.crop.width, p.crop.height)),
                cv::Size(size, size), core::PillowFilter::Bilinear);
            lap(Resize);
            ml::RgbImage image = ml::toRgbImage(resized);
            lap(ToFloat);
            if (p.flip)
                ml::flipHorizontal(image);
            lap(Flip);
            ml::applyColorJitter(image, p.jitter);
            lap(Jitter);
            if (p.grayscale)
                ml::toGrayscale(image);
            lap(Gray);
            ml::gaussianBlur(image, ml::blurKernelSize(size), p.sigma);
            lap(Blur);
            ml::writeNormalized(image, out.data());
            lap(Normalise);
            ++images;
        }
    }
    double total = 0;
    for (double v : spent)
        total += v;
    // What the loader did before, side by side: every strip decoded whole, and a fresh batch
    // (zeroed, so page-faulted in) for every batch.
    double whole = threadCpuSeconds();
    for (int i = 0; i < items; ++i)
        cache.strip(strips[std::size_t(i)].objectStrip, strips[std::size_t(i)].length);
    whole = threadCpuSeconds() - whole;
    double fresh = threadCpuSeconds();
    for (int i = 0; i < 4; ++i)
        ml::Batch batch(ml::batchLayout(ml::StatesMethod::Tsc), items, size);
    fresh = (threadCpuSeconds() - fresh) / 4;
    std::printf("TSC loader stages, CPU-ms per image (%d images, %d px):\n", images, size);
    for (int k = 0; k < Count; ++k)
        std::printf("  %-40s %7.3f\n", names[k], 1e3 * spent[k] / images);
    std::printf("  %-40s %7.3f\n", "total", 1e3 * total / images);
    std::printf("before, side by side:\n  %-40s %7.3f\n  %-40s %7.3f\n",
                "decode of the whole strip", 1e3 * whole / images, "a fresh batch for every batch",
                1e3 * fresh / images);
}

double python(const ml::TrainConfig& c, int steps)
{
    const std::string cmd =
        core::str("/usr/bin/python3 " HP_SOURCE_DIR "/bench/states/pytorch_step.py '",
                  ml::methodName(c.method), "' ", c.batch, " ", c.imageSize, " ", c.threads, " ",
                  steps, " 2>/dev/null");
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe)
        return -1;
    std::string out;
    char buffer[4096];
    while (fgets(buffer, sizeof buffer, pipe))
        out += buffer;
    if (pclose(pipe) != 0 || out.empty())
        return -1;
    return nlohmann::json::parse(out).value("img_per_s", -1.0);
}

} // namespace

int main(int argc, char** argv)
{
    std::vector<std::string> methods{"tsc", "tsc+ohc"};
    int batch = 64, size = 128, threads = 2, steps = 4, workers = 1;
    bool withPython = true, loaderOnly = false;
    std::string jsonOut;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc)
                throw core::InvalidArgument(a, "needs a value");
            return argv[++i];
        };
        if (a == "--methods")
            methods = core::split(next(), ',');
        else if (a == "--batch")
            batch = int(core::parseInt(next(), a));
        else if (a == "--image-size")
            size = int(core::parseInt(next(), a));
        else if (a == "--threads")
            threads = int(core::parseInt(next(), a));
        else if (a == "--steps")
            steps = int(core::parseInt(next(), a));
        else if (a == "--workers")
            workers = int(core::parseInt(next(), a));
        else if (a == "--no-python")
            withPython = false;
        else if (a == "--loader-only")
            loaderOnly = true;
        else if (a == "--json")
            jsonOut = next();
        else {
            std::cerr << "usage: bench_states_train [--methods tsc,tsc+ohc] [--batch N] "
                         "[--image-size PX] [--threads N] [--steps N] [--workers N] "
                         "[--no-python] [--loader-only] [--json FILE]\n";
            return 2;
        }
    }
    const fs::path dir = fs::temp_directory_path() / core::str("bench_states_", ::getpid());
    fs::create_directories(dir);
    // Enough tracks that no batch repeats a track: (steps + 1) batches.
    const auto strips = makeStrips(dir, batch * (steps + 1), 24);
    nlohmann::json results = nlohmann::json::array();
    if (loaderOnly) {
        printLoaderStages(strips, size, batch);
        std::printf("%-8s | %18s | load %s\n", "method", "loader CPU-ms/img",
                    bench::loadAverage().c_str());
        for (const std::string& name : methods) {
            ml::TrainConfig c;
            c.method = ml::parseStatesMethod(name);
            c.imageSize = size;
            std::printf("%-8s | %18.3f\n", name.c_str(),
                        loaderCpuMsPerImage(c, strips, batch, steps + 1));
        }
        fs::remove_all(dir);
        return 0;
    }
    std::printf("%-8s %6s %5s %4s | %10s %10s %7s | %10s %7s | %9s %9s %6s | load %s\n", "method",
                "batch", "px", "thr", "e2e img/s", "pure img/s", "ratio", "torch img/s", "C++/py",
                "step ms", "loader ms", "share", bench::loadAverage().c_str());
    for (const std::string& name : methods) {
        ml::TrainConfig c;
        c.method = ml::parseStatesMethod(name);
        c.batch = batch;
        c.imageSize = size;
        c.threads = threads;
        c.workers = workers;
        // CPU-ms per image of the pure step (all threads, its warm-up step included).
        const double cpu0 = bench::cpuSeconds();
        const double pure = ml::measureTrainingStepRate(c, steps);
        const double stepMs = 1e3 * (bench::cpuSeconds() - cpu0) /
                              (double(ml::batchLayout(c.method).groups) * batch * (steps + 1));
        const double e2e = endToEnd(c, strips, dir, steps);
        const double loaderMs = loaderCpuMsPerImage(c, strips, batch, steps + 1);
        const double py = withPython ? python(c, steps) : -1;
        std::printf("%-8s %6d %5d %4d | %10.1f %10.1f %7.3f | %10.1f %7.3f | %9.2f %9.3f %5.1f%%\n",
                    name.c_str(), batch, size, threads, e2e, pure, e2e / pure, py,
                    py > 0 ? pure / py : 0.0, stepMs, loaderMs, 100 * loaderMs / stepMs);
        std::fflush(stdout);
        results.push_back({{"method", name},
                           {"batch", batch},
                           {"image_size", size},
                           {"threads", threads},
                           {"end_to_end_img_per_s", e2e},
                           {"pure_img_per_s", pure},
                           {"end_to_end_over_pure", e2e / pure},
                           {"pytorch_img_per_s", py},
                           {"cpp_over_pytorch", py > 0 ? pure / py : 0.0},
                           {"step_cpu_ms_per_img", stepMs},
                           {"loader_cpu_ms_per_img", loaderMs},
                           {"load_average", bench::loadAverage()}});
    }
    fs::remove_all(dir);
    if (!jsonOut.empty())
        core::writeFileAtomic(jsonOut, results.dump(2) + "\n");
    return 0;
}
