// SPDX-License-Identifier: GPL-3.0-or-later
// The hot paths of importing and caching: one EPIC video's HOA pickle (90,000 frames, about
// 25 minutes at 59.94 fps) through the safe unpickler and the protobuf decoder, and .npy
// embeddings. `bench_io --benchmark_counters_tabular=true`.
#include "core/io/hoa.h"
#include "core/io/npy.h"
#include "core/io/pickle.h"

#include <benchmark/benchmark.h>

#include <random>

using namespace hp::core;

namespace {

constexpr int kFrames = 90000;

const std::vector<FrameDetections>& frames()
{
    static const std::vector<FrameDetections> all = [] {
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> u(0, 1);
        std::vector<FrameDetections> out;
        for (int k = 1; k <= kFrames; ++k) {
            FrameDetections f{"P01_01", k, {}, {}};
            for (int h = 0; h < 2; ++h)
                f.hands.push_back({{u(rng), u(rng), u(rng), u(rng)},
                                   u(rng),
                                   HandState::PortableObject,
                                   {u(rng), u(rng)},
                                   HandSide(h)});
            for (int o = 0; o < 4; ++o)
                f.objects.push_back({{u(rng), u(rng), u(rng), u(rng)}, u(rng)});
            out.push_back(f);
        }
        return out;
    }();
    return all;
}

const std::string& hoaPickle()
{
    static const std::string data = [] {
        PyValue::Items items;
        for (const FrameDetections& f : frames())
            items.push_back(PyValue::bytes(encodeDetections(f)));
        return writePickle(PyValue::list(std::move(items)));
    }();
    return data;
}

void unpickleHoaList(benchmark::State& state)
{
    const std::string& data = hoaPickle();
    for (auto _ : state)
        benchmark::DoNotOptimize(readPickle(std::as_bytes(std::span(data))));
    state.counters["frames/s"] =
        benchmark::Counter(double(kFrames), benchmark::Counter::kIsIterationInvariantRate);
    state.SetBytesProcessed(std::int64_t(state.iterations() * data.size()));
}
BENCHMARK(unpickleHoaList)->Unit(benchmark::kMillisecond);

void decodeHoaFrames(benchmark::State& state)
{
    std::vector<std::string> raw;
    for (const FrameDetections& f : frames())
        raw.push_back(encodeDetections(f));
    for (auto _ : state)
        for (const std::string& r : raw)
            benchmark::DoNotOptimize(decodeDetections(std::as_bytes(std::span(r))));
    state.counters["frames/s"] =
        benchmark::Counter(double(kFrames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(decodeHoaFrames)->Unit(benchmark::kMillisecond);

void encodeHoaFrames(benchmark::State& state)
{
    for (auto _ : state)
        for (const FrameDetections& f : frames())
            benchmark::DoNotOptimize(encodeDetections(f));
    state.counters["frames/s"] =
        benchmark::Counter(double(kFrames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(encodeHoaFrames)->Unit(benchmark::kMillisecond);

void npyRoundTrip(benchmark::State& state)
{
    // 20,000 embeddings of 2048 floats (ResNet-50 features), 164 MB.
    std::vector<float> values(std::size_t(20000) * 2048, 0.5f);
    const NdArray array = NdArray::from<float>({20000, 2048}, values);
    for (auto _ : state) {
        const std::string bytes = encodeNpy(array);
        benchmark::DoNotOptimize(parseNpy(std::as_bytes(std::span(bytes))));
    }
    state.SetBytesProcessed(std::int64_t(state.iterations() * array.data.size()));
}
BENCHMARK(npyRoundTrip)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
