// SPDX-License-Identifier: GPL-3.0-or-later
// Exact cosine top-k (reference.md §8) against a brute-force double-precision search, and the
// visualisation's diversity rules; the optional FAISS index against the exact one.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/neighbours/cosineindex.h"
#include "core/neighbours/faissindex.h"

#include "testsupport.h"

#include <algorithm>
#include <cmath>
#include <random>

using namespace hp::core;

namespace {

std::vector<float> randomRows(std::int64_t rows, int dim, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<float> normal;
    std::vector<float> data(std::size_t(rows) * dim);
    for (float& v : data)
        v = normal(rng);
    return data;
}

std::vector<NeighbourHit> bruteForce(const std::vector<float>& data, std::int64_t rows, int dim,
                                     const float* q, int k)
{
    std::vector<std::pair<double, std::int64_t>> all;
    double qn = 0;
    for (int i = 0; i < dim; ++i)
        qn += double(q[i]) * q[i];
    for (std::int64_t r = 0; r < rows; ++r) {
        double dot = 0, xn = 0;
        for (int i = 0; i < dim; ++i) {
            dot += double(data[std::size_t(r) * dim + i]) * q[i];
            xn += double(data[std::size_t(r) * dim + i]) * data[std::size_t(r) * dim + i];
        }
        all.push_back({-dot / std::max(std::sqrt(xn * qn), 1e-8), r});
    }
    std::sort(all.begin(), all.end());
    std::vector<NeighbourHit> out;
    for (int i = 0; i < k; ++i)
        out.push_back({all[std::size_t(i)].second, float(-all[std::size_t(i)].first)});
    return out;
}

/// Equal up to float ties: the same scores (1e-5) rank by rank, and the same row wherever the
/// score is not within 1e-5 of a neighbouring rank's (two near-equal rows may swap).
void compareUpToTies(const std::vector<NeighbourHit>& actual,
                     const std::vector<NeighbourHit>& expected)
{
    QCOMPARE(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i) {
        QVERIFY2(
            std::abs(actual[i].score - expected[i].score) < 1e-5,
            qPrintable(
                QString("rank %1: %2 vs %3").arg(i).arg(actual[i].score).arg(expected[i].score)));
        const bool tied =
            (i > 0 && expected[i - 1].score - expected[i].score < 1e-5) ||
            (i + 1 < expected.size() && expected[i].score - expected[i + 1].score < 1e-5);
        if (!tied)
            QCOMPARE(actual[i].row, expected[i].row);
    }
}

} // namespace

class TestCosineIndex : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void matchesBruteForce_data()
    {
        QTest::addColumn<qlonglong>("rows");
        QTest::addColumn<int>("dim");
        QTest::addColumn<bool>("simd");
        QTest::addColumn<int>("threads");
        QTest::newRow("512-d, SIMD, 2 threads") << 40000LL << 512 << true << 2;
        QTest::newRow("512-d, Eigen, 1 thread") << 3000LL << 512 << false << 1;
        QTest::newRow("37-d (kernel tail), SIMD") << 20000LL << 37 << true << 2;
        QTest::newRow("fewer rows than k") << 5LL << 8 << true << 2;
    }
    void matchesBruteForce()
    {
        QFETCH(qlonglong, rows);
        QFETCH(int, dim);
        QFETCH(bool, simd);
        QFETCH(int, threads);
        const auto data = randomRows(rows, dim, 1);
        CosineIndex index(data, rows, dim);
        index.setSimd(simd);
        index.setThreads(threads);
        const auto queries = randomRows(3, dim, 2);
        for (int q = 0; q < 3; ++q) {
            const std::span<const float> query(queries.data() + q * dim, std::size_t(dim));
            NeighbourQuery options;
            const auto hits = index.search(query, options);
            const auto expected =
                bruteForce(data, rows, dim, query.data(), int(std::min<qlonglong>(10, rows)));
            QCOMPARE(hits.size(), expected.size());
            for (std::size_t i = 0; i < hits.size(); ++i) {
                QCOMPARE(hits[i].row, expected[i].row);
                QVERIFY(std::abs(hits[i].score - expected[i].score) < 1e-5);
            }
        }
    }

    void selfIsBestAndZeroRowsScoreZero()
    {
        auto data = randomRows(100, 16, 3);
        std::fill(data.begin() + 16 * 7, data.begin() + 16 * 8, 0.0f);
        CosineIndex index(data, 100, 16);
        const auto hits = index.search(index.row(42), {});
        QCOMPARE(hits.front().row, int64_t(42));
        QVERIFY(std::abs(hits.front().score - 1.0f) < 1e-6);
        std::vector<float> all(100);
        index.scores(index.row(42), all);
        QCOMPARE(all[7], 0.0f);
        NeighbourQuery noSelf;
        noSelf.excludeRow = 42;
        QVERIFY(index.search(index.row(42), noSelf).front().row != 42);
    }

    void diversityRules()
    {
        // 60 rows in 6 videos of 10; every row of video 0 is nearly the query.
        const int dim = 8;
        auto data = randomRows(60, dim, 4);
        std::vector<float> query(dim, 1.0f);
        std::vector<std::int32_t> videos(60);
        for (int r = 0; r < 60; ++r) {
            videos[std::size_t(r)] = r / 10;
            if (r < 10)
                for (int i = 0; i < dim; ++i)
                    data[std::size_t(r) * dim + i] = 1.0f + 0.01f * float(r + i % 3);
        }
        CosineIndex index(data, 60, dim);
        NeighbourQuery plain;
        plain.k = 5;
        for (const auto& hit : index.search(query, plain))
            QVERIFY(hit.row < 10);
        NeighbourQuery diverse = plain;
        diverse.groups = videos;
        diverse.onePerGroup = true;
        const auto hits = index.search(query, diverse);
        QCOMPARE(int(hits.size()), 5);
        std::vector<int> seen;
        for (const auto& hit : hits)
            seen.push_back(videos[std::size_t(hit.row)]);
        std::sort(seen.begin(), seen.end());
        QVERIFY(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
        QCOMPARE(seen.front(), 0);
        diverse.excludeGroup = 0; // the query's own video
        diverse.k = 10;
        const auto others = index.search(query, diverse);
        QCOMPARE(int(others.size()), 5); // only 5 other videos exist
        for (const auto& hit : others)
            QVERIFY(videos[std::size_t(hit.row)] != 0);
        for (std::size_t i = 1; i < others.size(); ++i)
            QVERIFY(others[i - 1].score >= others[i].score);
    }

    void refusesBadShapes()
    {
        const std::vector<float> data(10);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, CosineIndex(data, 3, 3));
        CosineIndex index(data, 5, 2);
        const std::vector<float> query(3);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, index.search(query, {}));
        const std::vector<std::int32_t> groups(4);
        NeighbourQuery options;
        options.groups = groups;
        const std::vector<float> ok(2, 1.0f);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, index.search(ok, options));
    }

    void faissFlatEqualsCosineIndex_data()
    {
        QTest::addColumn<qlonglong>("rows");
        QTest::addColumn<int>("k");
        QTest::addColumn<bool>("onePerGroup");
        QTest::addColumn<bool>("excludeGroup");
        QTest::addColumn<bool>("excludeRow");
        QTest::newRow("plain top-10") << 4000LL << 10 << false << false << false;
        QTest::newRow("query row excluded") << 4000LL << 10 << false << false << true;
        QTest::newRow("one per group, own group excluded") << 4000LL << 10 << true << true << true;
        // 4000 rows in groups of 100: 40 groups, so k = 60 must widen past every candidate.
        QTest::newRow("one per group, k > groups") << 4000LL << 60 << true << false << false;
        QTest::newRow("k > rows") << 7LL << 10 << false << false << true;
    }
    void faissFlatEqualsCosineIndex()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        QFETCH(qlonglong, rows);
        QFETCH(int, k);
        QFETCH(bool, onePerGroup);
        QFETCH(bool, excludeGroup);
        QFETCH(bool, excludeRow);
        const int dim = 48;
        auto data = randomRows(rows, dim, 5);
        std::fill(data.begin() + dim, data.begin() + 2 * dim, 0.0f); // a zero row scores 0
        std::vector<std::int32_t> groups;
        for (std::int64_t r = 0; r < rows; ++r)
            groups.push_back(std::int32_t(r / 100));
        const CosineIndex exact(data, rows, dim);
        Feedback feedback;
        const FaissIndex faiss(data, rows, dim, "flat", feedback);
        QCOMPARE(faiss.description(), std::string("Flat"));
        QCOMPARE(faiss.size(), std::int64_t(rows));
        for (const std::int64_t q : {0LL, rows / 2, rows - 1}) {
            NeighbourQuery options;
            options.k = k;
            options.groups = groups;
            options.onePerGroup = onePerGroup;
            options.excludeGroup = excludeGroup ? groups[std::size_t(q)] : -1;
            options.excludeRow = excludeRow ? q : -1;
            const auto expected = exact.search(exact.row(q), options);
            compareUpToTies(faiss.search(exact.row(q), options), expected);
            if (onePerGroup && k > 40)
                QCOMPARE(int(expected.size()), 40 - (excludeGroup ? 1 : 0));
        }
    }

    void faissHnswRecall()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        const std::int64_t rows = 5000;
        const int dim = 32;
        const auto data = randomRows(rows, dim, 6);
        const CosineIndex exact(data, rows, dim);
        Feedback feedback;
        const FaissIndex hnsw(data, rows, dim, "HNSW32", feedback);
        const auto queries = randomRows(20, dim, 7);
        int found = 0;
        for (int q = 0; q < 20; ++q) {
            const std::span<const float> query(queries.data() + q * dim, std::size_t(dim));
            const auto truth = exact.search(query, {});
            for (const auto& hit : hnsw.search(query, {}))
                found += int(std::count_if(truth.begin(), truth.end(), [&](const NeighbourHit& t) {
                    return t.row == hit.row;
                }));
        }
        const double recall = found / 200.0;
        QVERIFY2(recall >= 0.9, qPrintable(QString("recall@10 %1").arg(recall)));
    }

    void faissRefusesBadInput_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<qlonglong>("rows");
        QTest::addColumn<QString>("message");
        QTest::newRow("unknown factory string")
            << "NoSuchIndex" << 100LL << "FAISS index 'NoSuchIndex': ";
        QTest::newRow("PQ sub-quantizers not dividing the dim")
            << "PQ7" << 100LL << "FAISS index 'PQ7': ";
        QTest::newRow("fewer training rows than IVF lists")
            << "IVF256,Flat" << 100LL << "FAISS index 'IVF256,Flat': ";
        QTest::newRow("empty kind") << "" << 100LL << "FAISS index: is empty";
        // Descriptions FAISS itself would abort or crash on are refused before it sees them.
        QTest::newRow("HNSW with M 0") << "HNSW0" << 100LL << "FAISS index 'HNSW0': HNSW M 0";
        QTest::newRow("IVF with 0 lists") << "IVF0,Flat" << 100LL << "FAISS index 'IVF0,Flat': IVF";
        QTest::newRow("PQ bits beyond 64") << "PQ4x99" << 100LL << "FAISS index 'PQ4x99': is not";
    }
    void faissRefusesBadInput()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        QFETCH(QString, kind);
        QFETCH(qlonglong, rows);
        QFETCH(QString, message);
        const auto data = randomRows(rows, 16, 8);
        Feedback feedback;
        try {
            FaissIndex index(data, rows, 16, kind.toStdString(), feedback);
            QFAIL("no error");
        } catch (const InvalidArgument& e) {
            const QString what = QString::fromUtf8(e.what());
            QVERIFY2(what.startsWith(message), qPrintable(what));
            QVERIFY2(!what.contains('\n'), qPrintable(what));
        }
    }

    void faissEfConstructionApplied_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<QString>("parameters");
        QTest::addColumn<int>("efConstruction");
        QTest::newRow("HNSW default") << "HNSW16"
                                      << "" << 40;
        QTest::newRow("HNSW set") << "HNSW16"
                                  << "efConstruction=16" << 16;
        QTest::newRow("with a search parameter") << "HNSW16"
                                                 << " efSearch=32 , efConstruction = 80" << 80;
        QTest::newRow("after PCA") << "PCA8,HNSW16"
                                   << "efConstruction=24" << 24;
        QTest::newRow("IVF's HNSW quantizer") << "IVF8_HNSW8,Flat"
                                              << "efConstruction=12" << 12;
        QTest::newRow("last one wins") << "HNSW16"
                                       << "efConstruction=8,efConstruction=64" << 64;
        QTest::newRow("no graph") << "IVF8,Flat"
                                  << "nprobe=2" << -1;
        QTest::newRow("flat") << "flat"
                              << "" << -1;
    }
    void faissEfConstructionApplied()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        QFETCH(QString, kind);
        QFETCH(QString, parameters);
        QFETCH(int, efConstruction);
        const std::int64_t rows = 1000;
        const int dim = 16;
        const auto data = randomRows(rows, dim, 10);
        Feedback feedback;
        const FaissIndex index(data, rows, dim, kind.toStdString(), feedback,
                               parameters.toStdString());
        QCOMPARE(index.efConstruction(), efConstruction);
        QCOMPARE(index.size(), rows);
        // Still a working index: a row finds itself.
        const std::span<const float> query(data.data() + 7 * dim, std::size_t(dim));
        const auto hits = index.search(query, {});
        QCOMPARE(int(hits.size()), 10);
        QCOMPARE(hits[0].row, std::int64_t(7));
    }

    void faissRefusesBadParameters_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<QString>("parameters");
        QTest::addColumn<QString>("message");
        QTest::newRow("efConstruction 0")
            << "HNSW16"
            << "efConstruction=0"
            << "FAISS parameters 'efConstruction=0': efConstruction 0 is not in [1, 4096]";
        QTest::newRow("efConstruction too large")
            << "HNSW16"
            << "efSearch=16,efConstruction=5000"
            << "FAISS parameters 'efSearch=16,efConstruction=5000': efConstruction 5000 is not "
               "in [1, 4096]";
        QTest::newRow("efConstruction not a number")
            << "HNSW16"
            << "efConstruction=4O"
            << "FAISS parameters 'efConstruction=4O': expected an integer, got '4O'";
        QTest::newRow("efConstruction without a value")
            << "HNSW16"
            << "efConstruction"
            << "FAISS parameters 'efConstruction': expected an integer, got ''";
        QTest::newRow("efConstruction without a graph")
            << "IVF8,Flat"
            << "efConstruction=40"
            << "FAISS parameters 'efConstruction=40': efConstruction needs an HNSW graph, "
               "'IVF8,Flat' has none";
        QTest::newRow("unknown search parameter (FAISS's reason)")
            << "HNSW16"
            << "efConstruction=40,noSuchParameter=3"
            << "FAISS parameters 'efConstruction=40,noSuchParameter=3': ";
    }
    void faissRefusesBadParameters()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        QFETCH(QString, kind);
        QFETCH(QString, parameters);
        QFETCH(QString, message);
        const auto data = randomRows(500, 16, 11);
        Feedback feedback;
        try {
            FaissIndex index(data, 500, 16, kind.toStdString(), feedback, parameters.toStdString());
            QFAIL("no error");
        } catch (const InvalidArgument& e) {
            const QString what = QString::fromUtf8(e.what());
            QVERIFY2(what.startsWith(message), qPrintable(what));
            QVERIFY2(!what.contains('\n'), qPrintable(what));
        }
    }

    void faissEfConstructionIsNotASearchParameter()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        const auto data = randomRows(200, 8, 12);
        Feedback feedback;
        FaissIndex index(data, 200, 8, "HNSW8", feedback);
        try {
            index.setParameters("efConstruction=64");
            QFAIL("no error");
        } catch (const InvalidArgument& e) {
            QCOMPARE(QString::fromUtf8(e.what()),
                     QString("FAISS parameters 'efConstruction=64': efConstruction is a build "
                             "parameter (give it when building the index)"));
        }
        QCOMPARE(index.efConstruction(), 40);
        index.setParameters("efSearch=64");
    }

    void faissRefusesBadShapes()
    {
        if (!faissBuiltIn()) {
            Feedback feedback;
            QVERIFY_THROWS_EXCEPTION(Error, FaissIndex({}, 0, 4, "flat", feedback));
            QVERIFY_THROWS_EXCEPTION(Error, requireFaiss());
            return;
        }
        const std::vector<float> data(10);
        Feedback feedback;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, FaissIndex(data, 3, 3, "flat", feedback));
        FaissIndex index(data, 5, 2, "flat", feedback);
        const std::vector<float> query(3);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, index.search(query, {}));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, index.setParameters("noSuchParameter=3"));
    }

    void faissBuildCancels()
    {
        if (!faissBuiltIn())
            QSKIP("built without FAISS");
        const auto data = randomRows(100, 8, 9);
        Feedback feedback;
        feedback.cancel();
        QVERIFY_THROWS_EXCEPTION(CanceledError, FaissIndex(data, 100, 8, "flat", feedback));
    }
};

QTEST_GUILESS_MAIN(TestCosineIndex)
#include "tst_cosineindex.moc"
