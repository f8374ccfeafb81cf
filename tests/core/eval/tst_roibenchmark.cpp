// SPDX-License-Identifier: GPL-3.0-or-later
// EPIC-ROI evaluation: the reference's golden counts and synthetic-predictor APs on the real
// ground truth (../shared/data), equality with the Python/Pillow reference evaluator on
// synthetic full-resolution data (/usr/bin/python3), and the error paths.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/roibenchmark.h"

#include "testsupport.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

const fs::path kRoiData = "epic-roi";

void writePng(const fs::path& path, const cv::Mat& image)
{
    fs::create_directories(path.parent_path());
    QVERIFY2(cv::imwrite(path.string(), image), path.c_str());
}

/// The reference's synthetic predictor v(x, y) = (7x + 13y) mod 256 at 384x216.
cv::Mat syntheticPredictor()
{
    cv::Mat m(kRoiEvalHeight, kRoiEvalWidth, CV_8UC1);
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
            m.at<unsigned char>(y, x) = static_cast<unsigned char>((7 * x + 13 * y) % 256);
    return m;
}

/// A small EPIC-ROI-shaped data set: `frames` 1920x1080 masks per category and slack with all
/// four values, annotated_frames.json listing them as the val split, and a smooth prediction
/// plus a Mask R-CNN-like one per frame.
struct SyntheticRoi {
    QTemporaryDir dir;
    fs::path root() const { return dir.path().toStdString(); }
    fs::path gt() const { return root() / "roi-data"; }
    fs::path frames() const { return root() / "annotated_frames.json"; }
    fs::path pred() const { return root() / "pred"; }
    fs::path mrcnn() const { return root() / "mrcnn"; }
    std::vector<std::string> names;

    explicit SyntheticRoi(int count)
    {
        cv::RNG rng(11);
        for (int f = 0; f < count; ++f) {
            const std::string name = "P90_0" + std::to_string(f) + "_frame_0000000001";
            names.push_back(name);
            cv::Mat hands(1080, 1920, CV_8UC1, cv::Scalar(0));
            cv::rectangle(hands, cv::Rect(800 + 40 * f, 700, 500, 380), cv::Scalar(128),
                          cv::FILLED);
            std::vector<cv::Mat> positives;
            for (int c = 0; c < 4; ++c) {
                cv::Mat p(1080, 1920, CV_8UC1, cv::Scalar(0));
                for (int k = 0; k < 3; ++k)
                    cv::circle(p, cv::Point(rng.uniform(100, 1800), rng.uniform(100, 700)),
                               rng.uniform(20, 160), cv::Scalar(255), cv::FILLED);
                positives.push_back(p);
            }
            cv::Mat all = positives[0] | positives[1] | positives[2] | positives[3];
            cv::Mat band; // a rectangular dilation is separable, hence quick
            cv::dilate(all, band, cv::getStructuringElement(cv::MORPH_RECT, {41, 41}));
            for (int d : {0, 20})
                for (int c : {1234, 1, 2, 3, 4}) {
                    cv::Mat m(1080, 1920, CV_8UC1, cv::Scalar(0));
                    if (d == 20)
                        m.setTo(64, band);
                    m.setTo(c == 1234 ? 255 : 64, all);
                    if (c != 1234)
                        m.setTo(255, positives[std::size_t(c - 1)]);
                    m.setTo(128, hands == 128);
                    writePng(gt() / ("GT" + std::to_string(d) + "_cat" + std::to_string(c)) /
                                 (name + ".png"),
                             m);
                }
            // A blurred, noisy version of the truth: a plausible heatmap with every value.
            cv::Mat pred; // two box passes: a cheap blur with a soft edge
            cv::blur(all, pred, {61, 61});
            cv::blur(pred, pred, {61, 61});
            cv::Mat noise(1080, 1920, CV_8UC1);
            rng.fill(noise, cv::RNG::UNIFORM, 0, 90);
            cv::addWeighted(pred, 0.7, noise, 1.0, 0, pred);
            writePng(pred_() / ("final_" + name + ".png"), pred);
            cv::Mat m;
            cv::blur(positives[0] | positives[2], m, {17, 17});
            writePng(mrcnn() / ("final_" + name + ".png"), m);
        }
        nlohmann::json json = {{"val_images", nlohmann::json::array()},
                               {"test_images", nlohmann::json::array()}};
        for (const std::string& n : names)
            json["val_images"].push_back(n + ".png");
        std::ofstream(frames()) << json.dump();
    }
    fs::path pred_() const { return pred(); }

    RoiOptions options() const
    {
        RoiOptions o;
        o.gtRoot = gt();
        o.framesJson = frames();
        o.predictions = pred();
        o.split = "val";
        return o;
    }
};

void expectError(const std::function<void()>& run, const fs::path& file, const QString& message)
{
    try {
        run();
        QFAIL("no error");
    } catch (const Error& e) {
        const QString what = QString::fromUtf8(e.what());
        QVERIFY2(file.empty() || what.contains(QString::fromStdString(file.string())),
                 qPrintable(what));
        QVERIFY2(what.contains(message), qPrintable(what));
    }
}

} // namespace

class TestRoiBenchmark : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void goldenValidationNumbers()
    {
        HP_REQUIRE_SHARED_DATA(kRoiData / "roi-data");
        const fs::path data = hp::test::sharedDataDir() / kRoiData;
        QTemporaryDir dir;
        const std::vector<std::string> frames =
            readBenchmarkSplit(data / "annotated_frames.json", "val", ".png");
        QCOMPARE(frames.size(), std::size_t(32));
        const cv::Mat v = syntheticPredictor();
        for (const std::string& f : frames)
            writePng(fs::path(dir.path().toStdString()) / ("final_" + f + ".png"), v);
        RoiOptions o;
        o.gtRoot = data / "roi-data";
        o.framesJson = data / "annotated_frames.json";
        o.predictions = dir.path().toStdString();
        o.split = "val";
        Feedback feedback;
        const RoiReport r = evaluateRoi(o, feedback);
        // reference.md §6.3: golden pooled counts and the reference's APs for v(x, y).
        const RoiCurve& d0 = r.at("1234", 0);
        const RoiCurve& d20 = r.at("1234", 20);
        QCOMPARE(d0.counts.positives, std::int64_t(644691));
        QCOMPARE(d0.counts.negatives, std::int64_t(1921048));
        QCOMPARE(d0.counts.ignored, std::int64_t(31213));
        QCOMPARE(d0.counts.hands, std::int64_t(57256));
        QCOMPARE(d20.counts.negatives, std::int64_t(1624289));
        QCOMPARE(d20.counts.ignored, std::int64_t(327972));
        QVERIFY2(std::abs(d0.ap - 0.2522) < 5e-5, qPrintable(QString::number(d0.ap)));
        QVERIFY2(std::abs(d20.ap - 0.2851) < 5e-5, qPrintable(QString::number(d20.ap)));
        for (const RoiCurve& c : r.curves)
            QCOMPARE(c.counts.positives + c.counts.negatives + c.counts.ignored + c.counts.hands,
                     std::int64_t(82944) * 32);
    }

    void goldenTestCounts()
    {
        HP_REQUIRE_SHARED_DATA(kRoiData / "roi-data");
        const fs::path data = hp::test::sharedDataDir() / kRoiData;
        QTemporaryDir dir;
        // Tiny constant predictions: the counts do not depend on them.
        for (const std::string& f :
             readBenchmarkSplit(data / "annotated_frames.json", "test", ".png"))
            writePng(fs::path(dir.path().toStdString()) / ("final_" + f + ".png"),
                     cv::Mat(4, 4, CV_8UC1, cv::Scalar(100)));
        RoiOptions o;
        o.gtRoot = data / "roi-data";
        o.framesJson = data / "annotated_frames.json";
        o.predictions = dir.path().toStdString();
        Feedback feedback;
        const RoiReport r = evaluateRoi(o, feedback);
        QCOMPARE(r.frames.size(), std::size_t(71));
        QCOMPARE(r.at("1234", 0).counts.positives, std::int64_t(1273366));
        QCOMPARE(r.at("1234", 0).counts.negatives, std::int64_t(4310845));
        QCOMPARE(r.at("1234", 0).counts.ignored, std::int64_t(36886));
        QCOMPARE(r.at("1234", 0).counts.hands, std::int64_t(267927));
        QCOMPARE(r.at("1234", 20).counts.negatives, std::int64_t(3697782));
        QCOMPARE(r.at("1234", 20).counts.ignored, std::int64_t(649949));
        const std::int64_t perCategory[] = {515781, 511263, 170377, 135464};
        for (int c = 1; c <= 4; ++c) {
            const RoiCurve& curve = r.at(std::to_string(c), 0);
            QCOMPARE(curve.counts.positives, perCategory[c - 1]);
            QCOMPARE(curve.counts.negatives, std::int64_t(4310845));
            QCOMPARE(curve.counts.hands, std::int64_t(267927));
        }
        // One score for every pixel: the curve is the single point plus (0, 1).
        QCOMPARE(r.at("1234", 0).curve.size(), std::size_t(2));
    }

    void matchesPythonReference_data()
    {
        QTest::addColumn<int>("blur");
        QTest::addColumn<bool>("maskRcnn");
        QTest::newRow("standalone") << 0 << false;
        QTest::newRow("standalone, blur 25") << 25 << false;
        QTest::newRow("Mask R-CNN + X, blur 25") << 25 << true;
    }
    void matchesPythonReference()
    {
        QFETCH(int, blur);
        QFETCH(bool, maskRcnn);
        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3")))
            QSKIP("/usr/bin/python3 not found");
        const SyntheticRoi data(3);
        RoiOptions o = data.options();
        o.blurRadius = blur;
        QStringList args{QStringLiteral(HP_SOURCE_DIR "/bench/eval/roi_reference.py"),
                         "--gt",
                         QString::fromStdString(o.gtRoot.string()),
                         "--frames",
                         QString::fromStdString(o.framesJson.string()),
                         "--pred",
                         QString::fromStdString(o.predictions.string()),
                         "--split",
                         "val",
                         "--blur",
                         QString::number(blur)};
        if (maskRcnn) {
            o.maskRcnn = data.mrcnn();
            args << "--mask-rcnn" << QString::fromStdString(o.maskRcnn.string());
        }
        Feedback feedback;
        const nlohmann::json ours = roiReportJson(evaluateRoi(o, feedback));
        QProcess p;
        p.start(QStringLiteral("/usr/bin/python3"), args);
        QVERIFY(p.waitForFinished(120000));
        if (p.exitCode() != 0 && p.readAllStandardError().contains("No module named"))
            QSKIP("Pillow or NumPy missing for /usr/bin/python3");
        QCOMPARE(p.exitCode(), 0);
        const nlohmann::json reference =
            nlohmann::json::parse(p.readAllStandardOutput().toStdString());
        for (const RoiCategory& c : kRoiCategories)
            for (int d : kRoiDilations) {
                const std::string cat(c.id), dil = std::to_string(d);
                const double a = ours["ap"][cat][dil].get<double>();
                const double b = reference["ap"][cat][dil].get<double>();
                QVERIFY2(std::abs(a - b) < 1e-9,
                         qPrintable(QStringLiteral("cat %1 slack %2: %3 vs Python %4")
                                        .arg(c.id.data())
                                        .arg(d)
                                        .arg(a, 0, 'g', 12)
                                        .arg(b, 0, 'g', 12)));
                QCOMPARE(ours["counts"][cat][dil], reference["counts"][cat][dil]);
            }
    }

    void missingPredictionsAreListed()
    {
        const SyntheticRoi data(3);
        fs::remove(data.pred() / ("final_" + data.names[1] + ".png"));
        Feedback feedback;
        expectError([&] { evaluateRoi(data.options(), feedback); }, data.pred(),
                    QStringLiteral("1 prediction file(s) missing for the val split: final_%1.png")
                        .arg(QString::fromStdString(data.names[1])));
        RoiOptions o = data.options();
        o.allowMissing = true;
        const RoiReport r = evaluateRoi(o, feedback);
        QCOMPARE(r.frames.size(), std::size_t(2));
        QCOMPARE(r.missing, std::vector<std::string>{data.names[1]});
        QCOMPARE(roiReportJson(r)["missing"][0].get<std::string>(), data.names[1]);
    }

    void badInputGivesClearErrors_data()
    {
        QTest::addColumn<int>("damage");
        QTest::addColumn<QString>("message");
        QTest::newRow("mask value 37") << 0 << "mask value 37 at x=5 y=7";
        QTest::newRow("colour prediction") << 1 << "expected an 8-bit greyscale prediction";
        QTest::newRow("truncated prediction") << 2 << "truncated";
        QTest::newRow("missing mask") << 3 << "no such file";
        QTest::newRow("Mask R-CNN of another size") << 4 << "combining needs equal sizes";
        QTest::newRow("16-bit mask") << 5 << "bit depth 16";
    }
    void badInputGivesClearErrors()
    {
        QFETCH(int, damage);
        QFETCH(QString, message);
        const SyntheticRoi data(2);
        RoiOptions o = data.options();
        const std::string& name = data.names[1];
        const fs::path mask = data.gt() / "GT20_cat3" / (name + ".png");
        const fs::path pred = data.pred() / ("final_" + name + ".png");
        fs::path culprit;
        switch (damage) {
        case 0: {
            cv::Mat m = cv::imread(mask.string(), cv::IMREAD_UNCHANGED);
            m.at<unsigned char>(7, 5) = 37;
            writePng(mask, m);
            culprit = mask;
            break;
        }
        case 1:
            writePng(pred, cv::Mat(50, 60, CV_8UC3, cv::Scalar(1, 2, 3)));
            culprit = pred;
            break;
        case 2:
            fs::resize_file(pred, fs::file_size(pred) / 3);
            culprit = pred;
            break;
        case 3:
            fs::remove(mask);
            culprit = mask;
            break;
        case 4:
            writePng(data.mrcnn() / ("final_" + name + ".png"), cv::Mat(108, 192, CV_8UC1));
            o.maskRcnn = data.mrcnn();
            culprit = pred;
            break;
        case 5:
            writePng(mask, cv::Mat(1080, 1920, CV_16UC1, cv::Scalar(0)));
            culprit = mask;
            break;
        }
        Feedback feedback;
        expectError([&] { evaluateRoi(o, feedback); }, culprit, message);
    }

    void badOptions()
    {
        const SyntheticRoi data(1);
        Feedback feedback;
        RoiOptions o = data.options();
        o.split = "train";
        expectError([&] { evaluateRoi(o, feedback); }, {}, "--split: expected val or test");
        o = data.options();
        o.predictions = data.root() / "nowhere";
        expectError([&] { evaluateRoi(o, feedback); }, o.predictions, "no such folder");
        std::ofstream(data.frames()) << "{\"val_images\": 3}";
        expectError([&] { evaluateRoi(data.options(), feedback); }, data.frames(),
                    "no 'val_images' list");
        std::ofstream(data.frames()) << "{\"val_images\": [\"../../etc/passwd\"]}";
        expectError([&] { evaluateRoi(data.options(), feedback); }, data.frames(),
                    "invalid frame name");
    }

    void cancelStopsEarly()
    {
        const SyntheticRoi data(2);
        Feedback feedback;
        feedback.cancel();
        QVERIFY_THROWS_EXCEPTION(CanceledError, evaluateRoi(data.options(), feedback));
    }
};

QTEST_GUILESS_MAIN(TestRoiBenchmark)
#include "tst_roibenchmark.moc"
