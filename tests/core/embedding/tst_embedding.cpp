// SPDX-License-Identifier: GPL-3.0-or-later
// PCA against data of known structure, the Barnes-Hut quadtree against brute-force sums, and
// t-SNE on separated clusters (layout quality, determinism, cancellation, bad input).
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/embedding/pca.h"
#include "core/embedding/quadtree.h"
#include "core/embedding/tsne.h"

#include "testsupport.h"

#include <cmath>
#include <functional>
#include <random>

using namespace hp::core;

namespace {

/// `rows` points x = Σ_c a_c · e_c + noise, with a_c ~ N(0, sd[c]) along orthonormal random
/// directions e_c of `dim` dimensions (returned row-major in `axes`).
std::vector<float> lowRank(std::int64_t rows, int dim, const std::vector<double>& sd, double noise,
                           std::vector<std::vector<double>>& axes, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    axes.assign(sd.size(), std::vector<double>(std::size_t(dim)));
    for (std::size_t c = 0; c < sd.size(); ++c) {
        for (double& v : axes[c])
            v = normal(rng);
        for (std::size_t p = 0; p < c; ++p) { // Gram-Schmidt
            double dot = 0;
            for (int d = 0; d < dim; ++d)
                dot += axes[c][std::size_t(d)] * axes[p][std::size_t(d)];
            for (int d = 0; d < dim; ++d)
                axes[c][std::size_t(d)] -= dot * axes[p][std::size_t(d)];
        }
        double norm = 0;
        for (double v : axes[c])
            norm += v * v;
        for (double& v : axes[c])
            v /= std::sqrt(norm);
    }
    std::vector<float> data(std::size_t(rows) * std::size_t(dim));
    for (std::int64_t r = 0; r < rows; ++r) {
        std::vector<double> x(std::size_t(dim), 3.0); // a non-zero mean
        for (std::size_t c = 0; c < sd.size(); ++c) {
            const double a = sd[c] * normal(rng);
            for (int d = 0; d < dim; ++d)
                x[std::size_t(d)] += a * axes[c][std::size_t(d)];
        }
        for (int d = 0; d < dim; ++d)
            data[std::size_t(r) * std::size_t(dim) + std::size_t(d)] =
                float(x[std::size_t(d)] + noise * normal(rng));
    }
    return data;
}

/// `perCluster` points around each of `clusters` centres 10 apart in `dim` dimensions.
std::vector<float> clusters(int clusters, int perCluster, int dim, std::vector<int>& labels)
{
    std::mt19937 rng(7);
    std::normal_distribution<float> normal;
    std::vector<float> data;
    labels.clear();
    for (int c = 0; c < clusters; ++c)
        for (int i = 0; i < perCluster; ++i) {
            for (int d = 0; d < dim; ++d)
                data.push_back(normal(rng) + (d == c ? 10.0f : 0.0f));
            labels.push_back(c);
        }
    return data;
}

/// Share of points whose 5 nearest layout neighbours all carry their label.
double neighbourPurity(const std::vector<float>& xy, const std::vector<int>& labels)
{
    const std::size_t n = labels.size();
    int pure = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::pair<double, std::size_t>> d;
        for (std::size_t j = 0; j < n; ++j)
            if (j != i)
                d.push_back({std::hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]), j});
        std::partial_sort(d.begin(), d.begin() + 5, d.end());
        bool same = true;
        for (int k = 0; k < 5; ++k)
            same = same && labels[d[std::size_t(k)].second] == labels[i];
        pure += same;
    }
    return double(pure) / double(n);
}

class CancelAtStage final : public Feedback {
public:
    explicit CancelAtStage(std::string stage)
        : m_stage(std::move(stage))
    {
    }

protected:
    void onProgress(const Progress& p) override
    {
        if (p.stage == m_stage)
            cancel();
    }

private:
    std::string m_stage;
};

} // namespace

class TestEmbedding : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void pcaRecoversKnownAxes_data()
    {
        QTest::addColumn<int>("dim");
        QTest::newRow("exact covariance, 12-d") << 12;
        QTest::newRow("subspace iteration, 600-d") << 600;
    }
    void pcaRecoversKnownAxes()
    {
        QFETCH(int, dim);
        const std::int64_t rows = 3000;
        const std::vector<double> sd = {10, 5, 2};
        std::vector<std::vector<double>> axes;
        const auto data = lowRank(rows, dim, sd, 0.05, axes, 11);
        Feedback feedback;
        const PcaResult pca = computePca(data, rows, dim, 3, feedback);
        QCOMPARE(pca.components, 3);
        QCOMPARE(pca.projected.size(), std::size_t(rows) * 3);
        for (int d = 0; d < dim; ++d)
            QVERIFY(std::abs(pca.mean[std::size_t(d)] - 3.0) < 0.5);
        for (int c = 0; c < 3; ++c) {
            double dot = 0, top = 0;
            for (int d = 0; d < dim; ++d) {
                const double v = pca.axes[std::size_t(c) * std::size_t(dim) + std::size_t(d)];
                dot += v * axes[std::size_t(c)][std::size_t(d)];
                if (std::abs(v) > std::abs(top))
                    top = v;
            }
            QVERIFY2(std::abs(dot) > 0.999, qPrintable(QString::number(dot)));
            QVERIFY(top > 0); // the sign rule
            // Sample variance of a N(0, sd²) draw of 3000: within 10 % of sd².
            QVERIFY(
                std::abs(pca.variance[std::size_t(c)] / (sd[std::size_t(c)] * sd[std::size_t(c)]) -
                         1) < 0.1);
        }
        QVERIFY(pca.variance[0] >= pca.variance[1] && pca.variance[1] >= pca.variance[2]);
        const double explained = pca.variance[0] + pca.variance[1] + pca.variance[2];
        QVERIFY(explained <= pca.totalVariance * (1 + 1e-6));
        QVERIFY(explained > 0.95 * pca.totalVariance);
        // The projection is (x - mean) · axis; its variance is the axis's.
        double sq = 0;
        for (std::int64_t r = 0; r < rows; ++r)
            sq += double(pca.projected[std::size_t(r) * 3]) * pca.projected[std::size_t(r) * 3];
        QVERIFY(std::abs(sq / double(rows - 1) / pca.variance[0] - 1) < 1e-3);
    }

    void pcaIndependentOfThreads()
    {
        std::vector<std::vector<double>> axes;
        const auto data = lowRank(9000, 16, {4, 3}, 0.5, axes, 3);
        Feedback feedback;
        const auto one = computePca(data, 9000, 16, 2, feedback, 1);
        const auto two = computePca(data, 9000, 16, 2, feedback, 2);
        QCOMPARE(one.axes, two.axes);
        QCOMPARE(one.projected, two.projected);
    }

    void pcaRejectsBadInput_data()
    {
        QTest::addColumn<int>("rows");
        QTest::addColumn<int>("components");
        QTest::addColumn<bool>("nan");
        QTest::addColumn<QString>("message");
        QTest::newRow("one row") << 1 << 1 << false << "data: PCA needs at least 2 rows, got 1";
        QTest::newRow("no components") << 5 << 0 << false << "components: 0 is outside [1, 3]";
        QTest::newRow("more components than columns")
            << 5 << 4 << false << "components: 4 is outside [1, 3]";
        QTest::newRow("NaN value") << 5 << 2 << true << "data: row 2 column 1 is not finite";
    }
    void pcaRejectsBadInput()
    {
        QFETCH(int, rows);
        QFETCH(int, components);
        QFETCH(bool, nan);
        QFETCH(QString, message);
        std::vector<float> data(std::size_t(rows) * 3, 1.0f);
        if (nan)
            data[7] = std::nanf("");
        Feedback feedback;
        try {
            computePca(data, rows, 3, components, feedback);
            QFAIL("no error");
        } catch (const InvalidArgument& e) {
            QCOMPARE(QString::fromUtf8(e.what()), message);
        }
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, computePca(std::span<const float>(data).first(4),
                                                             rows, 3, 1, feedback));
    }

    void quadTreeMatchesBruteForce_data()
    {
        QTest::addColumn<int>("points");
        QTest::addColumn<bool>("duplicates");
        QTest::newRow("random") << 700 << false;
        QTest::newRow("many coincident points") << 300 << true;
    }
    void quadTreeMatchesBruteForce()
    {
        QFETCH(int, points);
        QFETCH(bool, duplicates);
        std::mt19937 rng(5);
        std::normal_distribution<float> normal(0, 5);
        std::vector<float> xy(2 * std::size_t(points));
        for (float& v : xy)
            v = normal(rng);
        if (duplicates)
            for (int i = 0; i < points; i += 2) {
                xy[2 * std::size_t(i)] = 1.25f;
                xy[2 * std::size_t(i) + 1] = -0.5f;
            }
        const QuadTree tree(xy);
        QCOMPARE(tree.size(), std::int64_t(points));
        double worst = 0;
        for (int i = 0; i < points; ++i) {
            double ex = 0, ey = 0, sum = 0;
            for (int j = 0; j < points; ++j) {
                if (j == i)
                    continue;
                const double dx = double(xy[2 * std::size_t(i)]) - xy[2 * std::size_t(j)];
                const double dy = double(xy[2 * std::size_t(i) + 1]) - xy[2 * std::size_t(j) + 1];
                const double w = 1 / (1 + dx * dx + dy * dy);
                sum += w;
                ex += w * w * dx;
                ey += w * w * dy;
            }
            double fx = 0, fy = 0;
            const double exact = tree.repulsion(i, 0.0, fx, fy);
            QVERIFY(std::abs(exact - sum) < 1e-9 * std::max(1.0, sum));
            QVERIFY(std::abs(fx - ex) < 1e-9 && std::abs(fy - ey) < 1e-9);
            double ax = 0, ay = 0;
            const double approx = tree.repulsion(i, 0.5, ax, ay);
            worst = std::max(worst, std::abs(approx - sum) / sum);
        }
        QVERIFY2(worst < 0.05, qPrintable(QString::number(worst)));
    }

    void quadTreeRejectsBadPoints()
    {
        const std::vector<float> odd = {1, 2, 3};
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, QuadTree{odd});
        const std::vector<float> inf = {1, 2, INFINITY, 0};
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, QuadTree{inf});
    }

    void tsneSeparatesClusters_data()
    {
        QTest::addColumn<int>("dim");
        QTest::addColumn<int>("pcaDimensions");
        QTest::newRow("10-d, no reduction") << 10 << 0;
        QTest::newRow("40-d reduced to 8 by PCA") << 40 << 8;
    }
    void tsneSeparatesClusters()
    {
        QFETCH(int, dim);
        QFETCH(int, pcaDimensions);
        std::vector<int> labels;
        const auto data = clusters(4, 80, dim, labels);
        const auto rows = std::int64_t(labels.size());
        TsneSettings settings;
        settings.perplexity = 20;
        settings.iterations = 400;
        settings.pcaDimensions = pcaDimensions;
        Feedback feedback;
        const TsneResult result = computeTsne(data, rows, dim, settings, feedback);
        QCOMPARE(result.xy.size(), std::size_t(rows) * 2);
        for (float v : result.xy)
            QVERIFY(std::isfinite(v));
        QVERIFY2(neighbourPurity(result.xy, labels) > 0.98,
                 qPrintable(QString::number(neighbourPurity(result.xy, labels))));
        // Longer optimisation lowers KL(P‖Q).
        settings.iterations = 260;
        const TsneResult early = computeTsne(data, rows, dim, settings, feedback);
        QVERIFY2(result.klDivergence < early.klDivergence,
                 qPrintable(
                     QStringLiteral("%1 vs %2").arg(result.klDivergence).arg(early.klDivergence)));
        QVERIFY(result.klDivergence > 0);
    }

    void tsneIndependentOfThreads()
    {
        std::vector<int> labels;
        const auto data = clusters(3, 400, 6, labels);
        TsneSettings settings;
        settings.iterations = 60;
        settings.exaggerationIterations = 30;
        Feedback feedback;
        settings.threads = 1;
        const auto one = computeTsne(data, std::int64_t(labels.size()), 6, settings, feedback);
        settings.threads = 2;
        const auto two = computeTsne(data, std::int64_t(labels.size()), 6, settings, feedback);
        QCOMPARE(one.xy, two.xy);
    }

    void tsneSmallInputLowersPerplexity()
    {
        std::vector<int> labels;
        const auto data = clusters(2, 5, 3, labels);
        TsneSettings settings;
        settings.iterations = 50;
        settings.exaggerationIterations = 10;
        Feedback feedback;
        const auto result = computeTsne(data, 10, 3, settings, feedback);
        QCOMPARE(result.perplexity, 3.0);
        QCOMPARE(result.xy.size(), std::size_t(20));
    }

    void tsneCancels_data()
    {
        QTest::addColumn<QString>("stage");
        QTest::newRow("during PCA") << "PCA";
        QTest::newRow("during the neighbour search") << "neighbours";
        QTest::newRow("during the layout") << "layout";
    }
    void tsneCancels()
    {
        QFETCH(QString, stage);
        std::vector<int> labels;
        const auto data = clusters(3, 100, 8, labels);
        CancelAtStage feedback(stage.toStdString());
        QVERIFY_THROWS_EXCEPTION(CanceledError,
                                 computeTsne(data, std::int64_t(labels.size()), 8, {}, feedback));
    }

    void tsneRejectsBadSettings_data()
    {
        QTest::addColumn<QString>("field");
        QTest::addColumn<QString>("message");
        QTest::newRow("perplexity below 1") << "perplexity"
                                            << "perplexity: 0.5 is outside [1, 1000]";
        QTest::newRow("no iterations") << "iterations"
                                       << "iterations: 0 is outside [1, 100000]";
        QTest::newRow("negative theta") << "theta"
                                        << "theta: -1 is outside [0, 2]";
        QTest::newRow("exaggeration longer than the run")
            << "exaggerationIterations"
            << "exaggerationIterations: 2000 is outside [0, iterations]";
        QTest::newRow("too few rows") << "rows"
                                      << "data: t-SNE needs at least 4 rows, got 3";
    }
    void tsneRejectsBadSettings()
    {
        QFETCH(QString, field);
        QFETCH(QString, message);
        TsneSettings s;
        std::int64_t rows = 20;
        if (field == "perplexity")
            s.perplexity = 0.5;
        else if (field == "iterations")
            s.iterations = 0;
        else if (field == "theta")
            s.theta = -1;
        else if (field == "exaggerationIterations")
            s.exaggerationIterations = 2000;
        else
            rows = 3;
        const std::vector<float> data(std::size_t(rows) * 2, 0.5f);
        Feedback feedback;
        try {
            computeTsne(data, rows, 2, s, feedback);
            QFAIL("no error");
        } catch (const InvalidArgument& e) {
            QCOMPARE(QString::fromUtf8(e.what()), message);
        }
    }
};

QTEST_GUILESS_MAIN(TestEmbedding)
#include "tst_embedding.moc"
