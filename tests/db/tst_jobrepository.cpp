// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/jobrepository.h"
#include "db/project.h"

#include "testsupport.h"

using namespace hp;

class TestJobRepository : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void lifecycle()
    {
        QTemporaryDir dir;
        db::Project p = db::Project::create(test::path(dir, "p.handprobe"));
        db::JobRepository jobs(p.connection());
        const auto id = jobs.create("train-states", "TSC+OHC seed 0", R"({"epochs":2})");
        QCOMPARE(jobs.find(id)->status, db::JobStatus::Queued);
        jobs.markRunning(id, 4242);
        jobs.updateProgress(id, "epoch 1", 0.5, 120.0, "img", 30.0);
        auto j = jobs.find(id);
        QCOMPARE(j->status, db::JobStatus::Running);
        QCOMPARE(*j->pid, 4242);
        QCOMPARE(j->progress, 0.5);
        QCOMPARE(QString::fromStdString(j->stage), QStringLiteral("epoch 1"));
        jobs.addMetric(id, "loss", 1, 0.1, 2.5);
        jobs.addMetric(id, "loss", 2, 0.2, 2.0);
        jobs.addMetric(id, "loss", 2, 0.2, 1.9); // a resumed job may rewrite a step
        jobs.appendLog(id, "info", "started");
        jobs.finish(id, db::JobStatus::Failed, "out of memory");
        j = jobs.find(id);
        QCOMPARE(j->status, db::JobStatus::Failed);
        QCOMPARE(QString::fromStdString(j->error), QStringLiteral("out of memory"));
        QVERIFY(!j->finishedAt.empty());
        const auto loss = jobs.metrics(id, "loss");
        QCOMPARE(int(loss.size()), 2);
        QCOMPARE(loss[1].value, 1.9);
        QCOMPARE(int(jobs.metricSeries(id).size()), 1);
        QCOMPARE(int(jobs.log(id).size()), 1);
        QCOMPARE(p.info().jobs, 1);
    }

    void unknownStatusIsRefused()
    {
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, db::parseJobStatus("exploded"));
        QCOMPARE(db::parseJobStatus("canceled"), db::JobStatus::Canceled);
    }
};

QTEST_GUILESS_MAIN(TestJobRepository)
#include "tst_jobrepository.moc"
