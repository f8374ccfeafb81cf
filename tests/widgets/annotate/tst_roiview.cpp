// SPDX-License-Identifier: GPL-3.0-or-later
// The EPIC-ROI view driven with synthesized mouse and key events: draw a polygon, a polyline
// strip and a brush stroke, move/insert/delete vertices, change attributes, undo/redo; the
// stored regions and the rasterised GT masks are checked.
#include "core/roi/roiraster.h"
#include "db/connection.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/roi/regionlist.h"
#include "widgets/roi/roicanvas.h"
#include "widgets/views/roiview.h"

#include "testsupport.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QUndoStack>

#include <opencv2/core.hpp>

using namespace hp;
using Tool = ui::RoiCanvas::Tool;

class TestRoiView : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    int m_projects = 0;

    struct Fixture {
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session{&jobs, &log};
        std::unique_ptr<ui::RoiView> view;
        db::Project* project = nullptr;
        std::int64_t frameId = 0;

        explicit Fixture(std::unique_ptr<db::Project> p)
        {
            project = p.get();
            db::RoiRepository repo(p->connection());
            db::RoiFrameRecord f{
                0, "P01_11_frame_0000003280", "P01_11", 3280, 1920, 1080, {}, "validation"};
            db::writeTransaction(p->connection(), [&] { frameId = repo.ensureFrame(f); });
            session.setProject(std::move(p));
            view = std::make_unique<ui::RoiView>(session);
            view->resize(1100, 700);
            view->show();
            QVERIFY(QTest::qWaitForWindowExposed(view.get()));
            canvas().fit();
        }
        ui::RoiCanvas& canvas() { return *view->canvas(); }
        /// The widget pixel of frame point (x, y).
        QPoint at(double x, double y) { return canvas().toWidget({x, y}).toPoint(); }
        void click(double x, double y)
        {
            QTest::mouseClick(&canvas(), Qt::LeftButton, {}, at(x, y));
        }
        std::vector<db::RoiRegionRecord> stored()
        {
            return db::RoiRepository(project->connection()).regions(frameId);
        }
        void tool(Tool t) { canvas().setTool(t); }
        /// A mouse move to frame point (x, y) with `buttons` held.
        void move(double x, double y, Qt::MouseButtons buttons = Qt::NoButton)
        {
            QMouseEvent e(QEvent::MouseMove, at(x, y), canvas().mapToGlobal(at(x, y)), Qt::NoButton,
                          buttons, Qt::NoModifier);
            QApplication::sendEvent(&canvas(), &e);
        }
    };

    std::unique_ptr<db::Project> project()
    {
        return std::make_unique<db::Project>(db::Project::create(
            test::path(m_dir, ("p" + std::to_string(m_projects++) + ".handprobe").c_str())));
    }

    /// Frame-pixel tolerance of a click (one widget pixel).
    static bool near(core::Vec2 a, core::Vec2 b, double tol)
    {
        return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol;
    }

private Q_SLOTS:
    void drawPolygonAndCloseOnTheFirstVertex()
    {
        Fixture f(project());
        const double tol = 1.0 / f.canvas().zoom();
        f.tool(Tool::Polygon);
        f.click(400, 300);
        f.click(800, 300);
        f.click(800, 700);
        f.click(400, 700);
        QCOMPARE(f.canvas().pending().size(), std::size_t(4));
        f.click(401, 301); // snaps onto the first vertex: closes
        const auto regions = f.stored();
        QCOMPARE(regions.size(), std::size_t(1));
        const core::RoiRegion& r = regions[0].region;
        QCOMPARE(r.shape, core::RoiShape::Polygon);
        QCOMPARE(r.category, 1);
        QCOMPARE(r.points.size(), std::size_t(4));
        QVERIFY(near(r.points[2], {800, 700}, tol));
        QVERIFY(f.canvas().pending().empty());
        QCOMPARE(f.view->regionList()->count(), 1);

        // The rasterised GT: inside is positive for category 1, the 20 px band is ignored.
        db::RoiRepository repo(f.project->connection());
        const cv::Mat raster = repo.composedRaster(*repo.frame(f.frameId));
        const cv::Mat gt0 = core::gtLayer(raster, {"1", 0});
        const cv::Mat gt20 = core::gtLayer(raster, {"1", 20});
        QCOMPARE(int(gt0.at<std::uint8_t>(500, 600)), int(core::kGtPositive));
        QCOMPARE(int(gt0.at<std::uint8_t>(100, 100)), int(core::kGtNegative));
        QCOMPARE(int(gt20.at<std::uint8_t>(500, 790)), int(core::kGtPositive));
        QCOMPARE(int(gt20.at<std::uint8_t>(500, 810)), int(core::kGtIgnored));
        QCOMPARE(int(gt20.at<std::uint8_t>(500, 830)), int(core::kGtNegative));
        QCOMPARE(int(core::gtLayer(raster, {"2", 0}).at<std::uint8_t>(500, 600)),
                 int(core::kGtIgnored));
    }

    void editVerticesWithUndoAndRedo()
    {
        Fixture f(project());
        const double tol = 1.5 / f.canvas().zoom();
        f.tool(Tool::Polygon);
        for (const core::Vec2 v : std::vector<core::Vec2>{{400, 300}, {800, 300}, {800, 700}})
            f.click(v.x, v.y);
        QTest::keyClick(&f.canvas(), Qt::Key_Return);
        QCOMPARE(f.stored().size(), std::size_t(1));

        f.tool(Tool::Select);
        QTest::mousePress(&f.canvas(), Qt::LeftButton, {}, f.at(800, 700));
        f.move(900, 800, Qt::LeftButton);
        QTest::mouseRelease(&f.canvas(), Qt::LeftButton, {}, f.at(900, 800));
        QVERIFY(near(f.stored()[0].region.points[2], {900, 800}, tol));

        f.view->undoStack()->undo();
        QVERIFY(near(f.stored()[0].region.points[2], {800, 700}, tol));
        QVERIFY(near(f.canvas().regions()[0].points[2], {800, 700}, tol)); // canvas follows
        f.view->undoStack()->redo();
        QVERIFY(near(f.stored()[0].region.points[2], {900, 800}, tol));

        // Double click on an edge inserts a vertex there; Delete over a vertex removes it.
        QTest::mouseDClick(&f.canvas(), Qt::LeftButton, {}, f.at(600, 300));
        QCOMPARE(f.stored()[0].region.points.size(), std::size_t(4));
        QVERIFY(near(f.stored()[0].region.points[1], {600, 300}, tol));
        f.move(600, 300);
        QTest::keyClick(&f.canvas(), Qt::Key_Delete);
        QCOMPARE(f.stored()[0].region.points.size(), std::size_t(3));
        // Deleting a vertex of a triangle deletes the region.
        f.move(400, 300);
        QTest::keyClick(&f.canvas(), Qt::Key_Delete);
        QVERIFY(f.stored().empty());
        f.view->undoStack()->undo();
        QCOMPARE(f.stored().size(), std::size_t(1));
        QCOMPARE(f.view->undoStack()->count(), 5);
    }

    void polylineStripAndBrushStroke()
    {
        Fixture f(project());
        f.view->findChild<QDoubleSpinBox*>()->setValue(25);
        f.canvas().setCategory(3);
        f.tool(Tool::Polyline);
        f.click(100, 100);
        f.click(600, 100);
        QTest::mouseDClick(&f.canvas(), Qt::LeftButton, {}, f.at(600, 400));
        auto regions = f.stored();
        QCOMPARE(regions.size(), std::size_t(1));
        QCOMPARE(regions[0].region.shape, core::RoiShape::Polyline);
        QCOMPARE(regions[0].region.width, 25.0);
        QCOMPARE(regions[0].region.category, 3);
        QCOMPARE(regions[0].region.points.size(), std::size_t(3));

        f.tool(Tool::Brush);
        QTest::mousePress(&f.canvas(), Qt::LeftButton, {}, f.at(1000, 500));
        for (int x = 1010; x <= 1200; x += 20)
            f.move(x, 500, Qt::LeftButton);
        QTest::mouseRelease(&f.canvas(), Qt::LeftButton, {}, f.at(1200, 500));
        regions = f.stored();
        QCOMPARE(regions.size(), std::size_t(2));
        QCOMPARE(regions[1].region.shape, core::RoiShape::Brush);
        QVERIFY(regions[1].region.points.size() >= 5);

        // Raster: the strip covers 12 px either side of its centre line, as category 3.
        db::RoiRepository repo(f.project->connection());
        const cv::Mat gt = core::gtLayer(repo.composedRaster(*repo.frame(f.frameId)), {"3", 0});
        QCOMPARE(int(gt.at<std::uint8_t>(100 + 8, 300)), int(core::kGtPositive));
        QCOMPARE(int(gt.at<std::uint8_t>(100 + 16, 300)), int(core::kGtNegative));
    }

    void attributeChangesAreOneMergedUndoStep()
    {
        Fixture f(project());
        f.tool(Tool::Polygon);
        for (const core::Vec2 v : std::vector<core::Vec2>{{400, 300}, {800, 300}, {800, 700}})
            f.click(v.x, v.y);
        QTest::keyClick(&f.canvas(), Qt::Key_Return);
        f.tool(Tool::Select);
        f.click(700, 400); // selects the region
        QCOMPARE(f.canvas().selectedRegion(), 0);
        const auto boxes = f.view->findChildren<QComboBox*>();
        QComboBox* category = boxes[0];
        QComboBox* action = boxes[1];
        category->setCurrentIndex(1); // non-COCO object
        action->setCurrentIndex(action->findData(QStringLiteral("open")));
        const core::RoiRegion r = f.stored()[0].region;
        QCOMPARE(r.category, 2);
        QCOMPARE(r.action, std::string("open"));
        QCOMPARE(f.view->undoStack()->count(), 2); // draw + one merged attribute step
        f.view->undoStack()->undo();
        QCOMPARE(f.stored()[0].region.category, 1);
        QVERIFY(f.stored()[0].region.action.empty());
    }

    void handRegionAndLayers()
    {
        Fixture f(project());
        f.tool(Tool::Hand);
        for (const core::Vec2 v :
             std::vector<core::Vec2>{{100, 900}, {300, 900}, {300, 1070}, {100, 1070}})
            f.click(v.x, v.y);
        QTest::keyClick(&f.canvas(), Qt::Key_Return);
        const auto regions = f.stored();
        QCOMPARE(regions.size(), std::size_t(1));
        QCOMPARE(regions[0].region.shape, core::RoiShape::Hand);
        QCOMPARE(regions[0].region.category, core::kRoiNoCategory);
        db::RoiRepository repo(f.project->connection());
        const cv::Mat gt = core::gtLayer(repo.composedRaster(*repo.frame(f.frameId)), {"1234", 0});
        QCOMPARE(int(gt.at<std::uint8_t>(1000, 200)), int(core::kGtHand));
        QVERIFY(ui::RegionList::describe(0, regions[0].region).contains(QStringLiteral("hand")));
    }

    void importedMasksAreShownUnderTheRegions()
    {
        Fixture f(project());
        QVERIFY(!f.canvas().hasImportedMasks());
        cv::Mat flags(1080, 1920, CV_8UC1, cv::Scalar(0));
        flags(cv::Rect(100, 100, 200, 100)).setTo(core::roiCategoryBit(2));
        flags(cv::Rect(1000, 500, 50, 50)).setTo(core::kRoiHandBit);
        db::RoiRepository repo(f.project->connection());
        db::writeTransaction(f.project->connection(), [&] { repo.setRaster(f.frameId, flags); });
        QVERIFY(f.view->openFrame(f.frameId));
        QVERIFY(f.canvas().hasImportedMasks());

        const QImage overlay = ui::importedRasterOverlay(flags);
        QCOMPARE(overlay.size(), QSize(1920, 1080));
        const auto rgb = [](std::uint32_t c) {
            return qRgb(int(c >> 16), int(c >> 8 & 0xff), int(c & 0xff));
        };
        QCOMPARE(overlay.pixel(150, 150), rgb(core::roiCategoryColor(2)));
        QCOMPARE(overlay.pixel(1020, 520), rgb(core::roiCategoryColor(0, true)));
        QCOMPARE(qAlpha(overlay.pixel(10, 10)), 0);
    }
};

QTEST_MAIN(TestRoiView)
#include "tst_roiview.moc"
