// SPDX-License-Identifier: GPL-3.0-or-later
// AP semantics against NumPy / scikit-learn on Debian's /usr/bin/python3 (skipped when absent),
// plus hand-computed cases that need no Python.
#include "core/base/error.h"
#include "core/eval/averageprecision.h"
#include "core/eval/numpyargsort.h"
#include "core/eval/statesmetric.h"

#include "testsupport.h"

#include <QJsonArray>
#include <QJsonDocument>

#include <cmath>
#include <random>

using namespace hp::core;

namespace {

QJsonArray toJson(const std::vector<double>& v)
{
    QJsonArray a;
    for (double x : v)
        a.append(x);
    return a;
}

template <typename Int>
QJsonArray toJsonInts(const std::vector<Int>& v)
{
    QJsonArray a;
    for (Int x : v)
        a.append(qint64(x));
    return a;
}

/// Recall-like arrays: non-increasing from 1 to 0 with runs of ties, as the reference sorts them.
std::vector<double> recallLike(std::mt19937& rng, int n)
{
    std::vector<double> v;
    double r = 1.0;
    std::uniform_int_distribution<int> run(1, 6);
    std::uniform_real_distribution<double> step(0.0, 2.0 / n);
    while (int(v.size()) < n - 1) {
        for (int k = run(rng); k > 0 && int(v.size()) < n - 1; --k)
            v.push_back(r);
        r = std::max(0.0, r - step(rng));
    }
    v.push_back(0.0);
    return v;
}

struct Cases {
    std::vector<std::vector<double>> argsortInputs;
    std::vector<std::pair<std::vector<double>, std::vector<std::uint8_t>>> stepInputs;
    std::vector<ScoreHistogram> histograms;
};

Cases makeCases()
{
    Cases c;
    std::mt19937 rng(7);
    for (int n : {2, 3, 15, 16, 17, 40, 100, 257, 300})
        for (int rep = 0; rep < 3; ++rep)
            c.argsortInputs.push_back(recallLike(rng, n));
    for (int n : {20, 64, 257, 500}) {
        std::uniform_int_distribution<int> few(0, 5);
        std::vector<double> v(static_cast<std::size_t>(n));
        for (double& x : v)
            x = few(rng) / 5.0;
        c.argsortInputs.push_back(v);
    }
    c.argsortInputs.push_back(std::vector<double>(100, 0.5));
    std::vector<double> pipe;
    for (int i = 0; i < 60; ++i)
        pipe.push_back(i < 30 ? i : 60 - i);
    c.argsortInputs.push_back(pipe);

    for (int rep = 0; rep < 12; ++rep) {
        std::uniform_int_distribution<int> levels(0, rep % 3 == 0 ? 4 : 1000);
        std::bernoulli_distribution positive(0.1 + 0.07 * rep);
        std::vector<double> s(std::size_t(50 + 40 * rep));
        std::vector<std::uint8_t> l(s.size());
        for (std::size_t i = 0; i < s.size(); ++i) {
            l[i] = positive(rng);
            s[i] = levels(rng) / 1000.0 + 0.3 * l[i] * (rep % 2);
        }
        l[0] = 1;
        c.stepInputs.emplace_back(s, l);
    }

    auto histogram = [&](int topEmpty, double zeroPositiveRate, bool noNegatives) {
        ScoreHistogram h;
        std::uniform_int_distribution<int> count(0, 400);
        std::bernoulli_distribution zero(zeroPositiveRate);
        for (int s = 0; s < 256; ++s) {
            h.negatives[std::size_t(s)] = noNegatives ? 0 : count(rng) * (255 - s) / 255;
            h.positives[std::size_t(s)] = zero(rng) ? 0 : count(rng) * s / 255;
        }
        for (int s = 255; s > 255 - topEmpty; --s)
            h.positives[std::size_t(s)] = 0; // a run of precision-0 points at recall 0
        return h;
    };
    c.histograms.push_back(histogram(0, 0.0, false));
    c.histograms.push_back(histogram(5, 0.0, false));
    c.histograms.push_back(histogram(0, 0.5, false)); // many ties in recall
    c.histograms.push_back(histogram(20, 0.8, false));
    c.histograms.push_back(histogram(0, 0.3, true));
    ScoreHistogram sparse; // a few occupied bins only
    sparse.positives[200] = 30;
    sparse.negatives[200] = 10;
    sparse.negatives[255] = 4;
    sparse.positives[3] = 2;
    sparse.negatives[0] = 100;
    c.histograms.push_back(sparse);
    return c;
}

} // namespace

class TestAveragePrecision : public QObject {
    Q_OBJECT

    Cases m_cases;
    QJsonArray m_results;
    QString m_skip;

private Q_SLOTS:
    void initTestCase()
    {
        m_cases = makeCases();
        QJsonArray jobs;
        for (const auto& v : m_cases.argsortInputs)
            jobs.append(QJsonObject{{"op", "argsort"}, {"values", toJson(v)}});
        for (const auto& [s, l] : m_cases.stepInputs)
            jobs.append(
                QJsonObject{{"op", "step_ap"}, {"scores", toJson(s)}, {"labels", toJsonInts(l)}});
        for (const ScoreHistogram& h : m_cases.histograms)
            jobs.append(QJsonObject{
                {"op", "trapezoid_ap"},
                {"positives",
                 toJsonInts(std::vector<std::int64_t>(h.positives.begin(), h.positives.end()))},
                {"negatives",
                 toJsonInts(std::vector<std::int64_t>(h.negatives.begin(), h.negatives.end()))}});
        QTemporaryDir dir;
        QFile file(dir.filePath(QStringLiteral("jobs.json")));
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(QJsonDocument(jobs).toJson(QJsonDocument::Compact));
        file.close();
        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3"))) {
            m_skip = QStringLiteral("/usr/bin/python3 not found");
            return;
        }
        QProcess p;
        p.start(
            QStringLiteral("/usr/bin/python3"),
            {QStringLiteral(HP_SOURCE_DIR "/tests/core/eval/eval_reference.py"), file.fileName()});
        QVERIFY(p.waitForFinished(120000));
        if (p.exitCode() == 3) {
            m_skip = QString::fromUtf8(p.readAllStandardError());
            return;
        }
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
        m_results = QJsonDocument::fromJson(p.readAllStandardOutput()).array();
        QCOMPARE(m_results.size(), jobs.size());
    }

    void argsortMatchesNumpy()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        for (std::size_t i = 0; i < m_cases.argsortInputs.size(); ++i) {
            const std::vector<std::size_t> ours = numpyArgsort(m_cases.argsortInputs[i]);
            const QJsonArray numpy = m_results[int(i)].toArray();
            QCOMPARE(qsizetype(ours.size()), numpy.size());
            for (std::size_t k = 0; k < ours.size(); ++k)
                QVERIFY2(qint64(ours[k]) == numpy[int(k)].toInteger(),
                         qPrintable(QStringLiteral("array %1 (n=%2) differs at %3")
                                        .arg(i)
                                        .arg(ours.size())
                                        .arg(k)));
        }
    }

    void stepApMatchesSklearn()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        const int offset = int(m_cases.argsortInputs.size());
        for (std::size_t i = 0; i < m_cases.stepInputs.size(); ++i) {
            const auto& [s, l] = m_cases.stepInputs[i];
            const double sklearn = m_results[offset + int(i)].toDouble();
            const std::optional<double> ours = averagePrecision(s, l);
            QVERIFY(ours.has_value());
            QVERIFY2(
                std::abs(*ours - sklearn) < 1e-12,
                qPrintable(QStringLiteral("case %1: %2 vs %3").arg(i).arg(*ours).arg(sklearn)));
        }
    }

    void trapezoidApMatchesReference()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        const int offset = int(m_cases.argsortInputs.size() + m_cases.stepInputs.size());
        for (std::size_t i = 0; i < m_cases.histograms.size(); ++i) {
            const double reference = m_results[offset + int(i)].toDouble();
            const double ours =
                trapezoidAveragePrecision(precisionRecallCurve(m_cases.histograms[i]));
            QVERIFY2(std::abs(ours - reference) < 1e-12,
                     qPrintable(
                         QStringLiteral("histogram %1: %2 vs %3").arg(i).arg(ours).arg(reference)));
        }
    }

    void stepApByHand()
    {
        // Ranked: 0.9 pos, 0.8 neg, 0.7 pos -> 0.5·1 + 0.5·(2/3).
        const std::vector<double> s{0.7, 0.9, 0.8};
        const std::vector<std::uint8_t> l{1, 1, 0};
        QCOMPARE(*averagePrecision(s, l), 0.5 + 0.5 * 2.0 / 3.0);
        // Ties are one threshold: both at 0.5 -> precision 1/2 at recall 1.
        QCOMPARE(*averagePrecision(std::vector<double>{0.5, 0.5}, std::vector<std::uint8_t>{1, 0}),
                 0.5);
        QVERIFY(
            !averagePrecision(std::vector<double>{0.1}, std::vector<std::uint8_t>{0}).has_value());
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, averagePrecision(std::vector<double>{NAN},
                                                                   std::vector<std::uint8_t>{1}));
    }

    void curveIsTruncatedAtFullRecall()
    {
        ScoreHistogram h;
        h.positives[200] = 3;
        h.negatives[200] = 1;
        h.negatives[100] = 5; // below full recall: 1.0.1 drops this point
        h.negatives[255] = 2; // above every positive: precision 0 at recall 0
        const std::vector<PrPoint> curve = precisionRecallCurve(h);
        QCOMPARE(curve.size(), std::size_t(3));
        QCOMPARE(curve[0].recall, 1.0);
        QCOMPARE(curve[0].precision, 3.0 / 6.0);
        QCOMPARE(curve[1].recall, 0.0);
        QCOMPARE(curve[1].precision, 0.0);
        QCOMPARE(curve[2].precision, 1.0);
        // Sorted by recall the two recall-0 points keep NumPy's order: (0,0) then (0,1) here,
        // so the trapezoid runs from precision 1 at recall 0 to 0.5 at recall 1.
        QCOMPARE(trapezoidAveragePrecision(curve), 0.75);
        QVERIFY(std::isnan(trapezoidAveragePrecision(precisionRecallCurve(ScoreHistogram{}))));
    }

    void statesMetricUsesOppositeNegatives()
    {
        // Four samples; scores only matter for the class column being checked.
        const std::vector<StateSet> labels{
            StateSet(stateBit(ObjectState::Open) | stateBit(ObjectState::Inhand)),
            stateBit(ObjectState::Close),
            StateSet(stateBit(ObjectState::Open) | stateBit(ObjectState::Close)), // both: positive
            stateBit(ObjectState::Raw), // neither open nor close: not in the open/close APs
        };
        std::vector<double> scores(labels.size() * kObjectStateCount, 0.0);
        auto set = [&](std::size_t i, ObjectState s, double v) {
            scores[i * kObjectStateCount + std::size_t(s)] = v;
        };
        set(0, ObjectState::Open, 0.9);
        set(1, ObjectState::Open, 0.8);
        set(2, ObjectState::Open, 0.1);
        set(3, ObjectState::Open, 1.0); // would rank first if it counted
        const StatesApResult r = statesAveragePrecision(labels, scores);
        const StateAp& open = r.states[std::size_t(ObjectState::Open)];
        QCOMPARE(open.positives, std::int64_t(2));
        QCOMPARE(open.negatives, std::int64_t(1));
        QCOMPARE(*open.ap, 0.5 + 0.5 * 2.0 / 3.0);
        // inhand has a positive but no outofhand sample; raw has no cooked one: both skipped.
        QVERIFY(!r.states[std::size_t(ObjectState::Inhand)].ap);
        QVERIFY(!r.states[std::size_t(ObjectState::Raw)].ap);
        QVERIFY(r.states[std::size_t(ObjectState::Close)].ap);
        const double expected = (*open.ap + *r.states[std::size_t(ObjectState::Close)].ap) / 2;
        QCOMPARE(*r.mAP, expected);
        QCOMPARE(oppositeState(ObjectState::Whole), ObjectState::Cut);
        QCOMPARE(*parseStateName("outofhand"), ObjectState::Outofhand);
        QVERIFY(!parseStateName("ambiguous"));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 statesAveragePrecision(labels, std::vector<double>(7)));
    }
};

QTEST_GUILESS_MAIN(TestAveragePrecision)
#include "tst_averageprecision.moc"
