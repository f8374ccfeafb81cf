// SPDX-License-Identifier: GPL-3.0-or-later
// The EPIC-STATES labelling view driven with synthesized keys: state keys with the schema
// rules, accept-and-next, grid mode, propagation along a track, reviewer mode, undo/redo,
// and 100 crops labelled with the keyboard alone.
#include "core/labels/statelabel.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/project.h"
#include "db/videorepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/states/cropqueuemodel.h"
#include "widgets/states/schemaeditor.h"
#include "widgets/states/statelabeller.h"
#include "widgets/views/statesview.h"

#include "testsupport.h"

#include <opencv2/imgproc.hpp>

#include <QElapsedTimer>
#include <QLineEdit>
#include <QListView>
#include <QTableWidget>
#include <QTreeWidget>
#include <QUndoStack>

using namespace hp;
namespace fs = std::filesystem;

class TestStatesView : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    int m_projects = 0;

    /// A project with `n` crops of `category` on one track ("t"), in track order.
    std::unique_ptr<db::Project> project(int n, const std::string& category = "drawer")
    {
        auto p = std::make_unique<db::Project>(db::Project::create(
            test::path(m_dir, ("p" + std::to_string(m_projects++) + ".handprobe").c_str())));
        db::LabelRepository repo(p->connection());
        db::writeTransaction(p->connection(), [&] {
            for (int k = 0; k < n; ++k) {
                db::StateCropRecord c;
                c.file = "crop_" + std::to_string(1000 + k) + ".jpg";
                c.category = category;
                c.participant = "P01";
                c.split = "train";
                c.trackKey = "t";
                c.sampleIndex = k;
                repo.addCrop(c);
            }
        });
        return p;
    }

    static std::string statesOf(db::Project& p, const std::string& file)
    {
        db::LabelRepository repo(p.connection());
        const auto labels = repo.labelsOf(repo.cropByFile(file)->id);
        return labels.empty() ? std::string("<none>") : labels.back().states;
    }

    struct Fixture {
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session{&jobs, &log};
        ui::StatesView view{session};
        db::Project* project = nullptr;

        explicit Fixture(std::unique_ptr<db::Project> p)
        {
            project = p.get();
            session.setProject(std::move(p));
            view.setAnnotator(QStringLiteral("ann"));
            view.resize(1200, 800);
        }
        ui::StateLabeller& labeller() { return *view.labeller(); }
        void key(char c) { QTest::keyClick(labeller().queueView(), c); }
        void key(Qt::Key k) { QTest::keyClick(labeller().queueView(), k); }
    };

private Q_SLOTS:
    void keysFollowTheSchemaRules_data()
    {
        QTest::addColumn<QString>("keys");
        QTest::addColumn<QString>("expected");
        QTest::newRow("open") << "O"
                              << "open";
        QTest::newRow("close clears its opposite open") << "OC"
                                                        << "close";
        QTest::newRow("pressing a set state clears it") << "OO"
                                                        << "";
        QTest::newRow("ambiguous clears the rest") << "OA"
                                                   << "ambiguous";
        QTest::newRow("a state clears ambiguous") << "AC"
                                                  << "close";
        QTest::newRow("raw does not apply to a drawer") << "R"
                                                        << "<none>";
    }
    void keysFollowTheSchemaRules()
    {
        QFETCH(QString, keys);
        QFETCH(QString, expected);
        Fixture f(project(2));
        for (const QChar c : keys)
            f.key(c.toLatin1());
        QCOMPARE(QString::fromStdString(statesOf(*f.project, "crop_1000.jpg")), expected);
        QCOMPARE(QString::fromStdString(statesOf(*f.project, "crop_1001.jpg")),
                 QStringLiteral("<none>"));
    }

    void combinedStatesKeepSchemaOrder()
    {
        Fixture f(project(1, "jar"));
        f.key('I'); // inhand
        f.key('O'); // open
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("open,inhand"));
        f.key('T'); // outofhand replaces inhand
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("open,outofhand"));
    }

    void undoRedoRestoreTheStoredLabel()
    {
        Fixture f(project(1));
        f.key('O');
        f.key('C');
        QCOMPARE(f.view.undoStack()->count(), 2);
        f.view.undoStack()->undo();
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("open"));
        f.view.undoStack()->undo();
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("<none>"));
        f.view.undoStack()->redo();
        f.view.undoStack()->redo();
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("close"));
        // The queue row shows what is stored.
        QCOMPARE(f.labeller().model()->index(0).data(ui::CropQueueModel::StatesRole).toString(),
                 QStringLiteral("close"));
    }

    void hundredCropsWithTheKeyboardAlone()
    {
        Fixture f(project(100));
        QElapsedTimer timer;
        timer.start();
        for (int k = 0; k < 100; ++k) {
            f.key(k % 3 ? 'O' : 'C');
            f.key(Qt::Key_Return);
        }
        const double minutes = double(timer.elapsed()) / 60000.0;
        db::LabelRepository repo(f.project->connection());
        int labelled = 0;
        for (const db::CropQueueRow& r : repo.queue({})) {
            QVERIFY(r.label);
            QCOMPARE(r.label->annotator, std::string("ann"));
            QCOMPARE(r.label->states,
                     std::string(r.crop.sampleIndex.value() % 3 ? "open" : "close"));
            ++labelled;
        }
        QCOMPARE(labelled, 100);
        qInfo("100 crops labelled by key in %.0f ms: %.0f labels/min", minutes * 60000.0,
              100 / std::max(minutes, 1e-9));
        // Progress counts per category and state.
        const auto progress = repo.progress();
        QCOMPARE(progress.at("drawer").labelled, std::int64_t(100));
        QCOMPARE(progress.at("drawer").states.at("open"), std::int64_t(66));
        QCOMPARE(progress.at("drawer").states.at("close"), std::int64_t(34));
    }

    void nextUnlabelledSkipsLabelledCrops()
    {
        Fixture f(project(4));
        f.labeller().selectRow(1);
        f.key('O');
        f.labeller().selectRow(0);
        f.key('O');
        f.key('U');
        QCOMPARE(f.labeller().queueView()->currentIndex().row(), 2);
    }

    void gridModeLabelsTheSelection()
    {
        Fixture f(project(6));
        f.key('G');
        QVERIFY(f.labeller().gridMode());
        QCOMPARE(f.labeller().queueView()->viewMode(), QListView::IconMode);
        f.labeller().queueView()->selectAll();
        f.key('C');
        for (int k = 0; k < 6; ++k)
            QCOMPARE(statesOf(*f.project, "crop_" + std::to_string(1000 + k) + ".jpg"),
                     std::string("close"));
        QCOMPARE(f.view.undoStack()->count(), 1); // one step for the whole selection
        f.view.undoStack()->undo();
        QCOMPARE(statesOf(*f.project, "crop_1003.jpg"), std::string("<none>"));
    }

    void propagationRunsAlongTheTrackUntilStopped()
    {
        Fixture f(project(5));
        f.key('O');
        f.key('L');
        QVERIFY(f.labeller().isPropagating());
        QTRY_VERIFY_WITH_TIMEOUT(!f.labeller().isPropagating(), 5000); // ends with the track
        for (int k = 0; k < 5; ++k)
            QCOMPARE(statesOf(*f.project, "crop_" + std::to_string(1000 + k) + ".jpg"),
                     std::string("open"));

        Fixture g(project(40));
        g.key('C');
        g.key('L');
        QTRY_VERIFY_WITH_TIMEOUT(g.labeller().queueView()->currentIndex().row() >= 2, 5000);
        g.key(Qt::Key_Escape);
        QVERIFY(!g.labeller().isPropagating());
        const int stoppedAt = g.labeller().queueView()->currentIndex().row();
        QVERIFY(stoppedAt < 39);
        QCOMPARE(statesOf(*g.project, "crop_1039.jpg"), std::string("<none>"));
    }

    void reviewerModeWalksPendingLabels()
    {
        Fixture f(project(3));
        for (int k = 0; k < 3; ++k) {
            f.key('O');
            f.key(Qt::Key_Return);
        }
        f.labeller().setReviewMode(true);
        QCOMPARE(f.labeller().queueView()->currentIndex().row(), 0);
        f.key(Qt::Key_Return); // accept, on to the next pending label
        QCOMPARE(f.labeller().queueView()->currentIndex().row(), 1);
        auto* comment = f.labeller().findChild<QLineEdit*>();
        QVERIFY(comment);
        comment->setText(QStringLiteral("drawer is half open"));
        f.key(Qt::Key_Delete);
        db::LabelRepository repo(f.project->connection());
        const auto first = repo.labelsOf(repo.cropByFile("crop_1000.jpg")->id).back();
        QCOMPARE(first.review, db::ReviewStatus::Accepted);
        QCOMPARE(first.reviewer, std::string("ann"));
        QVERIFY(!first.reviewedAt.empty());
        const auto second = repo.labelsOf(repo.cropByFile("crop_1001.jpg")->id).back();
        QCOMPARE(second.review, db::ReviewStatus::Rejected);
        QCOMPARE(second.reviewComment, std::string("drawer is half open"));
        QCOMPARE(repo.labelsOf(repo.cropByFile("crop_1002.jpg")->id).back().review,
                 db::ReviewStatus::Pending);
        // Relabelling a reviewed crop sends it back to review.
        f.labeller().setReviewMode(false);
        f.labeller().selectRow(0);
        f.key('C');
        QCOMPARE(repo.labelsOf(repo.cropByFile("crop_1000.jpg")->id).back().review,
                 db::ReviewStatus::Pending);
    }

    void contextFramesComeFromTheVideoFile()
    {
        // A crop with no image file, from frame 40 of a video file: the crop is cut from the
        // decoded frame and the context frames are the right ones (the pattern's number).
        const core::TestPattern pattern(160, 96);
        const fs::path video = test::path(m_dir, "context.mp4");
        {
            core::VideoWriter writer(video, pattern.width(), pattern.height());
            for (int i = 0; i < 80; ++i)
                writer.write(pattern.frame(i));
            writer.finish();
        }
        auto p = project(0);
        db::writeTransaction(p->connection(), [&] {
            db::VideoRecord v;
            v.code = "P01_01";
            v.participant = "P01";
            v.path = video.string();
            v.sourceKind = "file";
            v.fps = 30;
            v.frameCount = 80;
            v.width = pattern.width();
            v.height = pattern.height();
            db::VideoRepository(p->connection()).add(v);
            db::StateCropRecord c;
            c.file = "no_such_crop.jpg";
            c.category = "drawer";
            c.participant = "P01";
            c.videoCode = "P01_01";
            c.frameNumber = 40;
            c.box = std::array<std::int64_t, 4>{10, 50, 60, 90};
            db::LabelRepository(p->connection()).addCrop(c);
        });
        Fixture f(std::move(p));
        f.view.show();
        f.labeller().selectRow(0);
        QTRY_VERIFY_WITH_TIMEOUT(!f.labeller().contextImage(3).isNull(), 20000);
        QCOMPARE(f.labeller().cropImage().size(), QSize(50, 40));
        const int expected[] = {10, 25, 55, 70}; // frame numbers from 1, the pattern's from 0
        for (int k = 0; k < 4; ++k) {
            const QImage img = f.labeller().contextImage(k).convertToFormat(QImage::Format_RGB32);
            const cv::Mat bgra(img.height(), img.width(), CV_8UC4,
                               const_cast<uchar*>(img.constBits()),
                               std::size_t(img.bytesPerLine()));
            cv::Mat bgr;
            cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
            QCOMPARE(pattern.readNumber(bgr), std::int64_t(expected[k] - 1));
        }
    }

    void schemaEditsChangeTheKeysOffered()
    {
        Fixture f(project(1));
        auto* editor = f.view.findChild<ui::SchemaEditor*>();
        QVERIFY(editor);
        editor->setCategory(QStringLiteral("drawer"));
        QTableWidget* table = editor->table();
        // Row 4 is "raw": make it apply to drawers.
        QCOMPARE(table->item(4, 0)->text(), QStringLiteral("raw"));
        table->item(4, 1)->setText(QStringLiteral("R"));
        table->item(4, 0)->setCheckState(Qt::Checked);
        f.labeller().selectRow(0);
        f.key('R');
        QCOMPARE(statesOf(*f.project, "crop_1000.jpg"), std::string("raw"));
    }
};

QTEST_MAIN(TestStatesView)
#include "tst_statesview.moc"
