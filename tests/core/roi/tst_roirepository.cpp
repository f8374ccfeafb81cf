// SPDX-License-Identifier: GPL-3.0-or-later
// RoiRepository: frames, regions stored exactly (ids and uids survive undo), raster layers,
// and the composition of imported masks with drawn regions.
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/imaging/pngreader.h"
#include "core/roi/greypng.h"
#include "db/connection.h"
#include "db/project.h"
#include "db/roirepository.h"

#include "testsupport.h"

#include <opencv2/core.hpp>

using namespace hp;
using core::RoiRegion;
using core::RoiShape;
namespace fs = std::filesystem;

class TestRoiRepository : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    int m_projects = 0;

    db::Project newProject()
    {
        return db::Project::create(
            test::path(m_dir, ("p" + std::to_string(m_projects++) + ".handprobe").c_str()));
    }

private Q_SLOTS:
    void storesRegionsExactly()
    {
        db::Project p = newProject();
        db::RoiRepository repo(p.connection());
        db::RoiFrameRecord f{0, "P01_11_frame_0000000010", "P01_11", 10, 64, 48, "", "test"};
        repo.ensureFrame(f);
        db::RoiFrameRecord again = f;
        again.id = 0;
        QCOMPARE(repo.ensureFrame(again), f.id);
        QVERIFY(*repo.frameByName(f.name) == f);

        db::RoiRegionRecord r{
            0,
            f.id,
            "",
            {RoiShape::Polyline, 2, "turn", 25, false, {{0.1, 1.0 / 3}, {40.000000000001, 7e-12}}}};
        repo.insertRegion(r);
        QCOMPARE(r.uid.size(), std::size_t(32));
        QVERIFY(*repo.region(r.id) == r); // doubles read back bit for bit
        QVERIFY(*repo.regionByUid(r.uid) == r);
        const std::string first = repo.regionContent(r.id);
        r.region.points.push_back({5, 5});
        repo.updateRegion(r);
        QVERIFY(*repo.region(r.id) == r);
        QCOMPARE(p.connection().queryInt(
                     "SELECT count(*) FROM annotation_history WHERE content = '" + first + "'"),
                 std::int64_t(1));
        const db::RoiRegionRecord kept = r;
        repo.deleteRegion(r.id);
        QVERIFY(repo.regions(f.id).empty());
        db::RoiRegionRecord back = kept;
        repo.insertRegion(back);
        QVERIFY(back == kept);

        db::RoiRegionRecord bad{0, f.id, "", {RoiShape::Hand, 1, "", 25, false, {{0, 0}}}};
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, repo.insertRegion(bad));
        QCOMPARE(repo.annotationCounts().at(f.id), (std::pair<int, int>(1, 0)));
    }

    /// Imported masks plus drawn regions give one raster; setRaster stores all ten layers.
    void composesRasterAndRegions()
    {
        db::Project p = newProject();
        db::RoiRepository repo(p.connection());
        db::RoiFrameRecord f{0, "P01_11_frame_0000000011", "P01_11", 11, 32, 16, "", ""};
        repo.ensureFrame(f);
        QVERIFY(repo.importedRaster(f.id).empty());
        cv::Mat all(16, 32, CV_8UC1, cv::Scalar(0));
        all(cv::Rect(0, 0, 4, 4)) = 255;
        all(cv::Rect(20, 0, 4, 4)) = 128;
        cv::Mat cat1 = all.clone();
        cat1.setTo(0, all == 128);
        cat1.setTo(128, all == 128);
        repo.addRasterLayer(f.id, {"1234", 0}, core::encodeGreyPng(all));
        repo.addRasterLayer(f.id, {"1", 0}, core::encodeGreyPng(cat1));
        repo.addRasterLayer(f.id, {"1", 0}, "ignored: the layer exists");
        QCOMPARE(repo.rasterLayerCount(f.id), 2);
        db::RoiRegionRecord r{
            0,
            f.id,
            "",
            {RoiShape::Polygon, 3, "", 25, false, {{10, 10}, {14, 10}, {14, 14}, {10, 14}}}};
        repo.insertRegion(r);
        const cv::Mat raster = repo.composedRaster(f);
        const cv::Mat layer1 = core::gtLayer(raster, {"1", 0});
        QCOMPARE(int(layer1.at<std::uint8_t>(1, 1)), 255);
        QCOMPARE(int(layer1.at<std::uint8_t>(1, 21)), 128);
        QCOMPARE(int(layer1.at<std::uint8_t>(12, 12)), 64); // the new region, category 3
        QCOMPARE(int(core::gtLayer(raster, {"3", 0}).at<std::uint8_t>(12, 12)), 255);

        repo.setRaster(f.id, raster);
        QCOMPARE(repo.rasterLayerCount(f.id), 10);
        // Band bits under positives are not part of any mask, so compare what the masks say.
        const cv::Mat stored = repo.importedRaster(f.id);
        for (const core::GtLayerId& id : core::gtLayerIds())
            QCOMPARE(cv::countNonZero(core::gtLayer(stored, id) != core::gtLayer(raster, id)), 0);

        db::RoiFrameRecord wrong = f;
        wrong.width = 33;
        QVERIFY_THROWS_EXCEPTION(core::Error, repo.composedRaster(wrong));
    }

    /// A real frame's ten masks, stored as the importer stores them, compose back to the same
    /// pixels.
    void realFrameComposesExactly()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data/GT0_cat1/P01_11_frame_0000003280.png");
        const fs::path root = test::sharedDataDir() / "epic-roi" / "roi-data";
        db::Project p = newProject();
        db::RoiRepository repo(p.connection());
        db::RoiFrameRecord f{0, "P01_11_frame_0000003280", "P01_11", 3280, 1920, 1080, "", "test"};
        repo.ensureFrame(f);
        for (const core::GtLayerId& id : core::gtLayerIds())
            repo.addRasterLayer(f.id, id,
                                core::readFile(root / id.folder() / "P01_11_frame_0000003280.png"));
        const cv::Mat raster = repo.composedRaster(f);
        for (const core::GtLayerId& id : core::gtLayerIds())
            QCOMPARE(
                cv::countNonZero(core::gtLayer(raster, id) !=
                                 core::readPng(root / id.folder() / "P01_11_frame_0000003280.png")),
                0);
    }
};

QTEST_GUILESS_MAIN(TestRoiRepository)
#include "tst_roirepository.moc"
