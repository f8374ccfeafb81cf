// SPDX-License-Identifier: GPL-3.0-or-later
// bench_synth [--size WxH] [--seconds S] [--world DIR]
// Times each stage of one synthetic video per frame (thread CPU time, so a loaded machine
// does not inflate it), then a whole default world (2 x 2 x 20 s) with wall and process CPU.
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/synth/detectionsimulator.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/synth/worldgenerator.h"
#include "core/video/videowriter.h"

#include <opencv2/core.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

double threadCpu()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

double processCpu()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

} // namespace

int main(int argc, char** argv)
{
    SynthConfig config;
    config.participants = 1;
    config.videosPerParticipant = 1;
    fs::path world = fs::temp_directory_path() / "bench_synth_world";
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--size"))
            parseVideoSize(argv[i + 1], config.width, config.height);
        else if (!std::strcmp(argv[i], "--seconds"))
            config.seconds = std::stod(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--world"))
            world = argv[i + 1];
    }
    config.validate();

    const Scene scene = Scene::make(config, 0, 0);
    const Renderer renderer(scene, config.width, config.height);
    DetectionSimulator detector(scene, "P01_01", Rng(1));
    const fs::path video = fs::temp_directory_path() / "bench_synth.mp4";
    VideoWriterOptions options;
    options.fpsNumerator = config.fps.numerator;
    options.fpsDenominator = config.fps.denominator;
    options.threads = 1;
    options.preset = "ultrafast"; // as generateWorld
    VideoWriter writer(video, config.width, config.height, options);
    double evaluate = 0, render = 0, detect = 0, mask = 0, encode = 0;
    cv::Mat image;
    cv::Mat roi;
    const int frames = scene.frameCount();
    for (int i = 0; i < frames; ++i) {
        double t = threadCpu();
        const SceneFrame frame = scene.frame(i);
        const FrameTruth truth = scene.truth(frame);
        double u = threadCpu();
        evaluate += u - t;
        renderer.render(frame, image);
        t = threadCpu();
        render += t - u;
        detector.next(frame, truth);
        u = threadCpu();
        detect += u - t;
        renderer.roiMask(frame, -1, RoiExtent::Parts, roi);
        t = threadCpu();
        mask += t - u;
        writer.write(image);
        u = threadCpu();
        encode += u - t;
    }
    writer.finish();
    fs::remove(video);
    std::printf("one %dx%d video, %d frames, CPU ms per frame:\n", config.width, config.height,
                frames);
    const auto row = [frames](const char* name, double seconds) {
        std::printf("  %-26s %7.3f\n", name, seconds * 1e3 / frames);
    };
    row("scene + ground truth", evaluate);
    row("render", render);
    row("detections", detect);
    row("ROI mask (each one)", mask);
    row("H.264 encode (1 thread)", encode);

    SynthConfig full;
    full.width = config.width;
    full.height = config.height;
    Feedback feedback;
    const double cpu0 = processCpu();
    const auto wall0 = std::chrono::steady_clock::now();
    const SynthSummary summary = generateWorld(full, world, feedback);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = processCpu() - cpu0;
    std::printf("generateWorld 2 x 2 x 20 s at %dx%d: %lld frames, %.1f s wall, %.1f s CPU "
                "(%.2f ms CPU per frame)\n",
                full.width, full.height, static_cast<long long>(summary.frames()), wall, cpu,
                cpu * 1e3 / double(summary.frames()));
    fs::remove_all(world);
    return 0;
}
