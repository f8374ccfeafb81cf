// SPDX-License-Identifier: GPL-3.0-or-later
// Exact cosine top-10 (reference.md §8) over 61,000 x 512 and 1,000,000 x 512 float32
// embeddings (goals: <= 10 ms and <= 150 ms per query), plus the one-per-video rule; and,
// when built with FAISS, its flat (exact) and approximate indexes with their build time (wall
// and CPU) and recall@10 against the exact search, on uniform random rows (approximate
// search's worst case) and on clustered rows like real embeddings (clustered:1). The
// approximate 1M rows take long to build (minutes to hours on 2 cores); skip them with
// --benchmark_filter.
#include "core/base/feedback.h"
#include "core/neighbours/cosineindex.h"
#include "core/neighbours/faissindex.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace {

constexpr int kDim = 512;
/// The clustered rows: a mixture of kClusters Gaussians (centres N(0, 1), spread kSpread) in
/// a kLatent-d space, mapped to kDim by one random linear map, plus N(0, kNoise) per value,
/// then L2-normalised: structure of low intrinsic dimension, as trained embeddings have.
constexpr int kClusters = 256;
constexpr int kLatent = 24;
constexpr float kSpread = 0.35f;
constexpr float kNoise = 0.05f;
/// Queries per index for recall@10 (the first is also the timed one).
constexpr int kRecallQueries = 50;

/// `n` rows x kDim, uniform in [0, 1) (ReLU-like, no structure) or clustered, from `seed`
/// (the clustered model itself is fixed, so database and queries share it).
std::vector<float> sampleRows(bool clustered, std::int64_t n, unsigned seed)
{
    std::mt19937 rng(seed);
    std::vector<float> out(std::size_t(n) * kDim);
    if (!clustered) {
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        for (float& v : out)
            v = u(rng);
        return out;
    }
    std::normal_distribution<float> normal;
    static const auto model = [] {
        std::mt19937 modelRng(3);
        std::normal_distribution<float> n01;
        std::vector<float> centres(std::size_t(kClusters) * kLatent),
            map(std::size_t(kDim) * kLatent);
        for (float& v : centres)
            v = n01(modelRng);
        for (float& v : map)
            v = n01(modelRng) / std::sqrt(float(kLatent));
        return std::pair(centres, map);
    }();
    const auto& [centres, map] = model;
    std::uniform_int_distribution<int> pick(0, kClusters - 1);
    std::vector<float> latent(kLatent);
    for (std::int64_t r = 0; r < n; ++r) {
        const float* centre = centres.data() + std::size_t(pick(rng)) * kLatent;
        for (int j = 0; j < kLatent; ++j)
            latent[std::size_t(j)] = centre[j] + kSpread * normal(rng);
        float* row = out.data() + std::size_t(r) * kDim;
        double squares = 0;
        for (int i = 0; i < kDim; ++i) {
            float v = kNoise * normal(rng);
            for (int j = 0; j < kLatent; ++j)
                v += map[std::size_t(i) * kLatent + j] * latent[std::size_t(j)];
            row[i] = v;
            squares += double(v) * v;
        }
        const float scale = float(1.0 / std::sqrt(squares));
        for (int i = 0; i < kDim; ++i)
            row[i] *= scale;
    }
    return out;
}

struct Database {
    std::vector<float> data;
    std::vector<std::int32_t> videos;
    std::vector<float> queries; ///< kRecallQueries x kDim from the same distribution
    std::span<const float> query() const { return {queries.data(), std::size_t(kDim)}; }
};

const Database& database(std::int64_t rows, bool clustered = false)
{
    static std::map<std::pair<std::int64_t, bool>, Database> cache;
    auto& db = cache[{rows, clustered}];
    if (db.data.empty()) {
        db.data = sampleRows(clustered, rows, 7);
        for (std::int64_t r = 0; r < rows; ++r)
            db.videos.push_back(std::int32_t(r / 500));
        db.queries = sampleRows(clustered, kRecallQueries, 11);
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
        benchmark::DoNotOptimize(index.search(db.query(), query));
    state.SetBytesProcessed(state.iterations() * rows * kDim * 4);
}

/// FAISS index kinds and their build parameters, by the benchmark's second argument.
struct Kind {
    const char* description;
    const char* parameters;
};
const Kind kKinds[] = {
    {"flat", ""},
    {"HNSW32", ""},
    {"IVF256,Flat", ""},
    {"IVF1024,Flat", ""},
    {"HNSW32", "efConstruction=16"},
    {"HNSW32", "efConstruction=80"},
    {"IVF256,PQ64", ""},
};

struct BuiltFaiss {
    std::int64_t rows = -1;
    int kind = -1;
    bool clustered = false;
    std::unique_ptr<hp::core::FaissIndex> index;
    double buildSeconds = 0;
    double buildCpuSeconds = 0; ///< of all threads; / buildSeconds = threads kept busy
    double recall = 0;          ///< mean |FAISS top-10 ∩ exact top-10| / 10 over kRecallQueries
};

/// The index of the running benchmark, built once for all its runs (one kept at a time: the
/// 1M flat index alone holds 2 GB).
const BuiltFaiss& faissIndex(std::int64_t rows, int kind, bool clustered)
{
    static BuiltFaiss built;
    if (built.rows == rows && built.kind == kind && built.clustered == clustered)
        return built;
    built = {};
    const Database& db = database(rows, clustered);
    hp::core::Feedback feedback;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    built.index = std::make_unique<hp::core::FaissIndex>(
        db.data, rows, kDim, kKinds[kind].description, feedback, kKinds[kind].parameters);
    built.buildCpuSeconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
    built.buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const hp::core::CosineIndex exact(db.data, rows, kDim);
    int found = 0;
    for (int q = 0; q < kRecallQueries; ++q) {
        const std::span<const float> query(db.queries.data() + std::size_t(q) * kDim, kDim);
        const auto truth = exact.search(query, {});
        for (const auto& hit : built.index->search(query, {}))
            found += int(std::count_if(truth.begin(), truth.end(),
                                       [&](const auto& t) { return t.row == hit.row; }));
    }
    built.recall = found / (10.0 * kRecallQueries);
    built.rows = rows;
    built.kind = kind;
    built.clustered = clustered;
    return built;
}

void BM_FaissTopK(benchmark::State& state)
{
    if (!hp::core::faissBuiltIn()) {
        state.SkipWithError("built without FAISS");
        return;
    }
    const std::int64_t rows = state.range(0);
    const Kind& kind = kKinds[state.range(1)];
    const bool clustered = state.range(2) != 0;
    const BuiltFaiss& built = faissIndex(rows, int(state.range(1)), clustered);
    hp::core::NeighbourQuery query;
    query.k = 10;
    for (auto _ : state)
        benchmark::DoNotOptimize(built.index->search(database(rows, clustered).query(), query));
    state.SetLabel(std::string(kind.description) + (*kind.parameters ? " " : "") + kind.parameters +
                   (clustered ? " clustered" : " uniform"));
    state.counters["build_s"] = built.buildSeconds;
    state.counters["build_cpu_s"] = built.buildCpuSeconds;
    state.counters["recall10"] = built.recall;
}

} // namespace

// kind: 0 flat, 1 HNSW32, 2 IVF256,Flat, 3 IVF1024,Flat, 4 HNSW32 efConstruction=16,
// 5 HNSW32 efConstruction=80, 6 IVF256,PQ64 (kKinds).
BENCHMARK(BM_FaissTopK)
    ->ArgNames({"rows", "kind", "clustered"})
    ->Args({20000, 0, 1})
    ->Args({20000, 1, 1})
    ->Args({20000, 4, 1})
    ->Args({20000, 5, 1})
    ->Args({20000, 2, 1})
    ->Args({20000, 6, 1})
    ->Args({61000, 0, 1})
    ->Args({61000, 1, 1})
    ->Args({61000, 4, 1})
    ->Args({61000, 3, 1})
    ->Args({61000, 6, 1})
    ->Args({20000, 1, 0})
    ->Args({20000, 4, 0})
    ->Args({20000, 5, 0})
    ->Args({61000, 0, 0})
    ->Args({61000, 1, 0})
    ->Args({61000, 2, 0})
    ->Args({1000000, 0, 0})
    ->Args({1000000, 3, 0})
    ->Args({1000000, 1, 0})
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
