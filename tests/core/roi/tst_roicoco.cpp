// SPDX-License-Identifier: GPL-3.0-or-later
// COCO JSON of EPIC-ROI regions: lossless round trip of every shape and of raster layers,
// reading other tools' files (plain polygons, compressed RLE), and clear errors.
#include "core/base/error.h"
#include "core/roi/roicoco.h"
#include "core/roi/roiraster.h"

#include "testsupport.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

using namespace hp;
using core::CocoDocument;
using core::RoiRegion;
using core::RoiShape;

namespace {

CocoDocument sampleDocument()
{
    CocoDocument doc;
    doc.images = {{1, "P01_11_frame_0000003280.png", 64, 48, "test"},
                  {7, "P03_24_frame_0000030403.png", 32, 16, ""}};
    RoiRegion poly{RoiShape::Polygon, 3, "open", 25, false, {{1.25, 2.5}, {40.125, 3}, {20, 30}}};
    RoiRegion line{RoiShape::Polyline, 2, "take", 25, false, {{0.1, 0.2}, {30.3, 10.7}, {50, 40}}};
    RoiRegion brush{RoiShape::Brush, 4, "", 6.5, false, {{5, 5}}};
    RoiRegion eraser{RoiShape::Brush, 4, "", 3, true, {{5, 5}, {6, 7}}};
    RoiRegion hand{RoiShape::Hand, 0, "", 25, false, {{50, 30}, {63, 30}, {63, 47}}};
    RoiRegion uncertain{RoiShape::Polygon, 0, "", 25, false, {{1, 1}, {3, 1}, {3, 3}}};
    doc.regions = {{1, "a1", poly},   {1, "a2", line}, {1, "a3", brush},
                   {1, "a4", eraser}, {1, "", hand},   {7, "a6", uncertain}};
    cv::Mat raster = core::emptyRoiRaster({32, 16});
    raster(cv::Rect(2, 3, 5, 4)) = core::roiCategoryBit(1) | core::roiCategoryBit(2);
    raster(cv::Rect(20, 0, 3, 16)) = core::kRoiHandBit;
    raster(cv::Rect(10, 10, 4, 2)) = core::kRoiBandBit;
    doc.rasters = {{7, raster}};
    return doc;
}

QJsonObject parse(const std::string& text)
{
    return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

} // namespace

class TestRoiCoco : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void roundTripIsLossless()
    {
        const CocoDocument doc = sampleDocument();
        const std::string text = core::writeCoco(doc);
        const CocoDocument back = core::readCoco(text, "regions.json");
        QCOMPARE(back.images.size(), doc.images.size());
        for (std::size_t k = 0; k < doc.images.size(); ++k) {
            QCOMPARE(back.images[k].fileName, doc.images[k].fileName);
            QCOMPARE(back.images[k].width, doc.images[k].width);
            QCOMPARE(back.images[k].split, doc.images[k].split);
        }
        QCOMPARE(back.regions.size(), doc.regions.size());
        for (std::size_t k = 0; k < doc.regions.size(); ++k) {
            QCOMPARE(back.regions[k].imageId, doc.regions[k].imageId);
            QCOMPARE(back.regions[k].uid, doc.regions[k].uid);
            QVERIFY2(back.regions[k].region == doc.regions[k].region,
                     qPrintable(QString::number(k)));
        }
        QCOMPARE(back.rasters.size(), std::size_t(1));
        QCOMPARE(cv::countNonZero(back.rasters[0].raster != doc.rasters[0].raster), 0);
        // Writing what was read gives the same bytes.
        QCOMPARE(core::writeCoco(back), text);
    }

    /// The streamed text is exactly what nlohmann::json's dump(1) writes for the whole
    /// document, with and without annotations and images, and it arrives in pieces no larger
    /// than one image's annotations.
    void streamedTextIsTheWholeDocumentsDump_data()
    {
        QTest::addColumn<bool>("withRegions");
        QTest::addColumn<bool>("withImages");
        QTest::newRow("sample document") << true << true;
        QTest::newRow("images without annotations") << false << true;
        QTest::newRow("empty document") << false << false;
    }
    void streamedTextIsTheWholeDocumentsDump()
    {
        QFETCH(bool, withRegions);
        QFETCH(bool, withImages);
        CocoDocument doc = sampleDocument();
        if (!withRegions) {
            doc.regions.clear();
            doc.rasters.clear();
        }
        if (!withImages)
            doc.images.clear();
        std::string text;
        std::size_t pieces = 0, largest = 0;
        core::CocoWriter writer([&](std::string_view piece) {
            text += piece;
            ++pieces;
            largest = std::max(largest, piece.size());
        });
        for (const core::CocoRegion& r : doc.regions)
            writer.addRegion(doc.images[r.imageId == 1 ? 0 : 1], r);
        for (const core::CocoRaster& r : doc.rasters)
            writer.addRaster(doc.images[1], r.raster);
        writer.finish(doc.images);
        QCOMPARE(text, core::writeCoco(doc));
        QCOMPARE(text, nlohmann::json::parse(text).dump(1) + "\n");
        if (withRegions) {
            QVERIFY(pieces > doc.regions.size());
            QVERIFY2(largest < text.size() / 2,
                     qPrintable(QString("%1 of %2 bytes").arg(largest).arg(text.size())));
        }
    }

    /// An annotation of an image that finish() does not list is refused.
    void streamedAnnotationOfAnUnlistedImageIsRefused()
    {
        const CocoDocument doc = sampleDocument();
        core::CocoWriter writer([](std::string_view) {});
        writer.addRegion(doc.images[1], doc.regions.back());
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 writer.finish(std::span(doc.images).first(1)));
    }

    /// Standard COCO consumers see polygons, bboxes, areas and EPIC-ROI category names.
    void writesStandardCoco()
    {
        const QJsonObject j = parse(core::writeCoco(sampleDocument()));
        const QJsonArray categories = j["categories"].toArray();
        QCOMPARE(categories.size(), 7);
        QCOMPARE(categories[0].toObject()["name"].toString(), QStringLiteral("COCO Objects"));
        QCOMPARE(categories[3].toObject()["name"].toString(), QStringLiteral("Non-COCO Parts"));
        const QJsonArray a = j["annotations"].toArray();
        const QJsonObject poly = a[0].toObject();
        QCOMPARE(poly["category_id"].toInt(), 3);
        QCOMPARE(poly["segmentation"].toArray()[0].toArray().size(), 6);
        QCOMPARE(poly["iscrowd"].toInt(), 0);
        QVERIFY(poly["attributes"].toObject()["coco"].toBool());
        QVERIFY(poly["attributes"].toObject()["part"].toBool());
        QCOMPARE(poly["attributes"].toObject()["action"].toString(), QStringLiteral("open"));
        // A three-point polyline: two segment rectangles and three vertex discs.
        QCOMPARE(a[1].toObject()["segmentation"].toArray().size(), 5);
        QCOMPARE(a[3].toObject()["segmentation"].toArray().size(), 0); // eraser: no pixels
        QCOMPARE(a[4].toObject()["category_id"].toInt(), core::kCocoHandCategory);
        QCOMPARE(a[5].toObject()["category_id"].toInt(), core::kCocoUncertainCategory);
        // Raster bit-planes: categories 1 and 2, hand and band.
        int crowd = 0;
        for (const auto& v : a)
            crowd += v.toObject()["iscrowd"].toInt();
        QCOMPARE(crowd, 4);
        const QJsonObject rle = a[6].toObject();
        QCOMPARE(rle["area"].toInt(), 20);
        QCOMPARE(rle["bbox"].toArray()[0].toDouble(), 2.0);
        QCOMPARE(rle["bbox"].toArray()[3].toDouble(), 4.0);
    }

    /// Files from other tools: plain polygons by category name, a pycocotools compressed RLE.
    void readsOtherTools()
    {
        const std::string text = R"({
            "images": [{"id": 3, "file_name": "a.png", "width": 4, "height": 3}],
            "categories": [{"id": 10, "name": "hand"}, {"id": 11, "name": "Non-COCO Objects"}],
            "annotations": [
              {"id": 1, "image_id": 3, "category_id": 11,
               "segmentation": [[0, 0, 4, 0, 4, 3], [1, 1, 2, 1, 2, 2]]},
              {"id": 2, "image_id": 3, "category_id": 10,
               "segmentation": [[0, 0, 1, 0, 1, 1]]},
              {"id": 3, "image_id": 3, "category_id": 11, "iscrowd": 1,
               "segmentation": {"size": [3, 4], "counts": "11:"}}]})";
        const CocoDocument doc = core::readCoco(text, "other.json");
        QCOMPARE(doc.regions.size(), std::size_t(3));
        QCOMPARE(doc.regions[0].region.category, 2);
        QCOMPARE(doc.regions[1].region.shape, RoiShape::Polygon);
        QCOMPARE(doc.regions[2].region.shape, RoiShape::Hand);
        QCOMPARE(doc.regions[2].region.category, 0);
        QCOMPARE(doc.rasters.size(), std::size_t(1));
        // "11:" is pycocotools' string form of the runs [1, 1, 10].
        const cv::Mat bits = doc.rasters[0].raster;
        QCOMPARE(cv::countNonZero(bits), 1);
        QCOMPARE(int(bits.at<std::uint8_t>(1, 0)), int(core::roiCategoryBit(2)));
    }

    void rejectsBadFiles_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("reason");
        const QString image =
            R"("images": [{"id": 1, "file_name": "a.png", "width": 4, "height": 3}])";
        QTest::newRow("not JSON") << "{oops"
                                  << "bad.json: not valid JSON";
        QTest::newRow("no images") << R"({"annotations": []})"
                                   << "bad.json: no \"images\"";
        QTest::newRow("huge image")
            << R"({"images": [{"id": 1, "file_name": "a", "width": 99999, "height": 3}],
                  "annotations": []})"
            << "images[0]: size 99999x3 is not within 1..16384";
        QTest::newRow("unknown image")
            << "{" + image + R"(, "annotations": [{"image_id": 2, "category_id": 1,
                  "segmentation": []}]})"
            << "annotations[0]: image_id 2 is not in images";
        QTest::newRow("unknown category")
            << "{" + image + R"(, "annotations": [{"image_id": 1, "category_id": 9,
                  "segmentation": []}]})"
            << "annotations[0]: category_id 9 is not an EPIC-ROI category";
        QTest::newRow("odd polygon")
            << "{" + image + R"(, "annotations": [{"image_id": 1, "category_id": 1,
                  "segmentation": [[1, 2, 3]]}]})"
            << "annotations[0]: a polygon has an odd number of coordinates";
        QTest::newRow("RLE sum") << "{" + image +
                                        R"(, "annotations": [{"image_id": 1, "category_id": 1,
                  "segmentation": {"size": [3, 4], "counts": [5, 5]}}]})"
                                 << "annotations[0]: RLE counts sum to 10, the image has 12 pixels";
        QTest::newRow("RLE size") << "{" + image +
                                         R"(, "annotations": [{"image_id": 1, "category_id": 1,
                  "segmentation": {"size": [4, 4], "counts": [16]}}]})"
                                  << "RLE size is not [3, 4]";
        QTest::newRow("bad uid type")
            << "{" + image + R"(, "annotations": [{"image_id": 1, "category_id": 1,
                  "segmentation": [], "attributes": {"shape": "polygon", "uid": 5,
                  "points": [[0,0],[1,0],[1,1]]}}]})"
            << "annotations[0]: [json.exception.type_error";
        QTest::newRow("two-point hand")
            << "{" + image + R"(, "annotations": [{"image_id": 1, "category_id": 5,
                  "segmentation": [[0, 0, 1, 1]]}]})"
            << "annotations[0]: a hand needs at least 3 points";
        QTest::newRow("unknown category name")
            << "{" + image + R"(, "categories": [{"id": 1, "name": "spoon"}],
                  "annotations": []})"
            << "categories[0]: category '\"spoon\"' is not an EPIC-ROI category";
    }
    void rejectsBadFiles()
    {
        QFETCH(QString, text);
        QFETCH(QString, reason);
        try {
            core::readCoco(text.toStdString(), "bad.json");
            QFAIL("accepted a bad file");
        } catch (const core::FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
            QVERIFY(QString::fromUtf8(e.what()).startsWith("bad.json: "));
        }
    }
};

QTEST_GUILESS_MAIN(TestRoiCoco)
#include "tst_roicoco.moc"
