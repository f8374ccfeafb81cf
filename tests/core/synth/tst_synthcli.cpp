// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe synth` as users run it: options, exit codes, output.
#include "core/io/hoa.h"

#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

using hp::test::runHandprobe;

class TestSynthCli : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void badOptionsAreUsageErrors_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("named");
        QTest::newRow("30 fps") << QStringList{"--fps", "30"} << "--fps";
        QTest::newRow("tiny size") << QStringList{"--size", "12x7"} << "--size";
        QTest::newRow("odd ROI stills") << QStringList{"--roi-size", "640x360"} << "--roi-size";
        QTest::newRow("ROI stills not a size") << QStringList{"--roi-size", "big"} << "--roi-size";
        QTest::newRow("unknown ROI extent")
            << QStringList{"--roi-regions", "whole"} << "--roi-regions";
        QTest::newRow("no participants") << QStringList{"--participants", "0"} << "--participants";
        QTest::newRow("seconds not a number") << QStringList{"--seconds", "ten"} << "--seconds";
        QTest::newRow("negative seed") << QStringList{"--seed", "-1"} << "--seed";
        QTest::newRow("too many videos")
            << QStringList{"--videos-per-participant", "100"} << "--videos-per-participant";
    }
    void badOptionsAreUsageErrors()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, named);
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("w"));
        const auto r = runHandprobe(QStringList{"synth", "--out", out} + args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(named), qPrintable(r.err));
        QCOMPARE(r.err.count(QLatin1Char('\n')), 2); // the error and the --help hint
        QVERIFY(!QFileInfo::exists(out));
    }

    void outIsRequired()
    {
        const auto r = runHandprobe({"synth"});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("--out")), qPrintable(r.err));
    }

    void generatesAWorldAndReportsItsCounts()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("world"));
        const auto r =
            runHandprobe({"synth", "--out", out, "--participants", "1", "--videos-per-participant",
                          "1", "--seconds", "2", "--fps", "59.94", "--seed", "3", "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject result = QJsonDocument::fromJson(r.out.toUtf8()).object();
        QCOMPARE(result.value("videos").toInt(), 1);
        QCOMPARE(result.value("frames").toInt(), 120);
        QCOMPARE(result.value("fps_label").toString(), QStringLiteral("59.94"));
        QVERIFY(result.value("elapsed_seconds").toDouble() > 0);
        QVERIFY(QFileInfo::exists(out + "/videos/P01/P01_01.mp4"));
        QVERIFY(QFileInfo::exists(out + "/ground_truth/P01_01.json"));
        const auto detections =
            hp::core::readHoaPickle((out + "/hand-objects/P01/P01_01.pkl").toStdString());
        QCOMPARE(int(detections.size()), 120);
        QFile manifest(out + "/manifest.json");
        QVERIFY(manifest.open(QIODevice::ReadOnly));
        const QJsonObject m = QJsonDocument::fromJson(manifest.readAll()).object();
        QCOMPARE(m.value("detections").toInt(), result.value("detections").toInt());
        QCOMPARE(m.value("per_video").toArray().size(), 1);

        // The human summary names the counts; a foreign folder is a failure (exit 1).
        const auto again = runHandprobe({"synth", "--out", out, "--participants", "1",
                                         "--videos-per-participant", "1", "--seconds", "1"});
        QCOMPARE(again.exitCode, 0);
        QVERIFY2(again.out.contains(QStringLiteral("true tracks")), qPrintable(again.out));
        QVERIFY(again.out.contains(QStringLiteral("frames/s")));
        const QString foreign = dir.filePath(QStringLiteral("foreign"));
        QDir().mkpath(foreign);
        QFile note(foreign + "/note.txt");
        QVERIFY(note.open(QIODevice::WriteOnly));
        note.write("x");
        note.close();
        const auto refused = runHandprobe({"synth", "--out", foreign, "--seconds", "1"});
        QCOMPARE(refused.exitCode, 1);
        QVERIFY2(refused.err.contains(QStringLiteral("not empty")), qPrintable(refused.err));
    }
};

QTEST_GUILESS_MAIN(TestSynthCli)
#include "tst_synthcli.moc"
