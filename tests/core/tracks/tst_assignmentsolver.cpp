// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/tracks/assignmentsolver.h"
#include "core/tracks/sparseassignment.h"

#include "detectionsynth.h"
#include "pythonoracle.h"
#include "testsupport.h"

#include <cmath>
#include <limits>
#include <sstream>

using namespace hp::core;

namespace {

/// Minimum total cost over every assignment of min(rows, cols) pairs (exhaustive).
double bruteForce(const std::vector<double>& c, int rows, int cols)
{
    const int pairs = std::min(rows, cols);
    std::vector<char> used(std::size_t(cols), 0);
    double best = std::numeric_limits<double>::infinity();
    // Row r either takes a free column or stays out (only while enough rows remain).
    auto recurse = [&](auto& self, int r, int taken, double sum) -> void {
        if (taken == pairs) {
            best = std::min(best, sum);
            return;
        }
        if (r == rows)
            return;
        for (int j = 0; j < cols; ++j) {
            if (used[j])
                continue;
            used[j] = 1;
            self(self, r + 1, taken + 1, sum + c[std::size_t(r) * cols + j]);
            used[j] = 0;
        }
        if (rows - r - 1 >= pairs - taken)
            self(self, r + 1, taken, sum);
    };
    recurse(recurse, 0, 0, 0.0);
    return pairs == 0 ? 0.0 : best;
}

/// Random matrices: "ties" draws from {0, -1, -2} (many equal optima), "iou" from -IoU-like
/// values with whole rows of zeros, "real" from uniform reals.
std::vector<double> randomMatrix(hp::bench::SynthRandom& rng, int rows, int cols,
                                 const QString& kind)
{
    std::vector<double> c(std::size_t(rows) * cols);
    for (int r = 0; r < rows; ++r) {
        const bool zeroRow = kind == "iou" && rng.uniform() < 0.3;
        for (int j = 0; j < cols; ++j) {
            double v = 0;
            if (kind == "ties")
                v = -double(rng.below(3));
            else if (kind == "iou")
                v = zeroRow || rng.uniform() < 0.5 ? 0.0 : -rng.uniform();
            else
                v = rng.uniform(-5, 5);
            c[std::size_t(r) * cols + j] = v;
        }
    }
    return c;
}

/// The non-zero entries of a row-major matrix, by row (SparseAssignment's input).
std::vector<CostEdge> edgesOf(const std::vector<double>& c, int rows, int cols)
{
    std::vector<CostEdge> edges;
    for (int r = 0; r < rows; ++r)
        for (int j = 0; j < cols; ++j)
            if (c[std::size_t(r) * cols + j] != 0)
                edges.push_back({r, j, c[std::size_t(r) * cols + j]});
    return edges;
}

} // namespace

class TestAssignmentSolver : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void matchesBruteForce_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::newRow("integer costs with ties") << "ties";
        QTest::newRow("-IoU with zero rows") << "iou";
        QTest::newRow("real costs") << "real";
    }
    void matchesBruteForce()
    {
        QFETCH(QString, kind);
        hp::bench::SynthRandom rng(42);
        AssignmentSolver solver;
        for (int trial = 0; trial < 600; ++trial) {
            const int rows = rng.below(7);
            const int cols = rng.below(7);
            const std::vector<double> c = randomMatrix(rng, rows, cols, kind);
            const std::span<const int> a = solver.solve(c, rows, cols);
            QCOMPARE(int(a.size()), rows);
            std::vector<char> used(std::size_t(cols), 0);
            int pairs = 0;
            double sum = 0;
            for (int r = 0; r < rows; ++r) {
                if (a[r] < 0)
                    continue;
                QVERIFY(a[r] < cols);
                QVERIFY2(!used[a[r]], "a column is assigned twice");
                used[a[r]] = 1;
                ++pairs;
                sum += c[std::size_t(r) * cols + a[r]];
            }
            QCOMPARE(pairs, std::min(rows, cols));
            QVERIFY2(std::abs(sum - bruteForce(c, rows, cols)) < 1e-9,
                     qPrintable(QStringLiteral("trial %1 (%2 x %3) not optimal")
                                    .arg(trial)
                                    .arg(rows)
                                    .arg(cols)));
        }
    }

    void constantMatrixGivesIdentity()
    {
        // scipy's documented choice for a constant matrix (rows in order take columns 0, 1, ..).
        AssignmentSolver solver;
        const std::vector<double> zeros(12, 0.0);
        const std::span<const int> wide = solver.solve(zeros, 3, 4);
        QCOMPARE(std::vector<int>(wide.begin(), wide.end()), (std::vector<int>{0, 1, 2}));
        const std::span<const int> tall = solver.solve(zeros, 4, 3);
        QCOMPARE(std::vector<int>(tall.begin(), tall.end()), (std::vector<int>{0, 1, 2, -1}));
    }

    void emptyMatrices()
    {
        AssignmentSolver solver;
        QCOMPARE(int(solver.solve({}, 0, 0).size()), 0);
        QCOMPARE(int(solver.solve({}, 0, 5).size()), 0);
        const std::span<const int> noCols = solver.solve({}, 3, 0);
        QCOMPARE(std::vector<int>(noCols.begin(), noCols.end()), (std::vector<int>{-1, -1, -1}));
    }

    void rejectsBadInput_data()
    {
        QTest::addColumn<double>("value");
        QTest::addColumn<int>("size");
        QTest::newRow("NaN cost") << std::numeric_limits<double>::quiet_NaN() << 4;
        QTest::newRow("infinite cost") << -std::numeric_limits<double>::infinity() << 4;
        QTest::newRow("size mismatch") << 0.0 << 3;
    }
    void rejectsBadInput()
    {
        QFETCH(double, value);
        QFETCH(int, size);
        std::vector<double> c(std::size_t(size), 0.0);
        c[0] = value;
        AssignmentSolver solver;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, solver.solve(c, 2, 2));
    }

    // Whenever the sparse fast path answers, its pairs are the solver's non-zero pairs; it
    // declines exact ties (where only the solver's tie-breaking decides) and big clusters.
    void sparseAgreesWithSolver_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<double>("density");
        QTest::addColumn<int>("minAnswered"); // of 1500 trials
        QTest::newRow("-IoU, sparse") << "iou" << 0.15 << 1400;
        QTest::newRow("-IoU, denser (bigger clusters)") << "iou" << 0.35 << 1000;
        QTest::newRow("costs -0.5 or -1: many exact ties") << "ties" << 0.3 << 700;
    }
    void sparseAgreesWithSolver()
    {
        QFETCH(QString, kind);
        QFETCH(double, density);
        QFETCH(int, minAnswered);
        hp::bench::SynthRandom rng(11);
        AssignmentSolver solver;
        SparseAssignment sparse;
        int answered = 0, declined = 0;
        for (int trial = 0; trial < 1500; ++trial) {
            const int rows = rng.below(9);
            const int cols = rng.below(9);
            std::vector<double> c(std::size_t(rows) * cols, 0.0);
            for (double& v : c)
                if (rng.uniform() < density)
                    v = kind == "ties" ? -0.5 * double(1 + rng.below(2)) : -rng.uniform(0.01, 1);
            const std::vector<CostEdge> edges = edgesOf(c, rows, cols);
            std::vector<int> fast(std::size_t(rows), -2);
            if (!sparse.solve(edges, rows, cols, fast)) {
                ++declined;
                continue;
            }
            ++answered;
            const std::span<const int> a = solver.solve(c, rows, cols);
            for (int r = 0; r < rows; ++r) {
                const int expected = a[r] >= 0 && c[std::size_t(r) * cols + a[r]] != 0 ? a[r] : -1;
                QVERIFY2(fast[std::size_t(r)] == expected,
                         qPrintable(QStringLiteral("trial %1 (%2 x %3), row %4: %5, solver %6")
                                        .arg(trial)
                                        .arg(rows)
                                        .arg(cols)
                                        .arg(r)
                                        .arg(fast[std::size_t(r)])
                                        .arg(expected)));
            }
        }
        QVERIFY2(answered >= minAnswered, qPrintable(QString::number(answered)));
        QVERIFY(declined > 0);
    }

    void sparseDeclinesTiesAndBigClusters()
    {
        SparseAssignment sparse;
        std::vector<int> out(8);
        // One track overlapping two objects equally: the solver's tie-breaking decides.
        const std::vector<CostEdge> tie{{0, 0, -0.5}, {0, 1, -0.5}};
        QVERIFY(!sparse.solve(tie, 1, 2, out));
        const std::vector<CostEdge> clear{{0, 0, -0.5}, {0, 1, -0.6}, {1, 3, -0.2}};
        QVERIFY(sparse.solve(clear, 2, 4, out));
        QCOMPARE(out[0], 1);
        QCOMPARE(out[1], 3);
        // 8 x 8 all overlapping: far more matchings than kMaxMatchings.
        hp::bench::SynthRandom rng(3);
        std::vector<CostEdge> dense;
        for (int r = 0; r < 8; ++r)
            for (int j = 0; j < 8; ++j)
                dense.push_back({r, j, -rng.uniform(0.1, 1)});
        QVERIFY(!sparse.solve(dense, 8, 8, out));
    }

    // Ties decide which track keeps which object; check the choice against scipy itself.
    void agreesWithScipyOnTies()
    {
        HP_REQUIRE_PYTHON("scipy numpy");
        hp::bench::SynthRandom rng(7);
        std::ostringstream input;
        std::vector<std::vector<int>> ours;
        AssignmentSolver solver;
        const QStringList kinds{"ties", "iou", "real"};
        for (int trial = 0; trial < 300; ++trial) {
            const int rows = 1 + rng.below(7);
            const int cols = 1 + rng.below(7);
            const std::vector<double> c = randomMatrix(rng, rows, cols, kinds[trial % 3]);
            input << rows << ' ' << cols;
            for (const double v : c)
                input << ' ' << std::setprecision(17) << v;
            input << '\n';
            const std::span<const int> a = solver.solve(c, rows, cols);
            ours.emplace_back(a.begin(), a.end());
        }
        const QString script =
            QStringLiteral("import sys, numpy as np\n"
                           "from scipy.optimize import linear_sum_assignment\n"
                           "for line in sys.stdin:\n"
                           "    v = line.split(); r, c = int(v[0]), int(v[1])\n"
                           "    m = np.array([float(x) for x in v[2:]]).reshape(r, c)\n"
                           "    a = [-1] * r\n"
                           "    for i, j in zip(*linear_sum_assignment(m)): a[i] = int(j)\n"
                           "    print(' '.join(map(str, a)))\n");
        QByteArray out;
        QString error;
        QVERIFY2(
            hp::test::runPython({"-c", script}, QByteArray::fromStdString(input.str()), out, error),
            qPrintable(error));
        const QList<QByteArray> lines = out.trimmed().split('\n');
        QCOMPARE(lines.size(), qsizetype(ours.size()));
        for (std::size_t t = 0; t < ours.size(); ++t) {
            std::vector<int> theirs;
            for (const QByteArray& v : lines[qsizetype(t)].split(' '))
                theirs.push_back(v.toInt());
            QVERIFY2(theirs == ours[t],
                     qPrintable(QStringLiteral("trial %1 differs from scipy: %2")
                                    .arg(t)
                                    .arg(QString::fromUtf8(lines[qsizetype(t)]))));
        }
    }
};

QTEST_GUILESS_MAIN(TestAssignmentSolver)
#include "tst_assignmentsolver.moc"
