// SPDX-License-Identifier: GPL-3.0-or-later
// `eval states --scores` on the real EPIC-STATES labels (../shared/data): the reference's
// per-state counts, equality with the Python/sklearn metric, and the error paths.
#include "core/base/error.h"
#include "core/eval/statesbenchmark.h"

#include "pythonreference.h"
#include "testsupport.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <set>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

fs::path labelsCsv()
{
    return hp::test::sharedDataDir() / "epic-states" / "epic-states-annotations.csv";
}

/// A scores CSV with one row per file of `samples`: pseudo-random, with a weak pull towards the
/// truth so that APs are neither chance nor perfect; columns in an order of their own.
void writeScores(const fs::path& out, const std::vector<StatesSample>& samples,
                 const std::function<void(std::ofstream&)>& extra = {})
{
    std::ofstream f(out);
    f << "whole,file,close,cooked,cut,inhand,open,outofhand,peeled,raw,unpeeled,note\n";
    const ObjectState order[] = {ObjectState::Whole,     ObjectState::Close,  ObjectState::Cooked,
                                 ObjectState::Cut,       ObjectState::Inhand, ObjectState::Open,
                                 ObjectState::Outofhand, ObjectState::Peeled, ObjectState::Raw,
                                 ObjectState::Unpeeled};
    std::uint32_t h = 1;
    std::set<std::string> written; // a crop listed twice in the labels gets one score row
    for (const StatesSample& s : samples) {
        if (!written.insert(s.file).second)
            continue;
        std::vector<std::string> cells;
        for (ObjectState k : order) {
            h = h * 1664525u + 1013904223u;
            const double noise = double(h >> 8) / double(1u << 24);
            const double v = 0.7 * noise + 0.3 * ((s.states & stateBit(k)) != 0);
            cells.push_back(std::to_string(std::round(v * 1000) / 1000)); // ties on purpose
        }
        f << cells[0] << ',' << s.file;
        for (std::size_t i = 1; i < cells.size(); ++i)
            f << ',' << cells[i];
        f << ",x\n";
    }
    if (extra)
        extra(f);
}

void expectError(const std::function<void()>& run, const fs::path& file, const QString& message)
{
    try {
        run();
        QFAIL("no error");
    } catch (const Error& e) {
        const QString what = QString::fromUtf8(e.what());
        QVERIFY2(what.startsWith(QString::fromStdString(file.string())), qPrintable(what));
        QVERIFY2(what.contains(message), qPrintable(what));
    }
}

} // namespace

class TestStatesBenchmark : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void countsAreTheReferences()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        const std::vector<StatesSample> test = readStatesSplit(labelsCsv(), "test");
        QCOMPARE(test.size(), std::size_t(4876));
        QCOMPARE(readStatesSplit(labelsCsv(), "val").size(), std::size_t(4040));
        QTemporaryDir dir;
        const fs::path scores = hp::test::path(dir, "scores.csv");
        writeScores(scores, test);
        const StatesReport r = evaluateStatesScores(labelsCsv(), scores, "test");
        // reference.md §4.3: test positives / opposite-state negatives.
        const std::pair<std::int64_t, std::int64_t> expected[] = {
            {633, 1454},  {245, 783}, {496, 350}, {1861, 1226}, {1459, 628},
            {1227, 1860}, {465, 186}, {783, 245}, {186, 465},   {351, 495}};
        for (std::size_t k = 0; k < kObjectStateCount; ++k) {
            QCOMPARE(r.result.states[k].positives, expected[k].first);
            QCOMPARE(r.result.states[k].negatives, expected[k].second);
            QVERIFY(r.result.states[k].ap);
        }
        QCOMPARE(statesReportJson(r)["ap"].size(), std::size_t(10));
    }

    void matchesPythonReference()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        QTemporaryDir dir;
        const fs::path scores = hp::test::path(dir, "scores.csv");
        writeScores(scores, readStatesSplit(labelsCsv(), "val"));
        const nlohmann::json ours =
            statesReportJson(evaluateStatesScores(labelsCsv(), scores, "val"));
        QString skip, error;
        const auto reference = hp::test::runPythonReference(
            QStringLiteral("states_reference.py"),
            {"--labels", QString::fromStdString(labelsCsv().string()), "--scores",
             QString::fromStdString(scores.string()), "--split", "val"},
            skip, error);
        if (!skip.isEmpty())
            QSKIP(qPrintable(skip));
        QVERIFY2(reference, qPrintable(error));
        QCOMPARE(ours["ap"].size(), (*reference)["ap"].size());
        for (const auto& [state, ap] : (*reference)["ap"].items())
            QVERIFY2(std::abs(ours["ap"][state].get<double>() - ap.get<double>()) < 1e-12,
                     state.c_str());
        QVERIFY(std::abs(ours["mAP"].get<double>() - (*reference)["mAP"].get<double>()) < 1e-12);
        QCOMPARE(ours["samples"], (*reference)["samples"]);
    }

    void badScoresGiveClearErrors_data()
    {
        QTest::addColumn<int>("damage");
        QTest::addColumn<QString>("message");
        QTest::newRow("missing rows") << 0 << "no scores for 2 of the 4040 val crops";
        QTest::newRow("not a number") << 1 << "close: ";
        QTest::newRow("NaN") << 2 << "score is nan";
        QTest::newRow("conflicting duplicate") << 3 << "appears twice with different scores";
        QTest::newRow("missing column") << 4 << "no column 'cooked'";
    }
    void badScoresGiveClearErrors()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        QFETCH(int, damage);
        QFETCH(QString, message);
        std::vector<StatesSample> val = readStatesSplit(labelsCsv(), "val");
        QTemporaryDir dir;
        const fs::path scores = hp::test::path(dir, "scores.csv");
        const std::string first = val.front().file;
        switch (damage) {
        case 0:
            val.erase(val.begin(), val.begin() + 2);
            writeScores(scores, val);
            break;
        case 1:
            writeScores(scores, val, [&](std::ofstream& f) {
                f << "0.1," << first << ",high,0,0,0,0,0,0,0,0,x\n";
            });
            break;
        case 2:
            writeScores(scores, val, [&](std::ofstream& f) {
                f << "nan," << first << ",0,0,0,0,0,0,0,0,0,x\n";
            });
            break;
        case 3:
            writeScores(scores, val, [&](std::ofstream& f) {
                f << "0.5," << first << ",0.25,0,0,0,0,0,0,0,0,x\n";
            });
            break;
        case 4:
            std::ofstream(scores) << "file,open,close\na.jpg,1,0\n";
            break;
        }
        expectError([&] { evaluateStatesScores(labelsCsv(), scores, "val"); }, scores, message);
    }

    void refusesOtherSplits()
    {
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, readStatesSplit("x.csv", "validation"));
    }
};

QTEST_GUILESS_MAIN(TestStatesBenchmark)
#include "tst_statesbenchmark.moc"
