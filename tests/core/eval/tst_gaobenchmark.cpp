// SPDX-License-Identifier: GPL-3.0-or-later
// GAO evaluation on the real benchmark files (../shared/data/gao, original LZMA-pickle form):
// the chance numbers of the paper, equality with the Python/torch/sklearn reference on
// synthetic predictions, and the error paths.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/eval/benchmarksplit.h"
#include "core/eval/gaobenchmark.h"
#include "core/io/ndarray.h"
#include "core/io/npy.h"

#include "pythonreference.h"
#include "testsupport.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <fstream>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

fs::path gaoRoot()
{
    return hp::test::sharedDataDir() / "gao";
}

/// Smooth-ish random scores in [0, 1), with exact multiples of 1/255 now and then (rounding
/// ties) and a per-grasp bias so that APs differ from chance.
NdArray prediction(int height, int width, int seed)
{
    cv::RNG rng(static_cast<std::uint64_t>(seed) + 1);
    std::vector<float> v(std::size_t(height) * std::size_t(width) * kGaoGraspCount);
    const float bias = float(rng.uniform(0.0, 0.5));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < kGaoGraspCount; ++c) {
                float p = float(rng.uniform(0.0, 0.5)) + bias * float((c * 7 + y / 16) % 3) / 2;
                if (rng.uniform(0, 10) == 0)
                    p = float(rng.uniform(0, 256)) / 255.0f;
                v[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * kGaoGraspCount +
                  std::size_t(c)] = std::min(p, 1.0f);
            }
    return NdArray::from<float>({height, width, kGaoGraspCount}, v);
}

void expectError(const std::function<void()>& run, const fs::path& file, const QString& message)
{
    try {
        run();
        QFAIL("no error");
    } catch (const Error& e) {
        const QString what = QString::fromUtf8(e.what());
        QVERIFY2(what.contains(QString::fromStdString(file.string())), qPrintable(what));
        QVERIFY2(what.contains(message), qPrintable(what));
    }
}

} // namespace

class TestGaoBenchmark : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void chanceIsThePapers_data()
    {
        QTest::addColumn<QString>("split");
        QTest::addColumn<double>("mAP");
        QTest::addColumn<int>("objects");
        QTest::newRow("test: 30.2") << "test" << 0.3016 << 360;
        QTest::newRow("val") << "val" << 0.2527 << 130;
    }
    void chanceIsThePapers()
    {
        HP_REQUIRE_SHARED_DATA("gao/test");
        QFETCH(QString, split);
        QFETCH(double, mAP);
        QFETCH(int, objects);
        GaoOptions o;
        o.dataset = gaoRoot();
        o.split = split.toStdString();
        o.chance = true;
        Feedback feedback;
        const GaoReport r = evaluateGao(o, feedback);
        QVERIFY2(std::abs(r.mAP - mAP) < 5e-5, qPrintable(QString::number(r.mAP, 'f', 6)));
        QCOMPARE(r.objects, std::int64_t(objects));
        // reference.md §7.1: the 7 grasps with positives, test / val counts.
        const std::vector<std::pair<int, int>> positives =
            split == "test"
                ? std::vector<std::pair<int, int>>{{1, 200}, {3, 100},  {11, 100}, {12, 80},
                                                   {22, 40}, {26, 180}, {28, 60}}
                : std::vector<std::pair<int, int>>{{1, 70},  {3, 20},  {11, 20}, {12, 40},
                                                   {22, 10}, {26, 40}, {28, 30}};
        QCOMPARE(r.grasps.size(), positives.size());
        for (std::size_t i = 0; i < positives.size(); ++i) {
            QCOMPARE(r.grasps[i].grasp, positives[i].first);
            QCOMPARE(r.grasps[i].positives, std::int64_t(positives[i].second));
        }
        QCOMPARE(gaoReportJson(r)["ap"].size(), std::size_t(7));
        QVERIFY(gaoReportJson(r)["ap"].contains("G26"));
    }

    void matchesPythonReference()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        QTemporaryDir dir;
        const fs::path pred = dir.path().toStdString();
        const std::vector<std::string> stems =
            readBenchmarkSplit(gaoRoot() / "annotated_frames.json", "val", ".jpg");
        // Sizes that downscale, upscale and do not divide the 256x128 grid evenly.
        const std::pair<int, int> sizes[] = {{48, 64}, {120, 160}, {97, 131}, {200, 300}};
        for (std::size_t i = 0; i < stems.size(); ++i) {
            const auto [h, w] = i == 7 ? std::pair{480, 640} : sizes[i % 4];
            writeNpy(pred / ("final_" + stems[i] + ".npy"), prediction(h, w, int(i)));
        }
        GaoOptions o;
        o.dataset = gaoRoot();
        o.predictions = pred;
        o.split = "val";
        Feedback feedback;
        const nlohmann::json ours = gaoReportJson(evaluateGao(o, feedback));
        QString skip, error;
        const auto reference = hp::test::runPythonReference(
            QStringLiteral("gao_reference.py"),
            {"--dataset", QString::fromStdString(o.dataset.string()), "--pred",
             QString::fromStdString(pred.string()), "--split", "val"},
            skip, error);
        if (!skip.isEmpty())
            QSKIP(qPrintable(skip));
        QVERIFY2(reference, qPrintable(error));
        QCOMPARE(ours["objects"], (*reference)["objects"]);
        QCOMPARE(ours["ap"].size(), (*reference)["ap"].size());
        for (const auto& [grasp, ap] : (*reference)["ap"].items())
            QVERIFY2(std::abs(ours["ap"][grasp].get<double>() - ap.get<double>()) < 1e-9,
                     qPrintable(QStringLiteral("%1: %2 vs Python %3")
                                    .arg(QString::fromStdString(grasp))
                                    .arg(ours["ap"][grasp].get<double>(), 0, 'g', 12)
                                    .arg(ap.get<double>(), 0, 'g', 12)));
        // Not the chance result: the predictions carry signal for some grasps.
        QVERIFY(std::abs(ours["mAP"].get<double>() - 0.2527) > 1e-3);
    }

    void badPredictionsGiveClearErrors_data()
    {
        QTest::addColumn<int>("damage");
        QTest::addColumn<QString>("message");
        QTest::newRow("NaN") << 0 << "NaN at row 3, column 4, grasp 6";
        QTest::newRow("10 channels") << 1 << "expected float32 H x W x 33, got f4 (20, 30, 10)";
        QTest::newRow("float64") << 2 << "expected float32 H x W x 33, got f8";
        QTest::newRow("missing") << 3 << "1 prediction file(s) missing for the val split";
        QTest::newRow("truncated npy") << 4 << "";
    }
    void badPredictionsGiveClearErrors()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        QFETCH(int, damage);
        QFETCH(QString, message);
        // A one-frame copy of the benchmark so that each case stays quick.
        QTemporaryDir dir;
        const fs::path root = dir.path().toStdString();
        const std::string stem =
            readBenchmarkSplit(gaoRoot() / "annotated_frames.json", "val", ".jpg").front();
        fs::create_directories(root / "val");
        fs::create_directories(root / "pred");
        fs::copy_file(gaoRoot() / "val" / (stem + "_proc.xz"), root / "val" / (stem + "_proc.xz"));
        std::ofstream(root / "annotated_frames.json")
            << "{\"val_images\": [\"" << stem << ".jpg\"], \"test_images\": []}";
        const fs::path file = root / "pred" / ("final_" + stem + ".npy");
        NdArray a = prediction(20, 30, 1);
        switch (damage) {
        case 0:
            reinterpret_cast<float*>(a.data.data())[(3 * 30 + 4) * kGaoGraspCount + 5] = NAN;
            writeNpy(file, a);
            break;
        case 1:
            writeNpy(file, NdArray::from<float>({20, 30, 10}, std::vector<float>(6000, 0.5f)));
            break;
        case 2:
            writeNpy(file, NdArray::from<double>({20, 30, 33}, std::vector<double>(19800, 0.5)));
            break;
        case 3:
            break;
        case 4: {
            writeNpy(file, a);
            fs::resize_file(file, fs::file_size(file) / 2);
            break;
        }
        }
        GaoOptions o;
        o.dataset = root;
        o.predictions = root / "pred";
        o.split = "val";
        Feedback feedback;
        expectError([&] { evaluateGao(o, feedback); }, damage == 3 ? o.predictions : file, message);
    }

    void truncatedBenchmarkFileNamesIt()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        QTemporaryDir dir;
        const fs::path root = dir.path().toStdString();
        const std::string stem =
            readBenchmarkSplit(gaoRoot() / "annotated_frames.json", "val", ".jpg").front();
        fs::create_directories(root / "val");
        const fs::path xz = root / "val" / (stem + "_proc.xz");
        fs::copy_file(gaoRoot() / "val" / (stem + "_proc.xz"), xz);
        fs::resize_file(xz, fs::file_size(xz) - 100);
        std::ofstream(root / "annotated_frames.json")
            << "{\"val_images\": [\"" << stem << ".jpg\"]}";
        GaoOptions o;
        o.dataset = root;
        o.split = "val";
        o.chance = true;
        Feedback feedback;
        expectError([&] { evaluateGao(o, feedback); }, xz, "");
    }
};

QTEST_GUILESS_MAIN(TestGaoBenchmark)
#include "tst_gaobenchmark.moc"
