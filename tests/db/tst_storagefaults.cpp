// SPDX-License-Identifier: GPL-3.0-or-later
// Storage faults: a full disk (simulated with RLIMIT_FSIZE: write() then fails with EFBIG at the
// limit as it fails with ENOSPC on a full file system, through the same failed-write paths) and
// a read-only project file. Each must give a clear error naming the project, write nothing
// partial, and lose no acknowledged edit.
#include "core/base/error.h"
#include "core/base/files.h"
#include "db/connection.h"
#include "db/project.h"

#include "testsupport.h"

#include <QDir>

#include <csignal>
#include <sys/resource.h>
#include <unistd.h>

using namespace hp;

namespace {

struct WriterRun {
    int exitCode = -1;
    long acked = 0;
    QString error; ///< the writer's "error: ..." line
};

/// Sets what `process` runs under: `limitBytes` > 0 caps the size of any file it writes;
/// `dropRoot` runs it as nobody when the test runs as root (root ignores file permissions).
void constrain(QProcess& process, rlim_t limitBytes, bool dropRoot)
{
    process.setChildProcessModifier([limitBytes, dropRoot] {
        if (limitBytes > 0) {
            ::signal(SIGXFSZ, SIG_IGN); // get EFBIG from write() instead of being killed
            const rlimit limit{limitBytes, limitBytes};
            ::setrlimit(RLIMIT_FSIZE, &limit);
        }
        if (dropRoot && ::geteuid() == 0) {
            (void)::setgid(65534);
            (void)::setuid(65534);
        }
    });
}

/// Runs hp_dbwriter on `project` for at most `seconds` under constrain().
WriterRun runWriter(const QString& project, const QString& mode, double seconds,
                    rlim_t limitBytes = 0, bool dropRoot = false,
                    const QString& tag = QStringLiteral("P01"))
{
    QProcess writer;
    constrain(writer, limitBytes, dropRoot);
    writer.start(QStringLiteral(HP_DBWRITER), {project, mode, tag, QString::number(seconds)});
    WriterRun run;
    if (!writer.waitForStarted())
        return run; // exitCode -1: could not run it (e.g. nobody cannot reach the build folder)
    if (!writer.waitForFinished(int(seconds * 1000) + 60000))
        return run;
    run.exitCode = writer.exitCode();
    for (const QByteArray& line : writer.readAllStandardOutput().split('\n')) {
        if (line.startsWith("ack "))
            run.acked = line.mid(4).toLong();
        else if (line.startsWith("error: "))
            run.error = QString::fromUtf8(line.mid(7));
    }
    return run;
}

/// Acknowledged edits of `mode` present in the project (see the counting in tst_crashsafety).
std::int64_t editsPresent(db::Connection& c, const QString& mode)
{
    if (mode == QLatin1String("jobs"))
        return c.queryInt("SELECT count(*) FROM job_metrics WHERE job_id = "
                          "(SELECT max(id) FROM jobs)");
    return c.queryInt("SELECT count(*) FROM videos");
}

} // namespace

class TestStorageFaults : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void fullDiskStopsCleanlyAndLosesNothing_data()
    {
        QTest::addColumn<QString>("mode");
        QTest::newRow("job progress and metrics") << "jobs";
        QTest::newRow("import transactions") << "videos";
    }
    void fullDiskStopsCleanlyAndLosesNothing()
    {
        QFETCH(QString, mode);
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        db::Project::create(file.toStdString());
        const rlim_t limit = rlim_t(QFileInfo(file).size()) + 256 * 1024;
        const WriterRun run = runWriter(file, mode, 60, limit);
        QCOMPARE(run.exitCode, 1);
        QVERIFY2(run.acked > 0, "the writer failed before its first edit");
        QVERIFY2(run.error.contains(file) && run.error.contains(QStringLiteral("disk may be full")),
                 qPrintable(run.error));

        db::Project p = db::Project::open(file.toStdString()); // runs integrity_check
        const std::int64_t present = editsPresent(p.connection(), mode);
        // Every acknowledged edit is there and the one that failed is not (for the import
        // transactions; a job step is two commits, so its progress may be one ahead).
        if (mode == QLatin1String("videos"))
            QCOMPARE(present, std::int64_t(run.acked));
        else
            QVERIFY(present >= run.acked && present <= run.acked + 1);
        qInfo("%ld edits acknowledged before the disk filled, all present", run.acked);

        // With space again the same project takes edits again.
        const WriterRun again = runWriter(file, mode, 0.3, 0, false, QStringLiteral("P02"));
        QCOMPARE(again.exitCode, 0);
        QVERIFY(again.acked > 0);
    }

    void readOnlyProjectIsRefusedUntouched()
    {
        QTemporaryDir dir;
        QFile::setPermissions(dir.path(), QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                              QFileDevice::ExeOwner | QFileDevice::ReadOther |
                                              QFileDevice::ExeOther);
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        db::Project::create(file.toStdString());
        const std::string before = core::readFile(file.toStdString());
        QFile::setPermissions(file, QFileDevice::ReadOwner | QFileDevice::ReadOther);
        const WriterRun run = runWriter(file, QStringLiteral("videos"), 1, 0, true);
        if (run.exitCode == -1)
            QSKIP("the writer cannot run as nobody (build folder not reachable)");
        if (run.exitCode == 0 && ::geteuid() == 0)
            QSKIP("cannot drop root privileges here, so file permissions are not enforced");
        QCOMPARE(run.exitCode, 1);
        QCOMPARE(run.acked, 0L);
        QVERIFY2(run.error.contains(file) && run.error.contains(QStringLiteral("read-only")),
                 qPrintable(run.error));
        QVERIFY(core::readFile(file.toStdString()) == before);

        // Reading it still works: project info opens a write-protected project read-only.
        QProcess info;
        constrain(info, 0, true);
        info.start(
            QStringLiteral(HP_EXECUTABLE),
            {QStringLiteral("project"), QStringLiteral("info"), QStringLiteral("--json"), file});
        QVERIFY(info.waitForFinished(60000));
        QVERIFY2(info.exitCode() == 0, info.readAllStandardError().constData());
        QVERIFY(info.readAllStandardOutput().contains("\"schema_version\""));
        QVERIFY(core::readFile(file.toStdString()) == before);
    }

    /// writeFileAtomic (exports, strips, checkpoints) on a full disk: a clear error naming the
    /// file, the previous content intact and no temporary file left behind.
    void atomicWriteOnFullDiskKeepsTheOldFile()
    {
        QTemporaryDir dir;
        const std::filesystem::path target = test::path(dir, "export.npy");
        core::writeFileAtomic(target, "old content");
        const std::string big(2 << 20, 'x');

        rlimit saved{};
        ::getrlimit(RLIMIT_FSIZE, &saved);
        const auto oldHandler = ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{1 << 20, saved.rlim_max};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        QString error;
        try {
            core::writeFileAtomic(target, big);
        } catch (const core::Error& e) {
            error = QString::fromUtf8(e.what());
        }
        ::setrlimit(RLIMIT_FSIZE, &saved);
        ::signal(SIGXFSZ, oldHandler);

        QVERIFY2(error.contains(QString::fromStdString(target.string())), qPrintable(error));
        QCOMPARE(core::readFile(target), std::string("old content"));
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden),
                 QStringList{QStringLiteral("export.npy")});
    }
};

QTEST_GUILESS_MAIN(TestStorageFaults)
#include "tst_storagefaults.moc"
