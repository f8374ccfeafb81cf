// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/io/acp.h"
#include "core/io/csv.h"
#include "core/io/epic.h"
#include "core/io/pickle.h"

#include "iotestutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <map>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

fs::path writeText(const QTemporaryDir& dir, const char* name, const std::string& text)
{
    const fs::path file = hp::test::path(dir, name);
    writeFileAtomic(file, text);
    return file;
}

} // namespace

class TestCsv : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void parsesRfc4180()
    {
        const std::string text = "\xEF\xBB\xBF"
                                 "a,b,c\r\n"
                                 "1,\"x, y\",\"say \"\"hi\"\"\"\r\n"
                                 "\n"
                                 "2,\"two\nlines\",\r\n"
                                 "3,,last";
        const CsvTable t = CsvTable::parse(text, "mem.csv");
        QCOMPARE(t.header(), (std::vector<std::string>{"a", "b", "c"}));
        QCOMPARE(t.rows().size(), std::size_t(3));
        QCOMPARE(t.rows()[0].fields, (std::vector<std::string>{"1", "x, y", "say \"hi\""}));
        QCOMPARE(t.rows()[1].fields, (std::vector<std::string>{"2", "two\nlines", ""}));
        QCOMPARE(t.rows()[1].line, std::int64_t(4));
        QCOMPARE(t.rows()[2].line, std::int64_t(6));
        QCOMPARE(t.rows()[2].fields[2], std::string("last"));
        QCOMPARE(t.column("c"), std::size_t(2));
        QVERIFY_THROWS_EXCEPTION(FileError, t.column("d"));
    }

    void quotesForOutput()
    {
        QCOMPARE(csvQuote("close,inhand"), std::string("\"close,inhand\""));
        QCOMPARE(csvQuote("plain"), std::string("plain"));
        QCOMPARE(csvQuote("a\"b"), std::string("\"a\"\"b\""));
        const std::string row = csvQuote("x,\"y\"\n") + "," + csvQuote("z");
        QCOMPARE(CsvTable::parse("h1,h2\n" + row, "m").rows()[0].fields,
                 (std::vector<std::string>{"x,\"y\"\n", "z"}));
    }

    void reportsLineNumbers_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("message");
        QTest::newRow("field count") << "a,b\n1,2\n3\n"
                                     << "bad.csv:3: expected 2 fields, got 1";
        QTest::newRow("unterminated quote") << "a,b\n1,2\n3,\"open\n4,5\n"
                                            << "bad.csv:3: unterminated quoted field";
        QTest::newRow("text after quote") << "a,b\n\"x\"y,2\n"
                                          << "bad.csv:2: text after a closing quote";
        QTest::newRow("empty") << ""
                               << "bad.csv: empty CSV file";
    }
    void reportsLineNumbers()
    {
        QFETCH(QString, text);
        QFETCH(QString, message);
        try {
            CsvTable::parse(text.toStdString(), "bad.csv");
            QFAIL("malformed CSV accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).startsWith(message), e.what());
        }
    }

    void epicVideoIds_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("participant");
        QTest::newRow("EPIC-100") << "P01_11"
                                  << "P01";
        QTest::newRow("three-digit video") << "P02_109"
                                           << "P02";
        QTest::newRow("no underscore") << "P0111"
                                       << "";
        QTest::newRow("letters") << "PXX_11"
                                 << "";
        QTest::newRow("suffix") << "P01_11.mp4"
                                << "";
        QTest::newRow("empty video") << "P01_"
                                     << "";
    }
    void epicVideoIds()
    {
        QFETCH(QString, text);
        QFETCH(QString, participant);
        const auto name = parseEpicVideoId(text.toStdString());
        QCOMPARE(name.has_value(), !participant.isEmpty());
        if (name)
            QCOMPARE(QString::fromStdString(name->participant), participant);
    }

    void readsRealEpicFiles()
    {
        HP_REQUIRE_SHARED_DATA("epic-kitchens/EPIC_100_video_info.csv");
        const auto dir = hp::test::sharedDataDir() / "epic-kitchens";
        const auto info = readEpicVideoInfo(dir / "EPIC_100_video_info.csv");
        QCOMPARE(info.size(), std::size_t(700));
        std::map<long, int> byFps;
        for (const auto& v : info)
            ++byFps[std::lround(v.fps * 100)];
        QCOMPARE(byFps[5994], 423); // reference 1c
        QCOMPARE(byFps[5000], 268);
        QCOMPARE(info[0].videoId, std::string("P01_01"));
        QCOMPARE(info[0].width, 1920);
        QCOMPARE(info[0].height, 1080);

        const auto narrations = readEpicNarrations(dir / "EPIC_100_validation.csv");
        QCOMPARE(narrations.size(), std::size_t(9668));
        QCOMPARE(narrations[0].narrationId, std::string("P01_11_0"));
        QCOMPARE(narrations[0].stopFrame, std::int64_t(113));
        QCOMPARE(narrations[0].verb, std::string("take"));
        QCOMPARE(narrations[0].nounClass, std::optional<std::int64_t>(2));
        QCOMPARE(narrations[0].allNouns, std::string("['plate']"));
    }

    void readsRealEpicStates()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        const auto rows = readEpicStatesCsv(hp::test::sharedDataDir() /
                                            "epic-states/epic-states-annotations.csv");
        QCOMPARE(rows.size(), std::size_t(14346));
        std::map<std::string, int> bySplit;
        for (const auto& r : rows)
            ++bySplit[r.split];
        QCOMPARE(bySplit["train"], 5430); // reference 4.1
        QCOMPARE(bySplit["validation"], 4040);
        QCOMPARE(bySplit["test"], 4876);
        QCOMPARE(rows[0].state, std::string("close,inhand"));
        QCOMPARE(rows[0].file, std::string("00023481_P07_09_17041_17521_0_-2_0.jpg"));
    }

    void refusesMalformedEpicRows_data()
    {
        QTest::addColumn<int>("kind");
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("message");
        const QString narrationHeader =
            QStringLiteral("narration_id,video_id,start_frame,stop_frame\n");
        QTest::newRow("frame not a number")
            << 0 << narrationHeader + "P01_11_0,P01_11,1,113\nP01_11_1,P01_11,x,5\n"
            << ":3: start_frame: expected an integer, got 'x'";
        QTest::newRow("stop before start") << 0 << narrationHeader + "P01_11_0,P01_11,50,10\n"
                                           << ":2: frames 50..10";
        QTest::newRow("bad video id") << 0 << narrationHeader + "a,kitchen,1,2\n"
                                      << ":2: 'kitchen' is not an EPIC video id";
        QTest::newRow("missing column") << 0 << QStringLiteral("narration_id,video_id\na,P01_11\n")
                                        << "no column 'start_frame'";
        QTest::newRow("resolution")
            << 1 << QStringLiteral("video_id,duration,fps,resolution\nP01_01,1.0,50,1920-1080\n")
            << ":2: resolution: '1920-1080' is not WIDTHxHEIGHT";
        QTest::newRow("fps zero")
            << 1 << QStringLiteral("video_id,duration,fps,resolution\nP01_01,1.0,0,1920x1080\n")
            << ":2: fps, duration or resolution out of range";
        const QString statesHeader = QStringLiteral(",object,state,file,split,pid\n");
        QTest::newRow("unknown state")
            << 2
            << statesHeader + "0,jar,open,a.jpg,train,P01\n1,jar,\"open,ajar\",b.jpg,train,P01\n"
            << ":3: unknown state 'ajar'";
        QTest::newRow("bad split") << 2 << statesHeader + "0,jar,open,a.jpg,val,P01\n"
                                   << ":2: split 'val'";
        QTest::newRow("bad index") << 2 << statesHeader + "zero,jar,open,a.jpg,train,P01\n"
                                   << ":2: index: expected an integer, got 'zero'";
    }
    void refusesMalformedEpicRows()
    {
        QFETCH(int, kind);
        QFETCH(QString, text);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const fs::path file = writeText(dir, "in.csv", text.toStdString());
        try {
            if (kind == 0)
                readEpicNarrations(file);
            else if (kind == 1)
                readEpicVideoInfo(file);
            else
                readEpicStatesCsv(file);
            QFAIL("malformed row accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(message), e.what());
            QVERIFY(QString::fromUtf8(e.what()).startsWith(QString::fromStdString(file.string())));
        }
    }

    /// The five real ACP demo pickles decode to what demo_frames.json holds.
    void readsAcpDemoPickles()
    {
        HP_REQUIRE_SHARED_DATA("acp-demo/demo_frames.json");
        const auto dir = hp::test::sharedDataDir() / "acp-demo";
        QFile json(QString::fromStdString((dir / "demo_frames.json").string()));
        QVERIFY(json.open(QIODevice::ReadOnly));
        const QJsonObject all = QJsonDocument::fromJson(json.readAll()).object();
        QCOMPARE(all.size(), 5);
        auto box = [](const QJsonValue& v) {
            const QJsonArray a = v.toArray();
            return Box{a[0].toDouble(), a[1].toDouble(), a[2].toDouble(), a[3].toDouble()};
        };
        for (auto it = all.begin(); it != all.end(); ++it) {
            const AcpFrameRecord r = readAcpFramePickle(dir / it.key().toStdString());
            const QJsonObject e = it.value().toObject();
            QCOMPARE(r.videoId, e["video_id"].toString().toStdString());
            QCOMPARE(r.participantId, e["participant_id"].toString().toStdString());
            QCOMPARE(r.frameFile, e["frame_file"].toString().toStdString());
            QCOMPARE(r.leftHand.has_value(), !e["left_hand_ltrb"].isNull());
            if (r.leftHand)
                QVERIFY(*r.leftHand == box(e["left_hand_ltrb"]));
            QCOMPARE(r.rightHand.has_value(), !e["right_hand_ltrb"].isNull());
            if (r.rightHand)
                QVERIFY(*r.rightHand == box(e["right_hand_ltrb"]));
            const QJsonArray objects = e["objects_ltrb"].toArray();
            QCOMPARE(r.objects.size(), std::size_t(objects.size()));
            for (int k = 0; k < objects.size(); ++k) {
                QVERIFY(r.objects[std::size_t(k)] == box(objects[k]));
                QCOMPARE(r.objectScores[std::size_t(k)],
                         e["object_scores"].toArray()[k].toDouble());
            }
            QVERIFY(r.frameNumber() > 0);
            QVERIFY(it.key().contains(QString::fromStdString(r.frameFile).chopped(4)));
        }
    }

    void readsAcpListsAndRefusesBadRecords()
    {
        using V = PyValue;
        auto box = [](double l) {
            return V::tuple({V::real(l), V::real(0.2), V::real(0.3), V::real(0.4)});
        };
        auto record = [&](V left, V objects, V scores) {
            return V::tuple({V::tuple({left, V(), objects, scores}), V::str("P07_10"),
                             V::str("P07"), V::str("frame_0000000042.jpg")});
        };
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "train_contact_videos.pkl");
        writeFileAtomic(file, writePickle(V::list(
                                  {record(box(0.1), V::list({box(0.2)}), V::list({V::real(0.9)})),
                                   record(V(), V::list({}), V::list({}))})));
        const auto records = readAcpMetadataList(file);
        QCOMPARE(records.size(), std::size_t(2));
        QCOMPARE(records[0].leftHand->left, 0.1);
        QVERIFY(!records[0].rightHand);
        QCOMPARE(records[0].frameNumber(), std::int64_t(42));
        QVERIFY(!records[1].leftHand);

        writeFileAtomic(file,
                        writePickle(V::list({record(box(0.1), V::list({box(0.2)}), V::list({}))})));
        try {
            readAcpMetadataList(file);
            QFAIL("mismatched scores accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(
                         QStringLiteral("entry 0: ACP record: 1 objects but 0 object scores")),
                     e.what());
        }
        writeFileAtomic(file,
                        writePickle(record(V::tuple({V::real(1)}), V::list({}), V::list({}))));
        QVERIFY_THROWS_EXCEPTION(FileError, readAcpFramePickle(file));
    }
};

QTEST_GUILESS_MAIN(TestCsv)
#include "tst_csv.moc"
