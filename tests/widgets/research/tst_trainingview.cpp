// SPDX-License-Identifier: GPL-3.0-or-later
// The training view on the project's jobs table: persisted and headless jobs, lost
// processes, live curves that grow while another connection (a headless job) writes.
#include "db/connection.h"
#include "db/jobrepository.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/plots/lossplot.h"
#include "widgets/training/jobhistorymodel.h"
#include "widgets/views/trainingview.h"

#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QComboBox>
#include <QTableView>

using namespace hp;
using namespace hp::ui;

class TestTrainingView : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void historyModel()
    {
        JobHistoryModel model;
        QAbstractItemModelTester tester(&model,
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        db::JobRecord running;
        running.id = 7;
        running.kind = "train-states";
        running.title = "train tsc+ohc";
        running.status = db::JobStatus::Running;
        running.pid = 4242;
        running.progress = 0.25;
        running.rate = 120;
        running.unit = "img";
        running.etaSeconds = 125;
        db::JobRecord failed;
        failed.id = 6;
        failed.kind = "train-acp";
        failed.status = db::JobStatus::Failed;
        failed.error = "out.pt: disk full\ndetails";
        model.setAliveCheck([](qint64 pid) { return pid == 4242; });
        model.setJobs({running, failed});
        QCOMPARE(model.rowCount(), 2);
        QCOMPARE(model.index(0, JobHistoryModel::StatusColumn).data().toString(),
                 QStringLiteral("running"));
        QCOMPARE(model.index(0, JobHistoryModel::RateColumn).data().toString(),
                 QStringLiteral("120 img/s, ETA 2 min 05 s"));
        QCOMPARE(model.index(0, JobHistoryModel::ProgressColumn).data().toString(),
                 QStringLiteral("25.0 %"));
        QCOMPARE(model.index(1, JobHistoryModel::ErrorColumn).data().toString(),
                 QStringLiteral("out.pt: disk full"));
        // The process died: the job is shown as lost, not running.
        model.setAliveCheck([](qint64) { return false; });
        QCOMPARE(model.index(0, 0).data(JobHistoryModel::StatusRole).toString(),
                 QStringLiteral("lost"));
        QCOMPARE(model.rowOf(6), 1);
        QCOMPARE(formatDuration(3725), QStringLiteral("1 h 02 min"));
        QVERIFY(formatDuration(-1).isEmpty());
    }

    void viewFollowsAHeadlessJob()
    {
        QTemporaryDir dir;
        const std::string file = (dir.path() + QStringLiteral("/p.handprobe")).toStdString();
        auto project = std::make_unique<db::Project>(db::Project::create(file));
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        // The "headless job": its own connection, as a second process would have.
        db::Connection headless = project->connect();
        db::JobRepository writer(headless);
        const auto id =
            writer.create("train-states", "train tsc+ohc", R"({"method":"tsc+ohc","out":"a.pt"})");
        writer.markRunning(id, qint64(QCoreApplication::applicationPid()));
        for (int step = 0; step < 5; ++step)
            writer.addMetric(id, "loss", step, std::nullopt, 2.0 / (step + 1));
        writer.addMetric(id, "lr", 0, std::nullopt, 1e-4);
        writer.appendLog(id, "info", "epoch 1 done");
        writer.updateProgress(id, "epoch 1/10", 0.1, 50.0, "img", 90.0);
        const auto old = writer.create("train-acp", "train acp", "{}");
        writer.finish(old, db::JobStatus::Failed, "acp.pt: no frames");
        session.setProject(std::move(project));

        TrainingView view(session);
        view.resize(1200, 800);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.refresh();
        QCOMPARE(view.model()->rowCount(), 2);
        QCOMPARE(view.model()->index(1, JobHistoryModel::StatusColumn).data().toString(),
                 QStringLiteral("running"));
        // Select the running job: its loss curve (raw + smoothed) is drawn.
        view.table()->selectRow(view.model()->rowOf(id));
        QCOMPARE(view.seriesBox()->currentText(), QStringLiteral("loss"));
        QCOMPARE(view.seriesBox()->count(), 2);
        QCOMPARE(view.plot()->graphCount(), 2);
        QCOMPARE(view.plot()->runs().at(0).values.size(), 5);
        // The headless job writes more; the next poll shows it.
        for (int step = 5; step < 8; ++step)
            writer.addMetric(id, "loss", step, std::nullopt, 2.0 / (step + 1));
        view.refresh();
        QCOMPARE(view.plot()->runs().at(0).values.size(), 8);
        // Overlay: select both jobs; the failed one has no loss, so still one run.
        view.table()->selectAll();
        QCOMPARE(view.plot()->runs().size(), 1);
        writer.finish(id, db::JobStatus::Canceled);
        view.refresh();
        QCOMPARE(view.model()
                     ->index(view.model()->rowOf(id), JobHistoryModel::StatusColumn)
                     .data()
                     .toString(),
                 QStringLiteral("canceled"));
    }
};

QTEST_MAIN(TestTrainingView)
#include "tst_trainingview.moc"
