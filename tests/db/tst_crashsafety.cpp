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

/// Starts the writer, lets it run for `ms` (reading its acks), SIGKILLs it; returns the last
/// acknowledged edit number.
long runAndKill(const QString& project, const QString& mode, int ms)
{
    QProcess writer;
    writer.start(QStringLiteral(HP_CRASHWRITER), {project, mode});
    if (!writer.waitForStarted())
        return -1;
    QElapsedTimer timer;
    timer.start();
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
    while (timer.elapsed() < ms) {
        writer.waitForReadyRead(5);
        drain();
    }
    ::kill(pid_t(writer.processId()), SIGKILL);
    writer.waitForFinished();
    drain(); // acks written before the kill are still in the pipe
    return lastAck;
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
        int killedMidStream = 0;
        for (int trial = 0; trial < trials; ++trial) {
            const long acked = runAndKill(file, mode, 20 + int(rng.bounded(80)));
            QVERIFY2(acked >= 0, "writer did not start");
            acknowledged += acked;
            killedMidStream += acked > 0 ? 1 : 0;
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
                    QCOMPARE(QString::fromStdString(p.metaValue("name")), QString::number(newest));
                }
                c.exec("DELETE FROM videos; DELETE FROM participants");
            }
        }
        // The kills must land while edits are flowing, or the test proves nothing.
        QVERIFY2(killedMidStream >= trials / 2, qPrintable(QString::number(killedMidStream)));
        qInfo("%d kills survived (%s): %d mid-stream, %ld acknowledged edits all present", trials,
              qPrintable(mode), killedMidStream, acknowledged);
    }
};

QTEST_GUILESS_MAIN(TestCrashSafety)
#include "tst_crashsafety.moc"
