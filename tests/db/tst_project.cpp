// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "db/migrations.h"
#include "db/project.h"
#include "db/videorepository.h"

#include "testsupport.h"

#include <sqlite3.h>

#include <atomic>
#include <csignal>
#include <fstream>
#include <random>
#include <thread>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace hp;
namespace fs = std::filesystem;

namespace {

/// The schema as SQLite stores it, for comparing a migrated file with a fresh one.
std::vector<std::string> schemaOf(db::Connection& c)
{
    db::Statement st = c.prepare("SELECT type || ' ' || name || ': ' || coalesce(sql, '') "
                                 "FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%' ORDER BY name");
    std::vector<std::string> out;
    while (st.step())
        out.push_back(st.columnText(0));
    return out;
}

/// A closed project of 200 videos with its WAL checkpointed into the file (about 20 pages).
void createCheckpointedProject(const fs::path& file)
{
    db::Project p = db::Project::create(file);
    db::VideoRepository videos(p.connection());
    for (int i = 0; i < 200; ++i)
        videos.add({0, "P01_" + std::to_string(i), "P01", "v.mp4", "file", 50, 100, 456, 256});
    p.connection().exec("PRAGMA wal_checkpoint(TRUNCATE)");
}

std::string openError(const fs::path& file, db::OpenCheck check = db::OpenCheck::Full)
{
    try {
        db::Project::open(file, false, check);
    } catch (const core::FileError& e) {
        return e.what();
    }
    return {};
}

/// openError() in a child process whose files cannot grow past `limitBytes` (RLIMIT_FSIZE:
/// write() fails with EFBIG there as with ENOSPC on a full disk).
std::string openErrorOnFullDisk(const fs::path& file, rlim_t limitBytes)
{
    int fds[2];
    if (::pipe(fds) != 0)
        return "pipe failed";
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(fds[0]);
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{limitBytes, limitBytes};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        const std::string message = openError(file);
        (void)!::write(fds[1], message.data(), message.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string message;
    char buffer[512];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;)
        message.append(buffer, std::size_t(n));
    ::close(fds[0]);
    ::waitpid(child, nullptr, 0);
    return message;
}

} // namespace

class TestProject : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void createThenOpen()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "p.handprobe");
        {
            db::Project p = db::Project::create(file, "My project");
            QCOMPARE(p.info().schemaVersion, db::latestSchemaVersion());
            QCOMPARE(QString::fromStdString(p.connection().queryText("PRAGMA journal_mode")),
                     QStringLiteral("wal"));
        }
        db::Project p = db::Project::open(file);
        const db::ProjectInfo info = p.info();
        QCOMPARE(QString::fromStdString(info.name), QStringLiteral("My project"));
        QCOMPARE(info.videos, 0);
        QCOMPARE(p.connection().queryInt("PRAGMA foreign_keys"), 1);
    }

    void emptyTextAndBlobAreNotNull()
    {
        QTemporaryDir dir;
        db::Project p = db::Project::create(test::path(dir, "p.handprobe"), "P");
        db::Statement st = p.connection().prepare("SELECT ?1 IS NULL, ?2 IS NULL, length(?2)");
        st.bind(1, std::string_view()).bind(2, db::Blob{});
        QVERIFY(st.step());
        QCOMPARE(st.columnInt(0), 0);
        QCOMPARE(st.columnInt(1), 0);
        QCOMPARE(st.columnInt(2), 0);
    }

    void createRefusesExistingFile()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "p.handprobe");
        db::Project::create(file);
        QVERIFY_THROWS_EXCEPTION(core::FileError, db::Project::create(file));
    }

    void refusesDamagedFiles_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<QString>("expected");
        QTest::newRow("random bytes") << "random"
                                      << "not an SQLite database";
        QTest::newRow("empty file") << "empty"
                                    << "not an SQLite database";
        QTest::newRow("truncated project") << "truncated"
                                           << "damaged";
        QTest::newRow("foreign sqlite database") << "foreign"
                                                 << "without HandProbe metadata";
    }
    void refusesDamagedFiles()
    {
        QFETCH(QString, kind);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "bad.handprobe");
        if (kind == "random") {
            std::mt19937 rng(7);
            std::string bytes(8192, '\0');
            for (char& c : bytes)
                c = char(rng());
            core::writeFileAtomic(file, bytes);
        } else if (kind == "empty") {
            core::writeFileAtomic(file, "");
        } else if (kind == "truncated") {
            const fs::path good = test::path(dir, "good.handprobe");
            createCheckpointedProject(good);
            const std::string bytes = core::readFile(good);
            core::writeFileAtomic(file, bytes.substr(0, bytes.size() / 2));
        } else {
            sqlite3* raw = nullptr;
            sqlite3_open(file.c_str(), &raw);
            sqlite3_exec(raw, "CREATE TABLE t(x); INSERT INTO t VALUES (1);", nullptr, nullptr,
                         nullptr);
            sqlite3_close(raw);
        }
        const std::string message = openError(file);
        QVERIFY2(message.find(expected.toStdString()) != std::string::npos, message.c_str());
        QVERIFY(message.starts_with(file.string() + ": "));
        QVERIFY(message.find('\n') == std::string::npos);
    }

    /// The quick open reads a few pages, yet a truncated file is refused at once: its size is
    /// checked against the page count in the header.
    void quickOpenRefusesTruncatedFiles_data()
    {
        QTest::addColumn<int>("keepPages");
        QTest::addColumn<QString>("expected");
        QTest::newRow("half the pages") << -2 << "its header says";
        QTest::newRow("one page short") << -1 << "its header says";
        QTest::newRow("header cut") << 0 << "100-byte header";
    }
    void quickOpenRefusesTruncatedFiles()
    {
        QFETCH(int, keepPages);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const fs::path good = test::path(dir, "good.handprobe");
        const fs::path file = test::path(dir, "cut.handprobe");
        createCheckpointedProject(good);
        const std::string bytes = core::readFile(good);
        const std::size_t pageSize = 4096;
        QVERIFY(bytes.size() % pageSize == 0 && bytes.size() > 4 * pageSize);
        const std::size_t keep = keepPages == -2   ? bytes.size() / pageSize / 2 * pageSize
                                 : keepPages == -1 ? bytes.size() - pageSize
                                                   : 60;
        core::writeFileAtomic(file, bytes.substr(0, keep));
        const std::string message = openError(file, db::OpenCheck::Quick);
        QVERIFY2(message.find("damaged (truncated") != std::string::npos, message.c_str());
        QVERIFY2(message.find(expected.toStdString()) != std::string::npos, message.c_str());
        QVERIFY(message.starts_with(file.string() + ": "));
        QVERIFY(message.find('\n') == std::string::npos);
    }

    /// Damage in a page the quick open does not read (the last leaf of the videos table): the
    /// quick open succeeds, verify() and the full open report it with one line naming the file.
    void verifyFindsDamageTheQuickOpenDoesNotRead()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "hurt.handprobe");
        createCheckpointedProject(file);
        core::Feedback feedback;
        db::Project::verify(file, feedback); // sound before
        std::string bytes = core::readFile(file);
        std::fill(bytes.end() - 4096, bytes.end(), char(0x5a));
        core::writeFileAtomic(file, bytes);
        QCOMPARE(openError(file, db::OpenCheck::Quick), std::string());
        std::string message;
        try {
            db::Project::verify(file, feedback);
        } catch (const core::FileError& e) {
            message = e.what();
        }
        QVERIFY2(message.find("project file is damaged") != std::string::npos, message.c_str());
        QVERIFY(message.starts_with(file.string() + ": "));
        QVERIFY(message.find('\n') == std::string::npos);
        QVERIFY2(openError(file).find("damaged") != std::string::npos, openError(file).c_str());
    }

    /// A full disk while SQLite creates the -shm file is an I/O error, not damage: the line
    /// says the file cannot be opened and why, and the file opens once there is room.
    void ioErrorOnOpenIsNotDamage()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "full.handprobe");
        db::Project::create(file); // closed cleanly: no -wal or -shm left
        QVERIFY(!fs::exists(file.string() + "-shm"));
        const std::string message = openErrorOnFullDisk(file, 1024);
        QVERIFY2(message.find("cannot be opened") != std::string::npos, message.c_str());
        QVERIFY2(message.find("damaged") == std::string::npos, message.c_str());
        QVERIFY(message.starts_with(file.string() + ": "));
        QVERIFY(message.find('\n') == std::string::npos);
        QCOMPARE(openError(file), std::string());
    }

    void migratesFromEveryOlderVersion()
    {
        QTemporaryDir dir;
        const fs::path fresh = test::path(dir, "fresh.handprobe");
        db::Project::create(fresh);
        db::Connection freshConnection =
            db::Connection::open(fresh, db::Connection::Mode::ReadOnly);
        const auto expected = schemaOf(freshConnection);
        for (const db::Migration& m : db::migrations()) {
            const fs::path old =
                test::path(dir, ("v" + std::to_string(m.version) + ".handprobe").c_str());
            {
                db::Connection c = db::Connection::open(old, db::Connection::Mode::CreateNew);
                db::migrate(c, m.version);
                QCOMPARE(db::schemaVersion(c), m.version);
                c.exec("INSERT INTO meta(key, value) VALUES ('app', 'handprobe'), ('name', 'old')");
                c.exec("INSERT INTO participants(code) VALUES ('P01')");
            }
            db::Project p = db::Project::open(old);
            QCOMPARE(db::schemaVersion(p.connection()), db::latestSchemaVersion());
            QCOMPARE(schemaOf(p.connection()), expected);
            QCOMPARE(p.info().participants, 1); // data survives the migration
        }
    }

    void refusesNewerSchema()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "future.handprobe");
        {
            db::Project p = db::Project::create(file);
            p.connection().exec("PRAGMA user_version = 9999");
        }
        const std::string message = openError(file);
        QVERIFY2(message.find("newer than this HandProbe") != std::string::npos, message.c_str());
    }

    void storesMediaPathsRelativeToTheProject()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "p.handprobe");
        db::Project p = db::Project::create(file);
        const fs::path inside = test::path(dir, "videos/P01/P01_01.mp4");
        QCOMPARE(QString::fromStdString(p.storePath(inside)),
                 QStringLiteral("videos/P01/P01_01.mp4"));
        QCOMPARE(p.resolvePath("videos/P01/P01_01.mp4"), inside);
        QCOMPARE(QString::fromStdString(p.storePath("/elsewhere/v.mp4")),
                 QStringLiteral("/elsewhere/v.mp4"));
    }

    void secondConnectionWritesWhileFirstReads()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "p.handprobe");
        db::Project p = db::Project::create(file);
        db::Statement reading = p.connection().prepare("SELECT count(*) FROM participants");
        QVERIFY(reading.step()); // a read transaction stays open while another thread writes
        std::thread writer([&] {
            db::Connection c = p.connect();
            db::writeTransaction(c,
                                 [&] { c.exec("INSERT INTO participants(code) VALUES ('P02')"); });
        });
        writer.join();
        reading.reset();
        QVERIFY(reading.step());
        QCOMPARE(reading.columnInt(0), 1);
    }

    void backupWhileAnotherConnectionWrites()
    {
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "p.handprobe");
        db::Project p = db::Project::create(file);
        db::VideoRepository videos(p.connection());
        for (int i = 0; i < 500; ++i)
            videos.add({0, "P01_" + std::to_string(i), "P01", "v.mp4", "file", 50, i, 456, 256});
        std::atomic<bool> stop{false};
        std::thread writer([&] {
            db::Connection c = p.connect();
            for (int i = 0; !stop; ++i)
                db::writeTransaction(c, [&] {
                    c.prepare("INSERT INTO participants(code) VALUES (?)")
                        .bind(1, "W" + std::to_string(i))
                        .run();
                });
        });
        core::Feedback fb;
        const fs::path backup = test::path(dir, "copy.handprobe");
        p.backupTo(backup, fb);
        stop = true;
        writer.join();
        db::Project copy = db::Project::open(backup);
        QCOMPARE(copy.info().videos, 500);
        QVERIFY(!fs::exists(test::path(dir, "copy.handprobe.partial")));
        QVERIFY_THROWS_EXCEPTION(core::FileError, p.backupTo(backup, fb)); // never overwrites
    }

    void videoRepositoryRoundTrip()
    {
        QTemporaryDir dir;
        db::Project p = db::Project::create(test::path(dir, "p.handprobe"));
        db::VideoRepository videos(p.connection());
        const auto id =
            videos.add({0, "P02_03", "P02", "videos/P02_03.mp4", "file", 59.94, 1200, 456, 256});
        const auto v = videos.findByCode("P02_03");
        QVERIFY(v);
        QCOMPARE(v->id, id);
        QCOMPARE(v->fps, 59.94);
        QCOMPARE(v->frameCount, 1200);
        QCOMPARE(QString::fromStdString(v->participant), QStringLiteral("P02"));
        QVERIFY(!videos.findByCode("P99_01"));
        QCOMPARE(p.info().frames, 1200);
        // CHECK constraints reject nonsense rather than storing it.
        QVERIFY_THROWS_EXCEPTION(db::Error,
                                 videos.add({0, "P02_04", "P02", "x", "file", 0, 10, 456, 256}));
    }
};

QTEST_GUILESS_MAIN(TestProject)
#include "tst_project.moc"
