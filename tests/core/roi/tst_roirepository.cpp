// SPDX-License-Identifier: GPL-3.0-or-later
// RoiRepository: frames, regions stored exactly (ids and uids survive undo), raster layers,
// the composition of imported masks with drawn regions, and the stored hands of a frame
// (db::storedHandMask).
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/imaging/pngreader.h"
#include "core/io/hoa.h"
#include "core/roi/greypng.h"
#include "core/roi/roiraster.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/handmask.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "db/videorepository.h"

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

    void frameNamesRoundTrip()
    {
        QCOMPARE(core::roiFrameName("P01_11", 3279), std::string("P01_11_frame_0000003280"));
        const std::optional<core::RoiFrameName> back =
            core::parseRoiFrameName(core::roiFrameName("P30_101", 0) + ".png");
        QVERIFY(back);
        QCOMPARE(back->video, std::string("P30_101"));
        QCOMPARE(back->frame, std::int64_t(1)); // EPIC counts from 1
    }

    /// The hand filter's mask: an annotated frame's hand layer wins over its detections;
    /// otherwise the confident hand boxes, filled; nothing known gives an empty Mat.
    void storedHandMaskPrefersTheAnnotation()
    {
        db::Project p = newProject();
        db::Connection& c = p.connection();
        core::FrameDetections frame;
        frame.videoId = "P01_11";
        core::HandDetection confident;
        confident.box = {0.25, 0.5, 0.5, 1.0}; // x 8..15, y 8..15 at 32x16
        confident.score = 0.9f;
        core::HandDetection unsure = confident;
        unsure.box = {0.75, 0, 1, 0.5};
        unsure.score = 0.05f; // at most TrackHandOptions::handThreshold (0.1): skipped
        frame.hands = {confident, unsure};
        db::writeTransaction(c, [&] {
            const std::int64_t video =
                db::VideoRepository(c).add({0, "P01_11", "P01", "v.mp4", "file", 30, 20, 32, 16});
            db::DetectionSource source;
            source.videoId = video;
            source.format = "epic-hoa";
            source.path = "synthetic";
            source.frameCount = 10;
            std::vector<db::DetectionFrameRow> rows;
            for (int f = 0; f < 10; ++f) {
                frame.frameNumber = f + 1;
                rows.push_back({f, 2, 0, core::encodeDetections(frame)});
            }
            db::DetectionRepository(c).addVideo(source, rows);
        });
        const cv::Size size(32, 16);
        const cv::Mat boxes = db::storedHandMask(c, "P01_11", 4, size);
        QCOMPARE(boxes.size(), size);
        QCOMPARE(boxes.type(), CV_8UC1);
        QCOMPARE(cv::countNonZero(boxes), 8 * 8);
        QCOMPARE(cv::countNonZero(boxes(cv::Rect(8, 8, 8, 8)) == core::kGtHand), 8 * 8);
        QVERIFY(db::storedHandMask(c, "P01_11", 12, size).empty()); // no detections stored
        QVERIFY(db::storedHandMask(c, "P02_01", 4, size).empty());  // no such video

        // Frame 4 (0-based) is EPIC frame 5: annotate a hand over the left 4 columns at 16x8.
        db::RoiRepository roi(c);
        db::RoiFrameRecord annotated{0, "P01_11_frame_0000000005", "P01_11", 5, 16, 8, "", ""};
        roi.ensureFrame(annotated);
        db::RoiRegionRecord hand;
        hand.frameId = annotated.id;
        hand.region.shape = RoiShape::Hand;
        hand.region.category = core::kRoiNoCategory;
        hand.region.points = {{0, 0}, {4, 0}, {4, 8}, {0, 8}};
        roi.insertRegion(hand);
        const cv::Mat outlined = db::storedHandMask(c, "P01_11", 4, size);
        QCOMPARE(outlined.size(), size); // scaled to the frame, nearest neighbour
        QCOMPARE(cv::countNonZero(outlined.colRange(0, 7) == core::kGtHand), 7 * 16);
        QCOMPARE(cv::countNonZero(outlined.colRange(10, 32)), 0); // the detection's box is not
        // An annotated frame without a hand region has no hands, whatever was detected.
        db::RoiFrameRecord plain{0, "P01_11_frame_0000000006", "P01_11", 6, 16, 8, "", ""};
        roi.ensureFrame(plain);
        QVERIFY(db::storedHandMask(c, "P01_11", 5, size).empty());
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
