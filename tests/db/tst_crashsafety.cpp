// SPDX-License-Identifier: GPL-3.0-or-later
// Kills a writer process with SIGKILL at random moments and checks after each kill that the
// project opens, passes integrity_check, and holds every edit acknowledged before the kill.
#include "db/connection.h"
#include "db/jobrepository.h"
#include "db/project.h"

#include "testsupport.h"

#include <QElapsedTimer>
#include <QRandomGenerator>

#include <csignal>

using namespace hp;

namespace {

/// Starts the writer, waits for its first acknowledged edit, lets it run `ms` more (reading its
/// acks) and SIGKILLs it; returns the last acknowledged edit number (-1 if it never wrote).
long runAndKill(const QString& project, const QString& mode, int ms)
{
    QProcess writer;
    writer.start(QStringLiteral(HP_DBWRITER), {project, mode, QStringLiteral("P01")});
    if (!writer.waitForStarted())
        return -1;
    long lastAck = 0;
    QByteArray pending;
    const auto drain = [&] {
        pending += writer.readAllStandardOutput();
        qsizetype newline;
        while ((newline = pending.indexOf('\n')) >= 0) {
            const QByteArray line = pending.left(newline);
            pending.remove(0, newline + 1);
            if (line.startsWith("ack "))
                lastAck = line.mid(4).toLong();
        }
    };
    QElapsedTimer timer;
    timer.start();
    while (lastAck == 0 && timer.elapsed() < 20000) {
        writer.waitForReadyRead(5);
        drain();
    }
    timer.restart();
    while (timer.elapsed() < ms) {
        writer.waitForReadyRead(1);
        drain();
    }
    ::kill(pid_t(writer.processId()), SIGKILL);
    writer.waitForFinished();
    drain(); // acks written before the kill are still in the pipe
    return lastAck > 0 ? lastAck : -1;
}

} // namespace

class TestCrashSafety : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void killedWritersLoseNothingAcknowledged_data()
    {
        QTest::addColumn<QString>("mode");
        QTest::addColumn<int>("trials");
        QTest::newRow("job progress and metrics") << "jobs" << 100;
        QTest::newRow("import transactions") << "videos" << 100;
    }
    void killedWritersLoseNothingAcknowledged()
    {
        QFETCH(QString, mode);
        QFETCH(int, trials);
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        db::Project::create(file.toStdString());
        QRandomGenerator rng(1234);
        long acknowledged = 0;
        for (int trial = 0; trial < trials; ++trial) {
            const long acked = runAndKill(file, mode, int(rng.bounded(40)));
            QVERIFY2(acked > 0, "the writer never committed an edit");
            acknowledged += acked;
            db::Project p = db::Project::open(file.toStdString()); // runs integrity_check
            db::Connection& c = p.connection();
            QCOMPARE(QString::fromStdString(c.queryText("PRAGMA integrity_check")),
                     QStringLiteral("ok"));
            if (mode == "jobs") {
                // This trial's job is the newest; every acknowledged metric step is there.
                const std::int64_t job = c.queryInt("SELECT max(id) FROM jobs");
                const std::int64_t steps = c.queryInt(
                    ("SELECT count(*) FROM job_metrics WHERE job_id = " + std::to_string(job))
                        .c_str());
                QVERIFY2(steps >= acked, qPrintable(QStringLiteral("trial %1: %2 of %3 acked steps")
                                                        .arg(trial)
                                                        .arg(steps)
                                                        .arg(acked)));
            } else {
                // Each transaction wrote a video row and the meta counter together.
                const std::int64_t rows = c.queryInt("SELECT count(*) FROM videos");
                QVERIFY(rows >= acked);
                if (rows > 0) {
                    const std::int64_t newest = c.queryInt("SELECT max(frame_count) FROM videos");
                    QCOMPARE(QString::fromStdString(p.metaValue("writer/P01")),
                             QString::number(newest));
                }
                c.exec("DELETE FROM videos; DELETE FROM participants; "
                       "DELETE FROM meta WHERE key = 'writer/P01'");
            }
        }
        // Every kill lands while edits are flowing (after the first acknowledged one).
        qInfo("%d kills mid-stream survived (%s), %ld acknowledged edits all present", trials,
              qPrintable(mode), acknowledged);
    }
};

QTEST_GUILESS_MAIN(TestCrashSafety)
#include "tst_crashsafety.moc"
