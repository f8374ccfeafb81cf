// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "widgets/jobs/joblistmodel.h"
#include "widgets/jobs/jobrunner.h"

#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QSignalSpy>

#include <algorithm>
#include <atomic>
#include <thread>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

using namespace hp;
using ui::JobOutcome;

Q_DECLARE_METATYPE(hp::ui::JobOutcome)

class TestJobRunner : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { qRegisterMetaType<JobOutcome>(); }

    void reportsProgressAndSuccess()
    {
        ui::JobRunner runner;
        QAbstractItemModelTester tester(runner.model());
        QSignalSpy progress(&runner, &ui::JobRunner::jobProgress);
        QSignalSpy finished(&runner, &ui::JobRunner::jobFinished);
        const Qt::HANDLE guiThread = QThread::currentThreadId();
        std::atomic<bool> ranElsewhere{false};
        const int id = runner.submit(QStringLiteral("count"), [&](core::Feedback& fb) {
            ranElsewhere = QThread::currentThreadId() != guiThread;
            fb.setStage("counting");
            for (int i = 1; i <= 5; ++i)
                fb.setProgress(i, 5, "items");
        });
        QTRY_COMPARE(finished.count(), 1);
        QVERIFY(ranElsewhere);
        QCOMPARE(finished.at(0).at(0).toInt(), id);
        QCOMPARE(finished.at(0).at(1).value<JobOutcome>().status, JobOutcome::Status::Succeeded);
        QVERIFY(progress.count() >= 1);
        QCOMPARE(progress.last().at(1).toDouble(), 1.0);
        const QModelIndex status = runner.model()->index(0, ui::JobListModel::StatusColumn);
        QCOMPARE(status.data().toString(), QStringLiteral("succeeded"));
    }

    void failureBecomesAnOutcomeAndStaysListed()
    {
        ui::JobRunner runner;
        QSignalSpy finished(&runner, &ui::JobRunner::jobFinished);
        runner.submit(QStringLiteral("broken"), [](core::Feedback&) {
            throw core::FileError("/data/x.pkl", "truncated pickle");
        });
        QTRY_COMPARE(finished.count(), 1);
        const auto outcome = finished.at(0).at(1).value<JobOutcome>();
        QCOMPARE(outcome.status, JobOutcome::Status::Failed);
        QCOMPARE(outcome.message, QStringLiteral("/data/x.pkl: truncated pickle"));
        QCOMPARE(runner.model()->rowCount(), 1);
        QCOMPARE(runner.model()->index(0, 0).data(ui::JobListModel::ErrorRole).toString(),
                 outcome.message);
        runner.model()->clearFinished();
        QCOMPARE(runner.model()->rowCount(), 0);
    }

    void cancelStopsCooperatively()
    {
        ui::JobRunner runner;
        QSignalSpy started(&runner, &ui::JobRunner::jobStarted);
        QSignalSpy finished(&runner, &ui::JobRunner::jobFinished);
        std::atomic<int> iterations{0};
        const int id = runner.submit(QStringLiteral("endless"), [&](core::Feedback& fb) {
            while (true) {
                fb.throwIfCanceled();
                ++iterations;
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        });
        QTRY_COMPARE(started.count(), 1);
        QTRY_VERIFY(iterations > 2);
        runner.cancel(id);
        QTRY_COMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(1).value<JobOutcome>().status, JobOutcome::Status::Canceled);
    }

    void computeJobsRunOneAtATime()
    {
        ui::JobRunner runner;
        std::atomic<int> active{0};
        std::atomic<int> maxActive{0};
        QSignalSpy finished(&runner, &ui::JobRunner::jobFinished);
        for (int i = 0; i < 3; ++i) {
            runner.submit(QStringLiteral("job %1").arg(i), [&](core::Feedback&) {
                const int now = ++active;
                maxActive = std::max(maxActive.load(), now);
                std::this_thread::sleep_for(std::chrono::milliseconds(30));
                --active;
            });
        }
        QTRY_COMPARE(finished.count(), 3);
        QCOMPARE(maxActive.load(), 1);
    }

    void computeJobsRunNicerThanTheGuiThread()
    {
#ifndef __linux__
        QSKIP("thread priorities are lowered on Linux only");
#else
        // A compute job's thread, and a thread it starts (as LibTorch's pool does), yield to
        // the GUI thread; I/O jobs keep its priority.
        const auto niceOfThisThread = [] {
            return ::getpriority(PRIO_PROCESS, id_t(::syscall(SYS_gettid)));
        };
        const int gui = niceOfThisThread();
        if (gui >= 19)
            QSKIP("the test runs at the lowest priority already");
        ui::JobRunner runner;
        std::atomic<int> compute{-100}, child{-100}, io{-100};
        QSignalSpy finished(&runner, &ui::JobRunner::jobFinished);
        runner.submit(QStringLiteral("compute"), [&](core::Feedback&) {
            compute = niceOfThisThread();
            std::thread t([&] { child = niceOfThisThread(); });
            t.join();
        });
        runner.submit(
            QStringLiteral("io"), [&](core::Feedback&) { io = niceOfThisThread(); },
            ui::JobRunner::Pool::Io);
        QTRY_COMPARE(finished.count(), 2);
        QCOMPARE(compute.load(), std::min(19, gui + 10));
        QCOMPARE(child.load(), compute.load());
        QCOMPARE(io.load(), gui);
#endif
    }

    void destructorCancelsAndWaits()
    {
        std::atomic<bool> sawCancel{false};
        {
            ui::JobRunner runner;
            QSignalSpy started(&runner, &ui::JobRunner::jobStarted);
            runner.submit(QStringLiteral("long"), [&](core::Feedback& fb) {
                while (!fb.isCanceled())
                    std::this_thread::sleep_for(std::chrono::milliseconds(2));
                sawCancel = true;
            });
            QTRY_COMPARE(started.count(), 1);
        }
        QVERIFY(sawCancel);
    }
};

QTEST_MAIN(TestJobRunner)
#include "tst_jobrunner.moc"
