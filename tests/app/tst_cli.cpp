// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/files.h"
#include "core/video/scrubproxy.h"
#include "db/project.h"
#include "db/videorepository.h"

#include "testsupport.h"
#include "videofixtures.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <filesystem>

namespace fs = std::filesystem;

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

    /// `handprobe proxies` builds a proxy that ScrubProxy::open accepts for each video at the
    /// GUI's path, names a corrupt video (exit 1) while the others still get theirs; a second
    /// run says up to date and rewrites nothing; --force rebuilds.
    void proxiesCommandBuildsSkipsAndForces()
    {
        QTemporaryDir dir;
        const QString project = dir.filePath(QStringLiteral("p.handprobe"));
        writeVideos(dir, {"P01_01", "P01_02", "P01_03"});
        QCOMPARE(runHandprobe({"project", "create", project}).exitCode, 0);
        auto r = runHandprobe({"import", "videos", "--project", project, dir.filePath("P01")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const fs::path broken = dir.filePath("P01/P01_02.mp4").toStdString();
        hp::core::writeFileAtomic(broken, std::string(20000, 'x')); // no longer a video

        r = runHandprobe({"proxies", "--project", project, "--json"}, 60000);
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("P01_02") && r.err.contains(QString::fromStdString(broken)),
                 qPrintable(r.err));
        const QJsonArray videos = QJsonDocument::fromJson(r.out.toUtf8())["videos"].toArray();
        QCOMPARE(videos.size(), 3);
        QCOMPARE(videos[1]["status"].toString(), QStringLiteral("failed"));
        const auto proxies = proxyFiles(project, {"P01_01", "P01_03"});
        for (int k : {0, 2}) {
            QCOMPARE(videos[k]["status"].toString(), QStringLiteral("built"));
            QCOMPARE(videos[k]["frames"].toInt(), kVideoFrames);
        }
        QCOMPARE(videos[0]["proxy"].toString(), QString::fromStdString(proxies[0].first.string()));
        for (const auto& [proxy, video] : proxies)
            QVERIFY2(hp::core::ScrubProxy::open(proxy, video, kVideoFrames), proxy.c_str());
        const auto mtime = fs::last_write_time(proxies[0].first);

        r = runHandprobe(
            {"proxies", "--project", project, "--video", "P01_01", "--video", "P01_03"});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("P01_01: up to date") && r.out.contains("P01_03: up to date"),
                 qPrintable(r.out));
        QCOMPARE(fs::last_write_time(proxies[0].first), mtime);

        r = runHandprobe({"proxies", "--project", project, "--video", "P01_01", "--force"});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("P01_01: built"), qPrintable(r.out));
        QVERIFY(fs::last_write_time(proxies[0].first) != mtime);
        QVERIFY(hp::core::ScrubProxy::open(proxies[0].first, proxies[0].second, kVideoFrames));
    }

    /// `import videos --scrub-proxies` leaves a valid proxy of each imported video.
    void importBuildsScrubProxies()
    {
        QTemporaryDir dir;
        const QString project = dir.filePath(QStringLiteral("p.handprobe"));
        writeVideos(dir, {"P02_01", "P02_02"});
        QCOMPARE(runHandprobe({"project", "create", project}).exitCode, 0);
        const auto r = runHandprobe(
            {"import", "videos", "--project", project, "--scrub-proxies", dir.filePath("P02")},
            60000);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("2 scrub proxies built"), qPrintable(r.out));
        for (const auto& [proxy, video] : proxyFiles(project, {"P02_01", "P02_02"}))
            QVERIFY2(hp::core::ScrubProxy::open(proxy, video, kVideoFrames), proxy.c_str());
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

private:
    static constexpr int kVideoFrames = 12;

    /// Tiny TestPattern videos <dir>/<participant>/<code>.mp4.
    static void writeVideos(const QTemporaryDir& dir, const std::vector<std::string>& codes)
    {
        hp::core::VideoWriterOptions options;
        options.preset = "ultrafast";
        for (const std::string& code : codes) {
            const fs::path file =
                fs::path(dir.path().toStdString()) / code.substr(0, 3) / (code + ".mp4");
            fs::create_directories(file.parent_path());
            hp::test::writePatternVideo(file, 96, 64, kVideoFrames, options);
        }
    }

    /// (proxy file at the GUI players' path, video file) of each of `codes` in `project`.
    static std::vector<std::pair<fs::path, fs::path>>
    proxyFiles(const QString& project, const std::vector<std::string>& codes)
    {
        hp::db::Project p = hp::db::Project::open(project.toStdString(), true);
        std::vector<std::pair<fs::path, fs::path>> out;
        for (const std::string& code : codes) {
            const auto video = hp::db::VideoRepository(p.connection()).findByCode(code);
            if (!video)
                return {};
            const fs::path file = p.resolvePath(video->path);
            out.emplace_back(hp::core::scrubProxyPath(hp::core::scrubProxyDir(p.dataDir()), file),
                             file);
        }
        return out;
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
