// SPDX-License-Identifier: GPL-3.0-or-later
// A GUI-like process (this test: reads and edits on its own thread) and headless jobs (child
// processes) write one project at the same time. No "database is locked" may reach anyone, no
// update may be lost, and every acknowledged edit must be there at the end.
// Runs for $HP_LOAD_SECONDS (default 15 s in CI; docs/reliability.md reports a 5-minute run).
#include "db/connection.h"
#include "db/project.h"

#include "testsupport.h"

#include <QElapsedTimer>

#include <algorithm>
#include <memory>

using namespace hp;

namespace {

struct Writer {
    std::unique_ptr<QProcess> process;
    QString mode;
    long acked = 0;
    QString error;
    QByteArray pending;

    void drain()
    {
        pending += process->readAllStandardOutput();
        qsizetype newline;
        while ((newline = pending.indexOf('\n')) >= 0) {
            const QByteArray line = pending.left(newline);
            pending.remove(0, newline + 1);
            if (line.startsWith("ack ") || line.startsWith("done "))
                acked = line.mid(line.indexOf(' ') + 1).toLong();
            else if (line.startsWith("error: "))
                error = QString::fromUtf8(line);
        }
    }
};

} // namespace

class TestConcurrency : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void guiAndTwoJobsShareAProject()
    {
        const double seconds = qEnvironmentVariableIsSet("HP_LOAD_SECONDS")
                                   ? qEnvironmentVariable("HP_LOAD_SECONDS").toDouble()
                                   : 15.0;
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("p.handprobe"));
        db::Project gui = db::Project::create(file.toStdString());

        std::vector<Writer> writers;
        for (const auto& [mode, tag] :
             {std::pair{"jobs", "training"}, {"videos", "P02"}, {"counter", "labeller"}}) {
            Writer w;
            w.mode = QLatin1String(mode);
            w.process = std::make_unique<QProcess>();
            w.process->start(QStringLiteral(HP_DBWRITER),
                             {file, w.mode, QLatin1String(tag), QString::number(seconds)});
            QVERIFY(w.process->waitForStarted());
            writers.push_back(std::move(w));
        }

        // The "GUI": increments the shared counter (an annotation edit) and reads counts (a
        // view refresh) in a loop, timing each write to find the worst stall.
        QElapsedTimer clock;
        clock.start();
        long guiEdits = 0;
        long guiReads = 0;
        qint64 worstWriteMs = 0;
        db::Connection& c = gui.connection();
        while (clock.elapsed() < qint64(seconds * 1000)) {
            QElapsedTimer write;
            write.start();
            db::writeTransaction(c, [&] {
                const std::string value =
                    c.queryText("SELECT value FROM meta WHERE key = 'counter'");
                const long next = (value.empty() ? 0 : std::stol(value)) + 1;
                c.prepare("INSERT INTO meta(key, value) VALUES ('counter', ?) ON CONFLICT(key) "
                          "DO UPDATE SET value = excluded.value")
                    .bind(1, std::to_string(next))
                    .run();
            });
            worstWriteMs = std::max(worstWriteMs, write.elapsed());
            ++guiEdits;
            gui.info();
            ++guiReads;
            for (Writer& w : writers)
                w.drain();
        }
        for (Writer& w : writers) {
            QVERIFY(w.process->waitForFinished(60000));
            w.drain();
            QVERIFY2(w.error.isEmpty(), qPrintable(w.mode + QStringLiteral(": ") + w.error));
            QCOMPARE(w.process->exitCode(), 0);
        }

        const long jobAcks = writers[0].acked;
        const long importAcks = writers[1].acked;
        const long counterAcks = writers[2].acked;
        QCOMPARE(long(c.queryInt("SELECT count(*) FROM job_metrics")), jobAcks);
        QCOMPARE(long(c.queryInt("SELECT count(*) FROM videos")), importAcks);
        QCOMPARE(std::stol(c.queryText("SELECT value FROM meta WHERE key = 'counter'")),
                 counterAcks + guiEdits); // no lost update between processes
        qInfo("%.0f s: job steps %ld, import transactions %ld, counter increments %ld (writer) + "
              "%ld (gui), gui reads %ld; %.0f commits/s in all; worst gui write %lld ms",
              seconds, jobAcks, importAcks, counterAcks, guiEdits, guiReads,
              double(jobAcks * 2 + importAcks + counterAcks + guiEdits) / seconds, worstWriteMs);
    }
};

QTEST_GUILESS_MAIN(TestConcurrency)
#include "tst_concurrency.moc"
