// SPDX-License-Identifier: GPL-3.0-or-later
// The training view on the project's jobs table: persisted and headless jobs, lost
// processes, live curves that grow while another connection (a headless job) writes.
#include "core/base/feedback.h"
#include "db/connection.h"
#include "db/jobrepository.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/joblistmodel.h"
#include "widgets/jobs/jobpanel.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/plots/lossplot.h"
#include "widgets/training/jobhistorymodel.h"
#include "widgets/views/trainingview.h"

#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QComboBox>
#include <QProgressBar>
#include <QSignalSpy>
#include <QTableView>

#include <atomic>
#include <chrono>
#include <thread>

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
        QVERIFY(view.findChild<QProgressBar*>()->isVisible());
        QVERIFY(view.plot()->shownPlaceholder().isEmpty());
        // Without curves the plot says why: nothing selected, or nothing reported yet.
        view.table()->clearSelection();
        QCOMPARE(view.plot()->runs().size(), 0);
        QCOMPARE(view.plot()->shownPlaceholder(),
                 QStringLiteral("Select jobs in the table to draw their curves"));
        view.table()->selectRow(view.model()->rowOf(old));
        QCOMPARE(view.plot()->shownPlaceholder(),
                 QStringLiteral("The selected jobs have reported no metrics yet"));
        view.table()->selectRow(view.model()->rowOf(id));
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

    void emptyProjectSaysWhatToDo()
    {
        QTemporaryDir dir;
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        session.setProject(std::make_unique<db::Project>(
            db::Project::create((dir.path() + QStringLiteral("/p.handprobe")).toStdString())));
        TrainingView view(session);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QCOMPARE(view.plot()->shownPlaceholder(),
                 QStringLiteral("No training job yet: “New job…” starts one"));
        // No current job, so no progress bar that would read as an empty text box.
        QVERIFY(!view.findChild<QProgressBar*>()->isVisible());
    }

    void jobDockListsNewestFirst()
    {
        // The dock is two rows high: the newest job is row 0, a selection stays on its job
        // while jobs are added, and a job that starts is scrolled into view.
        JobRunner runner;
        QAbstractItemModelTester tester(runner.model(),
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        JobPanel panel(runner);
        panel.resize(500, 110);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        std::atomic<int> released{0}; // jobs 1 and 2 wait until their number is released
        const auto waitFor = [&released](int job) {
            return [&released, job](core::Feedback& feedback) {
                while (released < job) {
                    feedback.throwIfCanceled();
                    std::this_thread::sleep_for(std::chrono::milliseconds(2));
                }
            };
        };
        const int first = runner.submit(QStringLiteral("blocker"), waitFor(1));
        const int second = runner.submit(QStringLiteral("second"), waitFor(2));
        QTableView* view = panel.view();
        view->selectRow(runner.model()->rowOf(first));
        std::vector<int> ids;
        for (int i = 0; i < 6; ++i)
            ids.push_back(runner.submit(QStringLiteral("job %1").arg(i), [](core::Feedback&) {}));
        const JobListModel* model = runner.model();
        QCOMPARE(model->index(0, 0).data(JobListModel::JobIdRole).toInt(), ids.back());
        QCOMPARE(model->index(0, 0).data().toString(), QStringLiteral("job 5"));
        QCOMPARE(model->rowOf(first), 7);
        QCOMPARE(view->currentIndex().data(JobListModel::JobIdRole).toInt(), first);
        QCOMPARE(view->selectionModel()->selectedRows().size(), 1);
        QCOMPARE(view->selectionModel()->selectedRows().front().row(), 7);
        QSignalSpy started(&runner, &JobRunner::jobStarted);
        released = 1;
        QTRY_VERIFY(started.contains(QList<QVariant>{second}));
        QCoreApplication::processEvents();
        const QRect row = view->visualRect(model->index(model->rowOf(second), 0));
        QVERIFY2(view->viewport()->rect().intersects(row), "the started job is scrolled into view");
        QCOMPARE(view->currentIndex().data(JobListModel::JobIdRole).toInt(), first);
        released = 2;
        runner.waitForDone();
        QTRY_COMPARE(
            model->index(model->rowOf(first), JobListModel::StatusColumn).data().toString(),
            QStringLiteral("succeeded"));
    }
};

QTEST_MAIN(TestTrainingView)
#include "tst_trainingview.moc"
