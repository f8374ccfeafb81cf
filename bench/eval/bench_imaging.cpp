// SPDX-License-Identifier: GPL-3.0-or-later
// Google Benchmark of the Pillow-exact image operations on the sizes the evaluation and the
// crop/patch code use: PNG decoding of an EPIC-ROI mask, Lanczos 1920x1080 -> 384x216,
// GaussianBlur(5) at 384x216 and GaussianBlur(25) at 1920x1080, NEAREST for the masks.
//   bench_imaging [--mask FILE.png] [Google Benchmark options]
#include "core/imaging/pillowblur.h"
#include "core/imaging/pillowresample.h"
#include "core/imaging/pngreader.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <string>
#include <vector>

using namespace hp::core;

namespace {

std::string g_mask; // a real mask when given, else a synthetic one

cv::Mat heatmap(int w, int h)
{
    cv::Mat m(h, w, CV_8UC1);
    cv::RNG(3).fill(m, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(m, m, {0, 0}, 9);
    return m;
}

void decodeMask(benchmark::State& state)
{
    std::vector<unsigned char> png;
    if (!g_mask.empty()) {
        const cv::Mat m = readPng(g_mask);
        cv::imencode(".png", m, png);
    } else {
        cv::Mat m(1080, 1920, CV_8UC1, cv::Scalar(0));
        cv::circle(m, {900, 500}, 300, cv::Scalar(255), cv::FILLED);
        cv::rectangle(m, cv::Rect(100, 700, 600, 300), cv::Scalar(128), cv::FILLED);
        cv::imencode(".png", m, png);
    }
    cv::Mat out;
    for (auto _ : state)
        decodePng(std::as_bytes(std::span(png)), "mask.png", out);
    state.SetItemsProcessed(state.iterations());
}

void lanczosTo384(benchmark::State& state)
{
    const cv::Mat m = heatmap(1920, 1080);
    for (auto _ : state)
        benchmark::DoNotOptimize(pillowResize(m, {384, 216}, PillowFilter::Lanczos));
    state.SetItemsProcessed(state.iterations());
}

void nearestTo384(benchmark::State& state)
{
    const cv::Mat m = heatmap(1920, 1080);
    for (auto _ : state)
        benchmark::DoNotOptimize(pillowResize(m, {384, 216}, PillowFilter::Nearest));
    state.SetItemsProcessed(state.iterations());
}

void gaussianBlur(benchmark::State& state)
{
    const int w = int(state.range(0)), h = w * 9 / 16;
    const cv::Mat m = heatmap(w, h);
    for (auto _ : state)
        benchmark::DoNotOptimize(pillowGaussianBlur(m, float(state.range(1))));
    state.SetItemsProcessed(state.iterations());
}

void lanczosRgbPatch(benchmark::State& state)
{
    cv::Mat m(181, 181, CV_8UC3);
    cv::RNG(4).fill(m, cv::RNG::UNIFORM, 0, 256);
    for (auto _ : state)
        benchmark::DoNotOptimize(pillowResize(m, {128, 128}, PillowFilter::Lanczos));
    state.SetItemsProcessed(state.iterations());
}

} // namespace

BENCHMARK(decodeMask)->Unit(benchmark::kMillisecond);
BENCHMARK(lanczosTo384)->Unit(benchmark::kMillisecond);
BENCHMARK(nearestTo384)->Unit(benchmark::kMicrosecond);
BENCHMARK(gaussianBlur)->Args({384, 5})->Args({1920, 25})->Unit(benchmark::kMillisecond);
BENCHMARK(lanczosRgbPatch)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv)
{
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--mask") == 0 && i + 1 < argc)
            g_mask = argv[++i];
        else
            rest.push_back(argv[i]);
    }
    int n = int(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
