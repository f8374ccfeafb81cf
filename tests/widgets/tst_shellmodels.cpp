// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/project.h"
#include "db/videorepository.h"
#include "widgets/common/messagebar.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/models/projectbrowsermodel.h"
#include "widgets/overview/projectoverview.h"

#include "testsupport.h"

#include <QAbstractItemModelTester>

#include <thread>

using namespace hp;

class TestShellModels : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void browserGroupsVideosByParticipant()
    {
        QTemporaryDir dir;
        db::Project p = db::Project::create(test::path(dir, "p.handprobe"));
        db::VideoRepository videos(p.connection());
        videos.add({0, "P02_01", "P02", "a.mp4", "file", 50, 100, 456, 256});
        const auto target = videos.add({0, "P01_11", "P01", "b.mp4", "file", 59.94, 200, 456, 256});
        videos.add({0, "P01_02", "P01", "c.mp4", "file", 50, 300, 456, 256});
        ui::ProjectBrowserModel model;
        QAbstractItemModelTester tester(&model);
        model.reload(p.connection());
        QCOMPARE(model.rowCount(), 2);
        const QModelIndex p01 = model.index(0, 0);
        QCOMPARE(p01.data().toString(), QStringLiteral("P01"));
        QCOMPARE(model.rowCount(p01), 2);
        QCOMPARE(model.index(0, 0, p01).data().toString(), QStringLiteral("P01_02"));
        const QModelIndex found = model.findVideo(target);
        QVERIFY(found.isValid());
        QCOMPARE(found.data(ui::ProjectBrowserModel::CodeRole).toString(),
                 QStringLiteral("P01_11"));
        QCOMPARE(found.parent(), p01);
    }

    void logModelCapsAndReceivesEngineMessages()
    {
        ui::LogModel model(nullptr, 3);
        QAbstractItemModelTester tester(&model);
        for (int i = 0; i < 5; ++i)
            model.append(core::LogLevel::Info, QStringLiteral("t"), QString::number(i));
        QCOMPARE(model.rowCount(), 3);
        QCOMPARE(model.index(0, ui::LogModel::MessageColumn).data().toString(),
                 QStringLiteral("2"));
        auto sink = model.installEngineSink();
        std::thread([] {
            core::logMessage(core::LogLevel::Warning, "engine", "from a worker");
        }).join();
        QTRY_COMPARE(model.index(2, ui::LogModel::MessageColumn).data().toString(),
                     QStringLiteral("from a worker"));
        core::setLogSink(nullptr);
    }

    void overviewShowsProjectCounts()
    {
        QTemporaryDir dir;
        auto project =
            std::make_unique<db::Project>(db::Project::create(test::path(dir, "p.handprobe")));
        db::VideoRepository(project->connection())
            .add({0, "P01_01", "P01", "a.mp4", "file", 50, 1234, 456, 256});
        ui::JobRunner runner;
        ui::LogModel log;
        ui::ProjectSession session(&runner, &log);
        ui::ProjectOverview overview(session);
        QCOMPARE(overview.cardValue("videos"), QStringLiteral("–"));
        session.setProject(std::move(project));
        QCOMPARE(overview.cardValue("videos"), QStringLiteral("1"));
        QCOMPARE(overview.cardValue("frames"), QLocale().toString(1234));
        session.closeProject();
        QCOMPARE(overview.cardValue("videos"), QStringLiteral("–"));
    }

    void messageBarKeepsErrorsVisible()
    {
        ui::MessageBar bar;
        bar.push(ui::MessageBar::Level::Critical, QStringLiteral("Job failed:"),
                 QStringLiteral("disk full"));
        QVERIFY(!bar.isHidden());
        QVERIFY(bar.currentText().contains(QStringLiteral("disk full")));
    }
};

QTEST_MAIN(TestShellModels)
#include "tst_shellmodels.moc"
