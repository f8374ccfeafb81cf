// SPDX-License-Identifier: GPL-3.0-or-later
// Exact cosine top-10 (reference.md §8) over 61,000 x 512 and 1,000,000 x 512 float32
// embeddings (goals: <= 10 ms and <= 150 ms per query), plus the one-per-video rule.
#include "core/neighbours/cosineindex.h"

#include <benchmark/benchmark.h>

#include <map>
#include <random>
#include <vector>

namespace {

constexpr int kDim = 512;

struct Database {
    std::vector<float> data;
    std::vector<std::int32_t> videos;
    std::vector<float> query;
};

const Database& database(std::int64_t rows)
{
    static std::map<std::int64_t, Database> cache;
    auto& db = cache[rows];
    if (db.data.empty()) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(0.0f, 1.0f); // ReLU-like, non-negative
        db.data.resize(std::size_t(rows) * kDim);
        for (float& v : db.data)
            v = u(rng);
        for (std::int64_t r = 0; r < rows; ++r)
            db.videos.push_back(std::int32_t(r / 500));
        db.query.resize(kDim);
        for (float& v : db.query)
            v = u(rng);
    }
    return db;
}

void BM_TopK(benchmark::State& state)
{
    const std::int64_t rows = state.range(0);
    const Database& db = database(rows);
    hp::core::CosineIndex index(db.data, rows, kDim);
    hp::core::NeighbourQuery query;
    query.k = 10;
    if (state.range(1)) {
        query.groups = db.videos;
        query.onePerGroup = true;
        query.excludeGroup = 0;
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(index.search(db.query, query));
    state.SetBytesProcessed(state.iterations() * rows * kDim * 4);
}

} // namespace

BENCHMARK(BM_TopK)
    ->ArgNames({"rows", "one_per_video"})
    ->Args({61000, 0})
    ->Args({61000, 1})
    ->Args({1000000, 0})
    ->Args({1000000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
