// SPDX-License-Identifier: GPL-3.0-or-later
// Rasterisation of EPIC-ROI regions against a brute-force per-pixel oracle, the GT layer
// rules, the PNG writer, and the released masks rebuilt pixel for pixel.
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/imaging/pngreader.h"
#include "core/roi/greypng.h"
#include "core/roi/roiediting.h"
#include "core/roi/roiraster.h"

#include "testsupport.h"

#include <opencv2/core.hpp>

#include <QRandomGenerator>

#include <cmath>

using namespace hp;
using core::RoiRegion;
using core::RoiShape;
using core::Vec2;
namespace fs = std::filesystem;

namespace {

/// Even-odd point-in-polygon at a pixel centre (the oracle: a different algorithm).
bool oracleInside(const std::vector<Vec2>& poly, double x, double y)
{
    int crossings = 0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
        Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
        if (a.y > b.y)
            std::swap(a, b);
        if (y >= a.y && y < b.y && a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y) <= x)
            ++crossings;
    }
    return crossings % 2 == 1;
}

double oracleLineDistance(const std::vector<Vec2>& pts, bool closed, double x, double y)
{
    double best = INFINITY;
    if (pts.size() == 1)
        return std::hypot(x - pts[0].x, y - pts[0].y);
    const std::size_t n = closed ? pts.size() : pts.size() - 1;
    for (std::size_t k = 0; k < n; ++k)
        best = std::min(best, core::distanceToSegment({x, y}, pts[k], pts[(k + 1) % pts.size()]));
    return best;
}

cv::Mat maskOf(const cv::Mat& raster, std::uint8_t bit)
{
    cv::Mat out(raster.size(), CV_8UC1);
    for (int y = 0; y < raster.rows; ++y)
        for (int x = 0; x < raster.cols; ++x)
            out.at<std::uint8_t>(y, x) = (raster.at<std::uint8_t>(y, x) & bit) ? 1 : 0;
    return out;
}

int differences(const cv::Mat& a, const cv::Mat& b)
{
    return cv::countNonZero(a != b);
}

RoiRegion region(RoiShape shape, int category, std::vector<Vec2> points, double width = 25)
{
    RoiRegion r;
    r.shape = shape;
    r.category = category;
    r.points = std::move(points);
    r.width = width;
    return r;
}

std::vector<Vec2> randomPolygon(QRandomGenerator& rng, int n, cv::Size size)
{
    std::vector<Vec2> pts;
    for (int k = 0; k < n; ++k)
        pts.push_back({rng.bounded(double(size.width + 20)) - 10,
                       rng.bounded(double(size.height + 20)) - 10});
    return pts;
}

} // namespace

class TestRoiRaster : public QObject {
    Q_OBJECT
private Q_SLOTS:
    /// Filled outlines cover exactly the pixels whose centre is inside (even-odd), random
    /// (also self-intersecting, partly outside) polygons included.
    void polygonFillMatchesOracle_data()
    {
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("vertices");
        QTest::newRow("triangle") << 1 << 3;
        QTest::newRow("pentagon") << 2 << 5;
        QTest::newRow("12 vertices, self-intersecting") << 3 << 12;
        QTest::newRow("40 vertices") << 4 << 40;
    }
    void polygonFillMatchesOracle()
    {
        QFETCH(int, seed);
        QFETCH(int, vertices);
        QRandomGenerator rng{quint32(seed)};
        const cv::Size size(97, 61);
        for (int trial = 0; trial < 20; ++trial) {
            const auto poly = randomPolygon(rng, vertices, size);
            cv::Mat raster = core::emptyRoiRaster(size);
            core::paintRoiRegion(raster, region(RoiShape::Polygon, 2, poly));
            cv::Mat expected(size, CV_8UC1);
            for (int y = 0; y < size.height; ++y)
                for (int x = 0; x < size.width; ++x)
                    expected.at<std::uint8_t>(y, x) = oracleInside(poly, x + 0.5, y + 0.5);
            QCOMPARE(differences(maskOf(raster, core::roiCategoryBit(2)), expected), 0);
        }
    }

    /// Strokes cover the pixels within width/2 of the line; the band lies within
    /// width/2 + 20 px (polyline) or 20 px of the outline (polygon).
    void strokesAndBandMatchOracle_data()
    {
        QTest::addColumn<int>("shape");
        QTest::addColumn<double>("width");
        QTest::newRow("polyline 25 px") << int(RoiShape::Polyline) << 25.0;
        QTest::newRow("brush 7.5 px") << int(RoiShape::Brush) << 7.5;
        QTest::newRow("polygon outline band") << int(RoiShape::Polygon) << 25.0;
    }
    void strokesAndBandMatchOracle()
    {
        QFETCH(int, shape);
        QFETCH(double, width);
        QRandomGenerator rng(77);
        const cv::Size size(160, 90);
        for (int trial = 0; trial < 10; ++trial) {
            const auto pts = randomPolygon(rng, 3 + trial % 4, size);
            const RoiRegion r = region(RoiShape(shape), 1, pts, width);
            cv::Mat raster = core::emptyRoiRaster(size);
            core::paintRoiRegion(raster, r);
            const bool closed = RoiShape(shape) == RoiShape::Polygon;
            const double radius = closed ? 0 : width / 2;
            cv::Mat stroke(size, CV_8UC1), band(size, CV_8UC1);
            int borderline = 0;
            for (int y = 0; y < size.height; ++y)
                for (int x = 0; x < size.width; ++x) {
                    const double d = oracleLineDistance(pts, closed, x + 0.5, y + 0.5);
                    stroke.at<std::uint8_t>(y, x) = d <= radius;
                    band.at<std::uint8_t>(y, x) = d <= radius + core::kRoiSlackBand;
                    // Exactly-on-the-boundary centres may go either way in floating point.
                    borderline += std::abs(d - radius) < 1e-9 ||
                                  std::abs(d - radius - core::kRoiSlackBand) < 1e-9;
                }
            QVERIFY(differences(maskOf(raster, core::kRoiBandBit), band) <= borderline);
            if (!closed)
                QVERIFY(differences(maskOf(raster, core::roiCategoryBit(1)), stroke) <= borderline);
        }
    }

    void singleClickIsADisc()
    {
        cv::Mat raster = core::emptyRoiRaster({40, 40});
        core::paintRoiRegion(raster, region(RoiShape::Brush, 3, {{20, 20}}, 10));
        const cv::Mat m = maskOf(raster, core::roiCategoryBit(3));
        QCOMPARE(int(m.at<std::uint8_t>(19, 19)), 1);
        QCOMPARE(int(m.at<std::uint8_t>(19, 25)), 0); // centre 25.5 is 5.5 px away
        QCOMPARE(int(m.at<std::uint8_t>(19, 24)), 1); // 4.5 px
        QCOMPARE(cv::countNonZero(m), 80);            // pixel centres within 5 px of (20, 20)
    }

    /// The layer rules: 255 own category, 64 other category or uncertain, 128 hand, band 64
    /// only in GT20 and only over 0; erasers clear their category; regions overlap.
    void layersFollowTheDatasetRules()
    {
        const cv::Size size(200, 100);
        std::vector<RoiRegion> regions = {
            region(RoiShape::Polygon, 1, {{10, 10}, {60, 10}, {60, 60}, {10, 60}}),
            region(RoiShape::Polyline, 4, {{40, 30}, {120, 30}}, 10),
            region(RoiShape::Hand, 0, {{150, 10}, {190, 10}, {190, 90}, {150, 90}}),
            region(RoiShape::Polygon, 0, {{100, 70}, {120, 70}, {120, 90}, {100, 90}}),
        };
        RoiRegion eraser = region(RoiShape::Brush, 1, {{12, 58}}, 6);
        eraser.erase = true;
        regions.push_back(eraser);
        cv::Mat raster = core::emptyRoiRaster(size);
        core::paintRoiRegions(raster, regions);
        const auto at = [&](const char* cat, int slack, int x, int y) {
            return int(core::gtLayer(raster, {cat, slack}).at<std::uint8_t>(y, x));
        };
        QCOMPARE(at("1", 0, 20, 20), 255);
        QCOMPARE(at("4", 0, 20, 20), 64); // annotated, another category
        QCOMPARE(at("1234", 0, 20, 20), 255);
        QCOMPARE(at("1", 0, 50, 30), 255); // overlap: positive in both
        QCOMPARE(at("4", 0, 50, 30), 255);
        QCOMPARE(at("1", 0, 100, 30), 64);
        QCOMPARE(at("1234", 0, 170, 50), 128);  // hand
        QCOMPARE(at("1234", 20, 170, 50), 128); // the band never covers hands
        QCOMPARE(at("1234", 0, 110, 80), 64);   // uncertain
        QCOMPARE(at("1", 0, 12, 58), 0);        // erased
        QCOMPARE(at("1", 0, 70, 12), 0);        // outside, near the polygon
        QCOMPARE(at("1", 20, 70, 12), 64);      // inside the 20 px band
        QCOMPARE(at("1234", 20, 140, 45), 0);   // over 25 px from the strip, 30 from the rest
        QCOMPARE(at("1", 20, 12, 58), 64);      // erased pixels keep the band
        // The invariants of the released masks hold for every category.
        const cv::Mat all0 = core::gtLayer(raster, {"1234", 0});
        for (const char* c : {"1", "2", "3", "4"}) {
            const cv::Mat m = core::gtLayer(raster, {c, 0});
            QCOMPARE(cv::countNonZero((m == 0) != (all0 == 0)), 0);
            QCOMPARE(cv::countNonZero((m == 128) != (all0 == 128)), 0);
            const cv::Mat m20 = core::gtLayer(raster, {c, 20});
            QCOMPARE(cv::countNonZero((m20 != m) & (m != 0)), 0);
        }
    }

    void rejectsBadRegions_data()
    {
        QTest::addColumn<int>("variant");
        QTest::addColumn<QString>("reason");
        QTest::newRow("two-point polygon") << 0 << "needs at least 3 points";
        QTest::newRow("NaN vertex") << 1 << "not a finite pixel coordinate";
        QTest::newRow("zero width") << 2 << "width 0 is not in";
        QTest::newRow("hand with category") << 3 << "hand region has no EPIC-ROI category";
        QTest::newRow("polygon eraser") << 4 << "only brush strokes can erase";
        QTest::newRow("unknown action") << 5 << "unknown action 'stir'";
        QTest::newRow("category 5") << 6 << "category 5 is not 0..4";
    }
    void rejectsBadRegions()
    {
        QFETCH(int, variant);
        QFETCH(QString, reason);
        RoiRegion r = region(RoiShape::Polygon, 1, {{1, 1}, {5, 1}, {5, 5}});
        switch (variant) {
        case 0:
            r.points.pop_back();
            break;
        case 1:
            r.points[1].x = NAN;
            break;
        case 2:
            r.shape = RoiShape::Polyline;
            r.width = 0;
            break;
        case 3:
            r.shape = RoiShape::Hand;
            break;
        case 4:
            r.erase = true;
            break;
        case 5:
            r.action = "stir";
            break;
        case 6:
            r.category = 5;
            break;
        }
        cv::Mat raster = core::emptyRoiRaster({8, 8});
        try {
            core::paintRoiRegion(raster, r);
            QFAIL("accepted a bad region");
        } catch (const core::InvalidArgument& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
        }
    }

    /// The PNG writer's files decode to the same pixels, are colour type 0, and Pillow reads
    /// them as mode "L" with the same values (when /usr/bin/python3 has PIL).
    void greyPngRoundTrips()
    {
        QRandomGenerator rng(5);
        cv::Mat image(37, 53, CV_8UC1);
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x)
                image.at<std::uint8_t>(y, x) =
                    std::uint8_t(y < 20 ? (x / 7) * 64 % 256 : rng.bounded(256));
        const std::string png = core::encodeGreyPng(image);
        QCOMPARE(int(std::uint8_t(png[25])), 0); // IHDR colour type
        QCOMPARE(int(std::uint8_t(png[24])), 8); // bit depth
        const cv::Mat back = core::decodePng(std::as_bytes(std::span(png)), "mem.png");
        QCOMPARE(differences(back, image), 0);

        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3")))
            QSKIP("no /usr/bin/python3 for the Pillow check");
        QTemporaryDir dir;
        const fs::path file = test::path(dir, "m.png");
        core::writeFileAtomic(file, png);
        QProcess py;
        py.start(QStringLiteral("/usr/bin/python3"),
                 {QStringLiteral("-c"),
                  QStringLiteral("import sys\ntry:\n from PIL import Image\nexcept ImportError:\n "
                                 "print('nopil'); sys.exit(0)\nim=Image.open(sys.argv[1]); "
                                 "print(im.mode, sum(im.getdata()))"),
                  QString::fromStdString(file.string())});
        QVERIFY(py.waitForFinished(30000));
        const QString out = QString::fromUtf8(py.readAllStandardOutput()).trimmed();
        if (out == QLatin1String("nopil"))
            QSKIP("python3-pil is not installed");
        QCOMPARE(out, QStringLiteral("L %1").arg(qlonglong(cv::sum(image)[0])));
    }

    /// Every released mask (103 frames x 10 layers) is rebuilt pixel for pixel from the raster
    /// the importer derives, so importing and exporting the shipped data changes nothing.
    void releasedMasksRebuildExactly()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data/GT0_cat1234");
        const fs::path root = test::sharedDataDir() / "epic-roi" / "roi-data";
        int frames = 0;
        cv::Mat scratch;
        for (const auto& entry : fs::directory_iterator(root / "GT0_cat1234")) {
            std::map<core::GtLayerId, cv::Mat> layers;
            for (const core::GtLayerId& id : core::gtLayerIds())
                layers[id] = core::readPng(root / id.folder() / entry.path().filename());
            const cv::Mat raster = core::roiRasterFromGtLayers(layers, entry.path());
            for (const auto& [id, mask] : layers)
                QVERIFY2(differences(core::gtLayer(raster, id), mask) == 0,
                         qPrintable(QStringLiteral("%1/%2").arg(
                             QString::fromStdString(id.folder()),
                             QString::fromStdString(entry.path().filename().string()))));
            if (frames++ < 3) {
                const std::string png = core::encodeGreyPng(layers.begin()->second);
                core::decodePng(std::as_bytes(std::span(png)), "re.png", scratch);
                QCOMPARE(differences(scratch, layers.begin()->second), 0);
            }
        }
        QCOMPARE(frames, 103);
    }

    void refusesInconsistentLayers()
    {
        std::map<core::GtLayerId, cv::Mat> layers;
        layers[{"1", 0}] = cv::Mat::zeros(4, 4, CV_8UC1);
        try {
            core::roiRasterFromGtLayers(layers, "f.png");
            QFAIL("accepted layers without GT0_cat1234");
        } catch (const core::FileError& e) {
            QVERIFY(QString::fromUtf8(e.what()).contains("no GT0_cat1234"));
        }
        layers[{"1234", 0}] = cv::Mat::zeros(4, 5, CV_8UC1);
        try {
            core::roiRasterFromGtLayers(layers, "f.png");
            QFAIL("accepted layers of different sizes");
        } catch (const core::FileError& e) {
            QVERIFY(QString::fromUtf8(e.what()).contains("GT0_cat1 is not an 8-bit mask of 5x4"));
        }
        layers[{"1", 0}] = cv::Mat(4, 5, CV_8UC1, cv::Scalar(7));
        try {
            core::roiRasterFromGtLayers(layers, "f.png");
            QFAIL("accepted value 7");
        } catch (const core::FileError& e) {
            QVERIFY(QString::fromUtf8(e.what()).contains("has value 7"));
        }
    }
};

QTEST_GUILESS_MAIN(TestRoiRaster)
#include "tst_roiraster.moc"
