// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/files.h"
#include "db/project.h"

#include "testsupport.h"

#include <QJsonDocument>
#include <QJsonObject>

using hp::test::runHandprobe;

class TestCli : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void versionNamesTheRuntime()
    {
        const auto r = runHandprobe({QStringLiteral("--version")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith(QStringLiteral("handprobe ")));
        QVERIFY2(r.out.contains(QStringLiteral("threads")), qPrintable(r.out));
    }

    void helpOnEveryLevel_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("expected");
        QTest::newRow("top level") << QStringList{"--help"} << "Commands:";
        QTest::newRow("group") << QStringList{"project", "--help"} << "project create";
        QTest::newRow("command") << QStringList{"project", "create", "--help"} << "--name NAME";
        QTest::newRow("gui") << QStringList{"gui", "--help"} << "--screenshot";
    }
    void helpOnEveryLevel()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, expected);
        const auto r = runHandprobe(args);
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains(expected), qPrintable(r.out));
    }

    void usageErrorsExitWithTwo_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::newRow("unknown command") << QStringList{"frobnicate"};
        QTest::newRow("unknown option") << QStringList{"project", "info", "x", "--bogus"};
        QTest::newRow("missing argument") << QStringList{"project", "create"};
        QTest::newRow("group without command") << QStringList{"project"};
    }
    void usageErrorsExitWithTwo()
    {
        QFETCH(QStringList, args);
        const auto r = runHandprobe(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY(!r.err.isEmpty());
    }

    void createAndInfoAsJson()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        auto r = runHandprobe({"project", "create", file, "--name", "Kitchen study"});
        QCOMPARE(r.exitCode, 0);
        r = runHandprobe({"project", "info", file, "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject info = QJsonDocument::fromJson(r.out.toUtf8()).object();
        QCOMPARE(info.value("name").toString(), QStringLiteral("Kitchen study"));
        QCOMPARE(info.value("videos").toInt(-1), 0);
        QVERIFY(info.value("schema_version").toInt() >= 1);
        for (const char* key : {"frames", "detections", "object_tracks", "state_labels",
                                "roi_annotations", "models", "jobs"})
            QVERIFY2(info.contains(QLatin1String(key)), key);
        // Creating it again is a failure, not a usage error.
        r = runHandprobe({"project", "create", file});
        QCOMPARE(r.exitCode, 1);
    }

    void corruptProjectsFailWithOneLine_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QByteArray random(4096, '\0');
        for (int i = 0; i < random.size(); ++i)
            random[i] = char((i * 2654435761u) >> 13);
        QTest::newRow("random bytes") << random;
        QTest::newRow("truncated sqlite")
            << QByteArray("SQLite format 3\0", 16) + QByteArray(500, '\x07');
    }
    void corruptProjectsFailWithOneLine()
    {
        QFETCH(QByteArray, bytes);
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("bad.handprobe"));
        hp::core::writeFileAtomic(file.toStdString(),
                                  std::string_view(bytes.data(), std::size_t(bytes.size())));
        const auto r = runHandprobe({"project", "info", file});
        QCOMPARE(r.exitCode, 1);
        const QStringList lines = r.err.trimmed().split(QLatin1Char('\n'));
        QCOMPARE(lines.size(), 1);
        QVERIFY2(lines[0].contains(file), qPrintable(lines[0]));
    }

    void truncatedRealProjectFails()
    {
        QTemporaryDir dir;
        const std::string good = dir.filePath(QStringLiteral("good.handprobe")).toStdString();
        {
            hp::db::Project p = hp::db::Project::create(good);
            for (int i = 0; i < 300; ++i)
                p.connection().exec("INSERT INTO participants(code) VALUES ('P" +
                                    std::to_string(i) + "')");
            p.connection().exec("PRAGMA wal_checkpoint(TRUNCATE)");
        }
        const std::string bytes = hp::core::readFile(good);
        const QString bad = dir.filePath(QStringLiteral("cut.handprobe"));
        hp::core::writeFileAtomic(bad.toStdString(), bytes.substr(0, bytes.size() / 3));
        const auto r = runHandprobe({"project", "info", bad});
        QCOMPARE(r.exitCode, 1);
        QCOMPARE(r.err.trimmed().count(QLatin1Char('\n')), 0);
        QVERIFY2(r.err.contains(QStringLiteral("damaged")), qPrintable(r.err));
    }

    /// `handprobe check` reads every page: damage in the participants table's root page,
    /// which opening does not read, fails it with one line; the sound file passes.
    void checkCommandFindsDamage()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        std::size_t root = 0;
        {
            hp::db::Project p = hp::db::Project::create(file.toStdString());
            for (int i = 0; i < 300; ++i)
                p.connection().exec("INSERT INTO participants(code) VALUES ('P" +
                                    std::to_string(i) + "')");
            p.connection().exec("PRAGMA wal_checkpoint(TRUNCATE)");
            root = std::size_t(p.connection().queryInt(
                "SELECT rootpage FROM sqlite_schema WHERE name = 'participants'"));
        }
        QCOMPARE(runHandprobe({"check", "--project", file}).exitCode, 0);
        std::string bytes = hp::core::readFile(file.toStdString());
        QVERIFY(root > 1 && root * 4096 <= bytes.size());
        std::fill_n(bytes.begin() + std::ptrdiff_t((root - 1) * 4096), 4096, char(0x5a));
        hp::core::writeFileAtomic(file.toStdString(), bytes);
        const auto r = runHandprobe({"check", "--project", file});
        QCOMPARE(r.exitCode, 1);
        QCOMPARE(r.err.trimmed().count(QLatin1Char('\n')), 0);
        QVERIFY2(r.err.contains(QStringLiteral("damaged")), qPrintable(r.err));
        QVERIFY2(r.err.contains(file), qPrintable(r.err));
    }

    /// The whole demo pipeline in its smallest form: every registered stage runs, and the
    /// project it leaves holds what stage 100 generated and stage 200 imported.
    void demoBuildsAProject()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("demo"));
        const auto r = runHandprobe({"demo", "--fast", "--json", "--out", out}, 900000);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject summary = QJsonDocument::fromJson(r.out.toUtf8()).object();
        QVERIFY2(summary.contains(QStringLiteral("import")), qPrintable(r.out));
        const QString project = summary[QStringLiteral("project")].toString();
        QCOMPARE(project, out + QStringLiteral("/demo.handprobe"));

        const auto info = runHandprobe({"project", "info", "--json", project});
        QCOMPARE(info.exitCode, 0);
        const QJsonObject stats = QJsonDocument::fromJson(info.out.toUtf8()).object();
        QVERIFY2(stats[QStringLiteral("frames")].toInt() >= 100, qPrintable(info.out));
        // What the project holds is what the generator says it wrote.
        QFile manifestFile(out + QStringLiteral("/synth/manifest.json"));
        QVERIFY(manifestFile.open(QIODevice::ReadOnly));
        const QJsonObject manifest = QJsonDocument::fromJson(manifestFile.readAll()).object();
        for (const char* key :
             {"participants", "videos", "frames", "detection_frames", "detections"}) {
            const QString k = QString::fromLatin1(key);
            QVERIFY2(manifest[k].toInt() > 0, key);
            QCOMPARE(stats[k].toInt(), manifest[k].toInt());
        }
    }

    void demoRefusesAForeignFolder()
    {
        QTemporaryDir dir;
        hp::core::writeFileAtomic(dir.filePath(QStringLiteral("thesis.tex")).toStdString(), "x");
        const auto r = runHandprobe({"demo", "--fast", "--out", dir.path()});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(dir.path()), qPrintable(r.err));
        QVERIFY(QFile::exists(dir.filePath(QStringLiteral("thesis.tex"))));
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
