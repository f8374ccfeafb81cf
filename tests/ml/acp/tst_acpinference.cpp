// SPDX-License-Identifier: GPL-3.0-or-later
// Dense ACP inference (reference §5.7, §5.8) on small images with small random or hand-set
// networks: pasting and painting through the predictor, the slow and fast ROI paths against
// each other, the progressive passes and the heatmap cache.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/heatmappredictor.h"
#include "ml/acp/roievaluation.h"
#include "ml/models/detail/statedict.h"

#include "testsupport.h"

#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <cmath>
#include <optional>

using namespace hp;
using namespace hp::ml;
namespace md = hp::ml::detail;
namespace fs = std::filesystem;

namespace {

/// Writes an ACP checkpoint of `net` (ResNet-18 encoder) as trainAcp would.
void saveNet(md::AcpNet& net, const fs::path& file, bool graspTrained)
{
    AcpTrainConfig config;
    config.backbone = ResNetDepth::ResNet18;
    std::string json = config.toJson();
    json.back() = ',';
    json += graspTrained ? "\"grasp_trained\":true}" : "\"grasp_trained\":false}";
    md::ModelCheckpoint ckpt;
    ckpt.info.kind = CheckpointKind::Acp;
    ckpt.info.config = json;
    ckpt.info.epoch = 1;
    ckpt.info.step = 1;
    ckpt.model = md::moduleState(*net);
    md::writeModelCheckpoint(file, ckpt);
}

/// A network whose ROI logits are `roiBias` before the pool and whose grasp logits are the
/// fixed vector 0.1·c - 1.6 (c = 0..32), whatever the input.
void makeConstant(md::AcpNet& net, double roiBias)
{
    torch::NoGradGuard noGrad;
    for (auto& item : net->named_parameters()) {
        const std::string& name = item.key();
        torch::Tensor& p = item.value();
        if (name == "decoder.9.weight" || name == "grasp.2.weight")
            p.zero_();
        if (name == "decoder.9.bias")
            p.fill_(roiBias);
        if (name == "grasp.2.bias")
            p.copy_(torch::arange(33, torch::kFloat) * 0.1 - 1.6);
    }
}

/// A smooth RGB test image (low-frequency colour waves) with no zero red.
cv::Mat smoothImage(int width, int height)
{
    cv::Mat image(height, width, CV_8UC3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            image.at<cv::Vec3b>(y, x) =
                cv::Vec3b(cv::saturate_cast<std::uint8_t>(128 + 90 * std::sin(x / 23.0)),
                          cv::saturate_cast<std::uint8_t>(128 + 90 * std::cos(y / 17.0)),
                          cv::saturate_cast<std::uint8_t>(128 + 60 * std::sin((x + y) / 31.0)));
    return image;
}

/// smoothImage() with 4 x 2 blocks of distinct brightness and tint laid over it: structure at
/// a scale the evaluator's smoothing keeps, which even a random network's maps follow.
cv::Mat blockImage(int width, int height)
{
    cv::Mat image = smoothImage(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const int block = (4 * x / width) + 4 * (2 * y / height);
            const double gain = 0.35 + 0.09 * block;
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int c = 0; c < 3; ++c)
                p[c] = cv::saturate_cast<std::uint8_t>(
                    std::max(1.0, p[c] * gain * (c == block % 3 ? 1.5 : 1.0)));
        }
    return image;
}

float sigmoid(double x)
{
    return float(1 / (1 + std::exp(-x)));
}

} // namespace

class TestAcpInference : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    fs::path m_constant;
    fs::path m_random;
    // One loaded model each for the whole test case (loading costs more than most checks).
    std::optional<AcpPredictor> m_constantModel;
    std::optional<HeatmapPredictor> m_randomModel;

    fs::path file(const char* name) const { return test::path(m_dir, name); }

private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1);
        torch::manual_seed(1);
        md::AcpNet constant(ResNetDepth::ResNet18);
        makeConstant(constant, 20);
        m_constant = file("constant.pth");
        saveNet(constant, m_constant, true);
        torch::manual_seed(2);
        md::AcpNet random(ResNetDepth::ResNet18);
        m_random = file("random.pth");
        saveNet(random, m_random, false);
        m_constantModel.emplace(m_constant, PredictorOptions{"cpu", 8, 1});
        m_randomModel.emplace(m_random, file("cache"), PredictorOptions{"cpu", 8, 1});
    }

    void constantModelPastesUniformly()
    {
        AcpPredictor& predictor = *m_constantModel;
        QVERIFY(predictor.graspTrained());
        QCOMPARE(predictor.batchSize(), 8);
        const cv::Mat image = smoothImage(200, 120);
        // Two columns of 40 px squares: x = 0 and 160; pixels 40..159 are not covered.
        const InferenceGrid grid{{40}, 2, 3};
        core::Feedback feedback;
        const RoiResult roi = predictor.predictRoi(image, grid, nullptr, false, feedback);
        QCOMPARE(roi.patches, std::int64_t(6));
        // Logit 20 pooled over 5x5 with zero padding is >= 20·9/25 = 7.2: sigmoid > 0.999.
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 200; ++x) {
                const float v = roi.heatmap.at<float>(y, x);
                if (x < 40 || x >= 160)
                    QVERIFY2(v > 0.999f,
                             qPrintable(QStringLiteral("%1 at %2,%3").arg(v).arg(x).arg(y)));
                else
                    QCOMPARE(v, 0.0f);
            }
        // The red rule zeroes pixels whose red value is 0.
        cv::Mat dark = image.clone();
        dark(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar(0, 100, 100));
        QCOMPARE(predictor.predictRoi(dark, grid, nullptr, true, feedback).heatmap.at<float>(5, 5),
                 0.0f);

        // Grasp scores painted uniformly over each square: sigmoid(0.1·c - 1.6).
        const GraspResult grasp = predictor.predictGrasp(image, grid, nullptr, feedback);
        QCOMPARE(int(grasp.maps.size()), 200 * 120 * 33);
        const auto at = [&](int x, int y, int c) {
            return grasp.maps[std::size_t((y * 200 + x) * 33 + c)];
        };
        for (const int c : {0, 16, 32}) {
            QVERIFY(std::abs(at(10, 10, c) - sigmoid(0.1 * c - 1.6)) < 1e-4f);
            QVERIFY(std::abs(at(190, 100, c) - sigmoid(0.1 * c - 1.6)) < 1e-4f);
            QCOMPARE(at(100, 60, c), 0.0f);
        }
        const AffordanceResult aff = predictor.predictAffordance(image, grid, nullptr, feedback);
        QVERIFY(std::abs(aff.affordance[std::size_t((10 * 200 + 10) * 33 + 5)] -
                         aff.roi.heatmap.at<float>(10, 10) * at(10, 10, 5)) < 1e-6f);
    }

    void handMaskSkipsPatches()
    {
        AcpPredictor& predictor = *m_constantModel;
        const cv::Mat image = smoothImage(200, 120);
        cv::Mat mask(120, 200, CV_8UC1, cv::Scalar(0));
        mask(cv::Rect(0, 100, 30, 20)).setTo(128);
        core::Feedback feedback;
        const InferenceGrid grid{{40}, 5, 3};
        const RoiResult all = predictor.predictRoi(image, grid, nullptr, false, feedback);
        const RoiResult kept = predictor.predictRoi(image, grid, &mask, false, feedback);
        QVERIFY(kept.skipped > 0);
        QCOMPARE(kept.patches + kept.skipped, all.patches);
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 predictor.predictRoi(image, grid, &image, false, feedback));
    }

    void bilinearPasteMatchesTorch()
    {
        // The pasting resize (cv::resize INTER_LINEAR on floats) is torch's bilinear with
        // align_corners=False, up and down.
        const torch::Tensor map = torch::rand({1, 1, 64, 64});
        for (const int size : {30, 50, 80, 97}) {
            const torch::Tensor want = torch::nn::functional::interpolate(
                map, torch::nn::functional::InterpolateFuncOptions()
                         .size(std::vector<std::int64_t>{size, size})
                         .mode(torch::kBilinear)
                         .align_corners(false));
            cv::Mat source(64, 64, CV_32FC1, map.data_ptr<float>());
            cv::Mat got;
            cv::resize(source, got, {size, size}, 0, 0, cv::INTER_LINEAR);
            const torch::Tensor gotT = torch::from_blob(got.data, {1, 1, size, size}).clone();
            QVERIFY2((gotT - want).abs().max().item<double>() < 1e-5,
                     qPrintable(QString::number(size)));
        }
    }

    void slowAndFastPathsAgree()
    {
        // A random network on an image of large blocks: the fast path cuts its windows from the
        // image rescaled once instead of resizing each crop, and its window grid is offset from
        // the linspace one by a few pixels, so the fine pattern of a random decoder lands at
        // other offsets; what both share is the maps' large-scale structure, little as a random
        // network has (smoothed maps ± 0.0014 slow, ± 0.0047 fast). Compared over the pixels both
        // paths cover, smoothed inside that support with the evaluator's σ (25 px at 1920 wide,
        // §6): the fast path leaves strips at the right and bottom uncovered, and a plain blur
        // would drag its 0s in. Stated tolerance: mean |slow - fast| <= 0.02 raw, smoothed
        // correlation >= 0.3 (measured 0.0094 and 0.42). bench_acp_inference --checkpoint gives the
        // figures of a trained model.
        AcpPredictor& predictor = m_randomModel->predictor();
        const cv::Mat image = blockImage(320, 180);
        const InferenceGrid grid{{40, 64}, 16, 9};
        core::Feedback feedback;
        const RoiResult slow = predictor.predictRoi(image, grid, nullptr, true, feedback);
        const RoiResult fast = predictor.predictRoiFast(image, grid, nullptr, true, feedback);
        QVERIFY(fast.patches > 0.9 * slow.patches);
        // The fast map is a probability, 0 where no window reached (there are such pixels at
        // the right and bottom): its bilinear sums spill past the NEAREST counts.
        const cv::Mat uncovered = fast.count == 0;
        QVERIFY(cv::countNonZero(uncovered) > 0);
        double low = 0, high = 0, uncoveredMax = 0;
        cv::minMaxLoc(fast.heatmap, &low, &high);
        cv::minMaxLoc(fast.heatmap, nullptr, &uncoveredMax, nullptr, nullptr, uncovered);
        QVERIFY2(low >= 0 && high <= 1, qPrintable(QStringLiteral("%1..%2").arg(low).arg(high)));
        QCOMPARE(uncoveredMax, 0.0);
        const MapAgreement a =
            compareHeatmaps(slow.heatmap, fast.heatmap, (slow.count > 0) & (fast.count > 0),
                            25.0 * image.cols / 1920);
        const QString numbers =
            QStringLiteral("mean |diff| %1, correlation %2 raw, %3 smoothed (std %4 / %5) over "
                           "%6 of the pixels")
                .arg(a.meanAbsDiff, 0, 'f', 4)
                .arg(a.correlation, 0, 'f', 4)
                .arg(a.smoothedCorrelation, 0, 'f', 4)
                .arg(a.smoothedStdA, 0, 'f', 4)
                .arg(a.smoothedStdB, 0, 'f', 4)
                .arg(a.supportFraction, 0, 'f', 3);
        qInfo("slow vs fast: %s", qPrintable(numbers));
        QVERIFY2(a.supportFraction > 0.9, qPrintable(numbers));
        QVERIFY2(a.meanAbsDiff <= 0.02, qPrintable(numbers));
        QVERIFY2(a.smoothedCorrelation >= 0.3, qPrintable(numbers));
    }

    void progressiveResultEqualsTheFullProtocolAndIsCached()
    {
        HeatmapPredictor& predictor = *m_randomModel;
        const cv::Mat image = smoothImage(240, 136);
        HeatmapSettings settings;
        settings.grid = {{30, 50}, 8, 6};
        settings.coarsePatches = 8;
        core::Feedback feedback;
        std::vector<HeatmapUpdate> updates;
        const HeatmapResult result =
            predictor.compute(image, "frame-1", settings, nullptr, feedback,
                              [&](const HeatmapUpdate& u) { updates.push_back(u); });
        QCOMPARE(int(updates.size()), 3); // coarse 50 px, rest of 50 px, 30 px
        QVERIFY(updates[0].patchesDone <= 8);
        QVERIFY(!updates[0].final && updates.back().final);
        QVERIFY(updates[0].coverage < updates.back().coverage);
        QCOMPARE(updates[0].roi.size(), image.size());
        QVERIFY(!result.fromCache);
        QVERIFY(predictor.latest() && predictor.latest()->final);
        const RoiResult full =
            predictor.predictor().predictRoi(image, settings.grid, nullptr, true, feedback);
        QVERIFY(cv::norm(result.roi, full.heatmap, cv::NORM_INF) < 1e-5);

        std::vector<HeatmapUpdate> again;
        const HeatmapResult hit =
            predictor.compute(image, "frame-1", settings, nullptr, feedback,
                              [&](const HeatmapUpdate& u) { again.push_back(u); });
        QVERIFY(hit.fromCache);
        QCOMPARE(int(again.size()), 1);
        QVERIFY(cv::norm(hit.roi, result.roi, cv::NORM_INF) < 2.0 / 65535);
        QVERIFY(!predictor.cached("frame-2", settings, image.cols, image.rows));
        HeatmapSettings other = settings;
        other.grid.rows = 5;
        QVERIFY(!predictor.cached("frame-1", other, image.cols, image.rows));
        QVERIFY(predictor.cacheKey("frame-1", settings) != predictor.cacheKey("frame-1", other));

        // Grasp maps come back from the cache by repainting the stored patch scores.
        settings.kind = HeatmapKind::Grasp;
        const HeatmapResult grasp =
            predictor.compute(image, "frame-1", settings, nullptr, feedback);
        const auto cached = predictor.cached("frame-1", settings, image.cols, image.rows);
        QVERIFY(cached && cached->maps.size() == grasp.maps.size());
        double worst = 0;
        for (std::size_t i = 0; i < grasp.maps.size(); ++i)
            worst = std::max(worst, double(std::abs(grasp.maps[i] - cached->maps[i])));
        QVERIFY(worst < 1e-5);
    }

    void cancellationStopsBetweenBatches()
    {
        core::Feedback feedback;
        feedback.cancel();
        QVERIFY_THROWS_EXCEPTION(
            core::CanceledError,
            m_randomModel->compute(smoothImage(160, 96), "canceled", {}, nullptr, feedback));
        QVERIFY(!m_randomModel->cached("canceled", {}, 160, 96));
    }

    void refusesOtherFiles()
    {
        core::writeFileAtomic(file("junk.pth"), "junk");
        QVERIFY_THROWS_EXCEPTION(core::FileError, AcpPredictor(file("junk.pth")));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, AcpPredictor(m_random, {"tpu"}));
    }
};

QTEST_GUILESS_MAIN(TestAcpInference)
#include "tst_acpinference.moc"
