// SPDX-License-Identifier: GPL-3.0-or-later
// EPIC-STATES labelling rules, Python-exact JSON, and the crop box and file writers checked
// against the released files.
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/io/csv.h"
#include "core/io/epic.h"
#include "core/labels/epicstatesexport.h"
#include "core/labels/pythonjson.h"
#include "core/labels/statelabel.h"

#include "testsupport.h"

using namespace hp;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> names(const QString& text)
{
    return core::parseStateList(text.toStdString());
}

QString joined(const std::vector<std::string>& states)
{
    return QString::fromStdString(core::formatStateList(states));
}

const std::vector<std::string> kOnion = {"inhand", "outofhand", "raw",      "cooked",   "whole",
                                         "cut",    "peeled",    "unpeeled", "ambiguous"};

} // namespace

class TestStateLabel : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void keysFollowTheRules_data()
    {
        QTest::addColumn<QString>("before");
        QTest::addColumn<QString>("key");
        QTest::addColumn<QString>("after");
        QTest::newRow("first state") << ""
                                     << "raw"
                                     << "raw";
        QTest::newRow("second state, schema order") << "cut"
                                                    << "inhand"
                                                    << "inhand,cut";
        QTest::newRow("toggle off") << "inhand,raw"
                                    << "raw"
                                    << "inhand";
        QTest::newRow("opposite clears inhand") << "inhand,raw"
                                                << "outofhand"
                                                << "outofhand,raw";
        QTest::newRow("opposite clears raw") << "inhand,raw"
                                             << "cooked"
                                             << "inhand,cooked";
        QTest::newRow("whole/cut") << "whole,peeled"
                                   << "cut"
                                   << "cut,peeled";
        QTest::newRow("peeled/unpeeled") << "peeled"
                                         << "unpeeled"
                                         << "unpeeled";
        QTest::newRow("ambiguous clears the rest") << "inhand,raw,cut"
                                                   << "ambiguous"
                                                   << "ambiguous";
        QTest::newRow("a state clears ambiguous") << "ambiguous"
                                                  << "whole"
                                                  << "whole";
        QTest::newRow("ambiguous toggles off") << "ambiguous"
                                               << "ambiguous"
                                               << "";
        QTest::newRow("imported order is normalised") << "raw,inhand"
                                                      << "cut"
                                                      << "inhand,raw,cut";
        QTest::newRow("a state outside the schema goes last") << "folded"
                                                              << "raw"
                                                              << "raw,folded";
    }
    void keysFollowTheRules()
    {
        QFETCH(QString, before);
        QFETCH(QString, key);
        QFETCH(QString, after);
        QCOMPARE(joined(core::toggleState(names(before), key.toStdString(), kOnion)), after);
    }

    void parsesLabelsAsSets()
    {
        QCOMPARE(joined(names(" open, close,open,,")), QStringLiteral("open,close"));
        QVERIFY(core::sameStateSet("inhand,close", "close,inhand,close"));
        QVERIFY(!core::sameStateSet("inhand", "inhand,close"));
        QCOMPARE(QString::fromUtf8(core::oppositeStateName("open").data()),
                 QStringLiteral("close"));
        QVERIFY(core::oppositeStateName("ambiguous").empty());
        // Set by value: the later of two opposites wins; ambiguous only alone.
        QCOMPARE(joined(core::normalizeStates(names("open,close,inhand"),
                                              std::vector<std::string>{"open", "close", "inhand"})),
                 QStringLiteral("close,inhand"));
        QCOMPARE(joined(core::normalizeStates(names("raw,ambiguous"), kOnion)),
                 QStringLiteral("ambiguous"));
    }

    /// pythonJsonDumps against Python's json.dumps on awkward values.
    void dumpsLikePython()
    {
        ordered_json v;
        v["z"] = 1;
        v["a"] = {1.0, 0.5, 1e-5, 1e16, 123456789.25, -0.0001, 1e22, 3.14159, -7};
        v["s"] = "quote \" backslash \\ tab \t nl \n ctrl \x01 é 😀";
        v["n"] = nullptr;
        v["b"] = {true, false};
        v["o"] = ordered_json::object();
        const std::string ours = core::pythonJsonDumps(v);
        QCOMPARE(QString::fromStdString(ours.substr(0, 28)),
                 QStringLiteral(R"({"z": 1, "a": [1.0, 0.5, 1e-)"));
        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3")))
            QSKIP("no /usr/bin/python3");
        QProcess py;
        py.start(QStringLiteral("/usr/bin/python3"),
                 {QStringLiteral("-c"),
                  QStringLiteral("import json,sys; d=json.loads(sys.stdin.read()); "
                                 "sys.stdout.write(json.dumps(d))")});
        py.write(QByteArray::fromStdString(v.dump()));
        py.closeWriteChannel();
        QVERIFY(py.waitForFinished(30000));
        QCOMPARE(QString::fromUtf8(py.readAllStandardOutput()), QString::fromStdString(ours));
    }

    void refusesBadUtf8()
    {
        ordered_json v = std::string("\xc3");
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, core::pythonJsonDumps(v));
    }

    void writesCsvRows()
    {
        const std::vector<core::EpicStatesCsvRow> rows = {
            {0, "bottle", "close,inhand", "a.jpg", "validation", "P07"},
            {1, "microwave/oven", "open", "b.jpg", "test", "P02"}};
        QCOMPARE(QString::fromStdString(core::epicStatesCsv(rows)),
                 QStringLiteral(",object,state,file,split,pid\n"
                                "0,bottle,\"close,inhand\",a.jpg,validation,P07\n"
                                "1,microwave/oven,open,b.jpg,test,P02\n"));
    }

    void writesEntriesInTheReleasedForm()
    {
        const std::array<std::int64_t, 4> box = {1189, 499, 1803, 1079};
        const std::array<std::int64_t, 4> epic[] = {{696, 1240, 220, 512}};
        const auto entry = core::epicStatesEntry(28, "bottle", "P07", "P07_09", 17041, epic, box);
        const std::string json =
            core::epicStatesJson(std::vector<std::pair<std::string, std::string>>{
                {"a.jpg", core::pythonJsonDumps(entry)}});
        QCOMPARE(QString::fromStdString(json),
                 QStringLiteral(R"({"a.jpg": {"noun_class": 28, "noun": "bottle", )"
                                R"("participant_id": "P07", "video_id": "P07_09", "frame": 17041, )"
                                R"("bounding_boxes": "[(696, 1240, 220, 512)]", )"
                                R"("bb_epicstates": [1189, 499, 1803, 1079]}})"));
        QVERIFY_THROWS_EXCEPTION(
            core::InvalidArgument,
            core::epicStatesJson(std::vector<std::pair<std::string, std::string>>{
                {"a.jpg", "{}"}, {"a.jpg", "{}"}}));
    }

    /// The crop box rule gives the released bb_epicstates of the 1920x1080 single-box entries,
    /// and the released JSON re-serialises byte for byte.
    void matchesTheReleasedFiles()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states.json");
        const fs::path dir = test::sharedDataDir() / "epic-states";
        const std::string text = core::readFile(dir / "epic-states.json");
        const ordered_json all = ordered_json::parse(text);
        int checked = 0, matched = 0;
        std::vector<std::pair<std::string, std::string>> entries;
        for (const auto& [file, e] : all.items()) {
            entries.emplace_back(file, core::pythonJsonDumps(e));
            const std::string boxes = e["bounding_boxes"].get<std::string>();
            if (std::count(boxes.begin(), boxes.end(), '(') != 1)
                continue;
            long t, l, h, w;
            QCOMPARE(std::sscanf(boxes.c_str(), "[(%ld, %ld, %ld, %ld)]", &t, &l, &h, &w), 4);
            const auto ours = core::epicStatesCropBox(
                {double(l), double(t), double(l + w), double(t + h)}, 1920, 1080);
            const auto theirs = e["bb_epicstates"].get<std::array<std::int64_t, 4>>();
            ++checked;
            matched += ours == theirs;
        }
        // The others are on 1280x720 and 1920x1440 frames (reference §4.1).
        QCOMPARE(checked, 13795);
        QCOMPARE(matched, 13765);
        QVERIFY(core::epicStatesJson(entries) == text);
    }
};

QTEST_GUILESS_MAIN(TestStateLabel)
#include "tst_statelabel.moc"
