// SPDX-License-Identifier: GPL-3.0-or-later
// Exact cosine top-10 (reference.md §8) over 61,000 x 512 and 1,000,000 x 512 float32
// embeddings (goals: <= 10 ms and <= 150 ms per query), plus the one-per-video rule; and,
// when built with FAISS, its flat (exact) and approximate indexes on the same data with their
// build time and recall@10 against the exact search. The approximate 1M rows take long to
// build (minutes to hours on 2 cores); skip them with --benchmark_filter.
#include "core/base/feedback.h"
#include "core/neighbours/cosineindex.h"
#include "core/neighbours/faissindex.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <string>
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

/// FAISS index kinds, by the benchmark's second argument.
const char* const kKinds[] = {"flat", "HNSW32", "IVF256,Flat", "IVF1024,Flat"};
constexpr int kRecallQueries = 50;

struct BuiltFaiss {
    std::int64_t rows = -1;
    int kind = -1;
    std::unique_ptr<hp::core::FaissIndex> index;
    double buildSeconds = 0;
    double recall = 0; ///< mean |FAISS top-10 ∩ exact top-10| / 10 over kRecallQueries
};

/// The index of the running benchmark, built once for all its runs (one kept at a time: the
/// 1M flat index alone holds 2 GB).
const BuiltFaiss& faissIndex(std::int64_t rows, int kind)
{
    static BuiltFaiss built;
    if (built.rows == rows && built.kind == kind)
        return built;
    built = {};
    const Database& db = database(rows);
    hp::core::Feedback feedback;
    const auto t0 = std::chrono::steady_clock::now();
    built.index =
        std::make_unique<hp::core::FaissIndex>(db.data, rows, kDim, kKinds[kind], feedback);
    built.buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const hp::core::CosineIndex exact(db.data, rows, kDim);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> query(kDim);
    int found = 0;
    for (int q = 0; q < kRecallQueries; ++q) {
        for (float& v : query)
            v = u(rng);
        const auto truth = exact.search(query, {});
        for (const auto& hit : built.index->search(query, {}))
            found += int(std::count_if(truth.begin(), truth.end(),
                                       [&](const auto& t) { return t.row == hit.row; }));
    }
    built.recall = found / (10.0 * kRecallQueries);
    built.rows = rows;
    built.kind = kind;
    return built;
}

void BM_FaissTopK(benchmark::State& state)
{
    if (!hp::core::faissBuiltIn()) {
        state.SkipWithError("built without FAISS");
        return;
    }
    const std::int64_t rows = state.range(0);
    const BuiltFaiss& built = faissIndex(rows, int(state.range(1)));
    hp::core::NeighbourQuery query;
    query.k = 10;
    for (auto _ : state)
        benchmark::DoNotOptimize(built.index->search(database(rows).query, query));
    state.SetLabel(kKinds[state.range(1)]);
    state.counters["build_s"] = built.buildSeconds;
    state.counters["recall10"] = built.recall;
}

} // namespace

BENCHMARK(BM_FaissTopK)
    ->ArgNames({"rows", "kind"})
    ->Args({61000, 0})
    ->Args({61000, 1})
    ->Args({61000, 2})
    ->Args({1000000, 0})
    ->Args({1000000, 3})
    ->Args({1000000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TopK)
    ->ArgNames({"rows", "one_per_video"})
    ->Args({61000, 0})
    ->Args({61000, 1})
    ->Args({1000000, 0})
    ->Args({1000000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
