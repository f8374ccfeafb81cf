// SPDX-License-Identifier: GPL-3.0-or-later
// The ACP network, its losses and checkpoints, and short training runs of ACP and of the
// GUN-71 classifier (reference §5.2-§5.5). Everything is tiny: ResNet-18 trunks on a handful of
// steps, one ResNet-50 forward at 128x128 on a batch of 2.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "ml/acp/acpcheckpoint.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpbatch.h"
#include "ml/acp/detail/acplosses.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/graspclassifier.h"
#include "ml/base/detail/plateau.h"
#include "ml/models/detail/statedict.h"

#include "gun71fixture.h"
#include "testsupport.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <cmath>
#include <map>
#include <set>

using namespace hp;
using namespace hp::ml;
namespace md = hp::ml::detail;
namespace fs = std::filesystem;

namespace {

struct RecordingObserver final : TrainingObserver {
    std::map<std::string, int> series;
    std::vector<std::pair<fs::path, int>> checkpoints;
    void onMetric(std::string_view name, std::int64_t, double, double value) override
    {
        QVERIFY(std::isfinite(value));
        ++series[std::string(name)];
    }
    void onCheckpoint(const fs::path& file, int epoch, bool) override
    {
        checkpoints.emplace_back(file, epoch);
    }
};

/// Frames with a coloured "hand" and an "object" box, the boxes in the record.
AcpDataset tinyDataset(int items)
{
    std::vector<cv::Mat> images;
    std::vector<core::AcpFrame> records;
    std::vector<std::string> participants;
    cv::RNG rng(3);
    for (int i = 0; i < items; ++i) {
        cv::Mat frame(128, 228, CV_8UC3);
        rng.fill(frame, cv::RNG::UNIFORM, cv::Scalar::all(30), cv::Scalar::all(90));
        const int hx = 30 + 10 * (i % 5), ox = 120 + 7 * (i % 4);
        frame(cv::Rect(hx, 70, 24, 30)).setTo(cv::Scalar(220, 170, 140));
        frame(cv::Rect(ox, 30, 40, 40)).setTo(cv::Scalar(40, 200, 60));
        core::AcpFrame f;
        f.frame = i;
        f.rightHand = core::Box{hx / 228.0, 70 / 128.0, (hx + 24) / 228.0, 100 / 128.0};
        f.objects = {core::Box{ox / 228.0, 30 / 128.0, (ox + 40) / 228.0, 70 / 128.0}};
        f.objectScores = {0.9f};
        images.push_back(frame);
        records.push_back(f);
        participants.push_back(i % 2 ? "P01" : "P02");
    }
    return AcpDataset::fromImages(images, records, participants);
}

AcpTrainConfig tinyAcpConfig()
{
    AcpTrainConfig c;
    c.backbone = ResNetDepth::ResNet18;
    c.epochs = 2;
    c.itersPerEpoch = 2;
    c.batch = 4;
    c.threads = 1;
    c.checkpointEvery = 1;
    c.validationEvery = 1;
    c.validationItems = 4;
    return c;
}

} // namespace

class TestAcpModel : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;

    fs::path file(const char* name) const { return test::path(m_dir, name); }

private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1);
        torch::manual_seed(0);
    }

    void outputShapes_data()
    {
        QTest::addColumn<int>("depth");
        QTest::addColumn<int>("channels");
        QTest::newRow("resnet50 (reference)") << int(ResNetDepth::ResNet50) << 2048;
        QTest::newRow("resnet18") << int(ResNetDepth::ResNet18) << 512;
    }
    void outputShapes()
    {
        QFETCH(int, depth);
        QFETCH(int, channels);
        md::AcpNet net{ResNetDepth(depth)};
        net->eval();
        torch::NoGradGuard noGrad;
        const torch::Tensor x = torch::randn({2, 3, 128, 128});
        QCOMPARE(net->encoder()->featureMap(x).sizes().vec(),
                 (std::vector<std::int64_t>{2, channels, 4, 4}));
        const md::AcpOutput out = net->forward(x);
        QCOMPARE(out.roi.sizes().vec(), (std::vector<std::int64_t>{2, 1, 64, 64}));
        QCOMPARE(out.grasp.sizes().vec(), (std::vector<std::int64_t>{2, 33}));
        QVERIFY(torch::allclose(net->roiLogits(x), out.roi));
        // torchvision names below `encoder`, the decoder and the grasp head as Sequentials.
        const auto state = md::moduleState(*net);
        std::set<std::string> names;
        for (const auto& [name, t] : state)
            names.insert(name);
        QVERIFY(names.count("encoder.conv1.weight"));
        QVERIFY(names.count("encoder.layer4.1.bn2.running_var") ||
                names.count("encoder.layer4.2.bn3.running_var"));
        QVERIFY(names.count("decoder.0.weight"));
        QVERIFY(names.count("decoder.9.bias"));
        QVERIFY(names.count("grasp.2.weight"));
        QVERIFY(!names.count("encoder.fc.weight"));
    }

    void inferenceNetEqualsTheModule()
    {
        // AcpInference (channels-last encoder, BatchNorm folded into the decoder) against the
        // module in eval mode, with BN statistics far from the identity so a wrong fold shows.
        md::AcpNet net(ResNetDepth::ResNet18);
        {
            torch::NoGradGuard noGrad;
            for (auto& item : net->named_buffers())
                if (item.key().find("running_mean") != std::string::npos)
                    item.value().uniform_(-0.5, 0.5);
                else if (item.key().find("running_var") != std::string::npos)
                    item.value().uniform_(0.5, 2.0);
            for (auto& item : net->named_parameters())
                if (item.key().rfind("decoder.", 0) == 0 && item.value().dim() == 1)
                    item.value().uniform_(0.5, 1.5);
        }
        net->eval();
        const torch::Tensor x = torch::randn({2, 3, 128, 128});
        md::AcpOutput want;
        {
            torch::NoGradGuard noGrad;
            want = net->forward(x);
        }
        md::AcpInference inference(net);
        const md::AcpOutput got = inference.forward(x, true);
        const double roiScale = want.roi.abs().max().item<double>();
        QVERIFY(roiScale > 0.01);
        const double roiDiff = (got.roi - want.roi).abs().max().item<double>();
        QVERIFY2(roiDiff <= 1e-4 * std::max(1.0, roiScale), qPrintable(QString::number(roiDiff)));
        QVERIFY(torch::allclose(got.grasp, want.grasp, 1e-4, 1e-5));
        QVERIFY(!inference.forward(x, false).grasp.defined());
    }

    void decoderPoolCountsZeroPadding()
    {
        // AvgPool2d(5, 1, 2) with count_include_pad: a constant 1 becomes 9/25 in a corner,
        // 15/25 on an edge, 1 inside. Zero the last ConvT's weight and set its bias to 1.
        md::AcpNet net(ResNetDepth::ResNet18);
        net->eval();
        torch::NoGradGuard noGrad;
        for (auto& item : net->named_parameters()) {
            const std::string& name = item.key();
            torch::Tensor& p = item.value();
            if (name == "decoder.9.weight")
                p.zero_();
            if (name == "decoder.9.bias")
                p.fill_(1.0);
        }
        const torch::Tensor roi = net->roiLogits(torch::randn({1, 3, 128, 128}));
        QVERIFY(std::abs(roi[0][0][0][0].item<double>() - 9.0 / 25) < 1e-6);
        QVERIFY(std::abs(roi[0][0][0][30].item<double>() - 15.0 / 25) < 1e-6);
        QVERIFY(std::abs(roi[0][0][1][1].item<double>() - 16.0 / 25) < 1e-6);
        QVERIFY(std::abs(roi[0][0][30][30].item<double>() - 1.0) < 1e-6);
    }

    void roiLossValues()
    {
        // Pixel 1: logit 0, label 1 -> 4·log 2; pixel 2: logit 2, label 0 -> log(1 + e^2).
        const torch::Tensor logits = torch::tensor({0.0f, 2.0f}).reshape({1, 1, 1, 2});
        const torch::Tensor target = torch::tensor({1.0f, 0.0f}).reshape({1, 1, 1, 2});
        const double want = (4 * std::log(2.0) + std::log(1 + std::exp(2.0))) / 2;
        QVERIFY(std::abs(md::roiLoss(logits, target).item<double>() - want) < 1e-6);
    }

    void graspTargetsTop1AndBottom15()
    {
        // Scores rise with the class index among the first 33; the other 38 logits are huge
        // and must not count.
        torch::Tensor logits = torch::zeros({1, 71});
        for (int c = 0; c < 33; ++c)
            logits[0][c] = 0.1 * c;
        logits.slice(1, 33, 71).fill_(50);
        const md::GraspTargets t = md::graspTargets(logits);
        QCOMPARE(t.top1[0].item<std::int64_t>(), std::int64_t(32));
        QCOMPARE(t.mask.sum().item<double>(), 16.0);
        QCOMPARE(t.labels.sum().item<double>(), 1.0);
        QCOMPARE(t.labels[0][32].item<double>(), 1.0);
        for (int c = 0; c < 15; ++c)
            QCOMPARE(t.mask[0][c].item<double>(), 1.0);
        for (int c = 15; c < 32; ++c)
            QCOMPARE(t.mask[0][c].item<double>(), 0.0);
    }

    void graspClassWeightsAndLoss()
    {
        md::GraspClassWeights weights;
        const torch::Tensor w = weights.update(torch::tensor({0, 0, 1}, torch::kLong));
        // counts 3, 2, then 31 ones: w_c = (1/cnt_c) / Σ(1/cnt) · 33.
        const double norm = 1.0 / 3 + 1.0 / 2 + 31;
        QVERIFY(std::abs(w[0].item<double>() - (1.0 / 3) / norm * 33) < 1e-5);
        QVERIFY(std::abs(w[1].item<double>() - (1.0 / 2) / norm * 33) < 1e-5);
        QVERIFY(std::abs(w[5].item<double>() - 1.0 / norm * 33) < 1e-5);
        QVERIFY(std::abs(w.sum().item<double>() - 33) < 1e-4);

        // Logit 0 everywhere: each of the 16 masked classes costs w_c·log 2.
        const torch::Tensor logits = torch::zeros({2, 33});
        torch::Tensor mask = torch::zeros({2, 33});
        mask.slice(1, 0, 16).fill_(1);
        const torch::Tensor labels = torch::zeros({2, 33});
        const torch::Tensor ones = torch::ones({33});
        QVERIFY(std::abs(md::graspLoss(logits, labels, mask, ones).item<double>() -
                         16 * std::log(2.0)) < 1e-5);
        QVERIFY(std::abs(md::graspLoss(logits, labels, mask, ones * 0.5).item<double>() -
                         8 * std::log(2.0)) < 1e-5);
        QCOMPARE(
            md::graspLoss(torch::zeros({0, 33}), torch::zeros({0, 33}), torch::zeros({0, 33}), ones)
                .item<double>(),
            0.0);

        const torch::Tensor cw = md::inverseFrequencyWeights({1, 3, 0});
        QVERIFY(std::abs(cw[0].item<double>() - 1.5) < 1e-6);
        QVERIFY(std::abs(cw[1].item<double>() - 0.5) < 1e-6);
        QCOMPARE(cw[2].item<double>(), 0.0);
    }

    void plateauScheduler()
    {
        torch::Tensor p = torch::zeros({1}, torch::requires_grad());
        torch::optim::Adam adam({p}, torch::optim::AdamOptions(1e-4));
        md::PlateauScheduler s({0.1, 3, 0.005, 0, 1e-5});
        // 1.0 (best), then four epochs without a 0.5 % improvement: lowered on the fourth.
        for (const double m : {1.0, 0.999, 0.998, 0.997})
            QVERIFY(!s.step(m, adam));
        QVERIFY(s.step(0.996, adam));
        QVERIFY(std::abs(md::learningRate(adam) - 1e-5) < 1e-12);
        for (int i = 0; i < 10; ++i)
            s.step(1.0, adam);
        QVERIFY(std::abs(md::learningRate(adam) - 1e-5) < 1e-12); // min_lr
    }

    void checkpointRoundTrip()
    {
        md::AcpNet net(ResNetDepth::ResNet18);
        md::ModelCheckpoint ckpt;
        ckpt.info.kind = CheckpointKind::Acp;
        ckpt.info.config = tinyAcpConfig().toJson();
        ckpt.info.epoch = 3;
        ckpt.info.step = 12;
        ckpt.model = md::moduleState(*net);
        ckpt.state = {{"grasp_counts", torch::ones({33}, torch::kDouble)}};
        const fs::path path = file("round.pth");
        md::writeModelCheckpoint(path, ckpt);
        const ModelCheckpointInfo info = readModelCheckpointInfo(path);
        QCOMPARE(int(info.kind), int(CheckpointKind::Acp));
        QCOMPARE(info.epoch, 3);
        QCOMPARE(info.step, std::int64_t(12));
        QVERIFY(!info.resumable);
        const md::ModelCheckpoint back = md::readModelCheckpoint(path, CheckpointKind::Acp);
        md::AcpNet other(ResNetDepth::ResNet18);
        md::loadModuleState(*other, back.model, path);
        QVERIFY(torch::equal(other->named_parameters()["decoder.0.weight"],
                             net->named_parameters()["decoder.0.weight"]));
        QVERIFY_THROWS_EXCEPTION(core::FileError,
                                 md::readModelCheckpoint(path, CheckpointKind::Grasp));
        core::writeFileAtomic(file("junk.pth"), "not a checkpoint");
        QVERIFY_THROWS_EXCEPTION(core::FileError, readModelCheckpointInfo(file("junk.pth")));
        // Python's torch.load reads it too.
        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3")))
            QSKIP("/usr/bin/python3 not installed");
        QProcess python;
        python.start(
            QStringLiteral("/usr/bin/python3"),
            {QStringLiteral("-c"),
             QStringLiteral(
                 "import sys, torch; d = torch.load(sys.argv[1]); "
                 "print(d['format'], d['epoch'], tuple(d['model']['decoder.9.weight'].shape))"),
             QString::fromStdString(path.string())});
        QVERIFY(python.waitForFinished(60000));
        const QString err = QString::fromUtf8(python.readAllStandardError());
        if (err.contains(QStringLiteral("No module named")))
            QSKIP("python3-torch missing");
        QCOMPARE(QString::fromUtf8(python.readAllStandardOutput()).trimmed(),
                 QStringLiteral("handprobe-acp 3 (256, 1, 4, 4)"));
    }

    void batchesAreDeterministic()
    {
        const AcpDataset data = tinyDataset(6);
        const std::vector<std::int64_t> items{0, 1, 2, 3, 4, 5};
        const AcpSamplingOptions options;
        const md::AcpBatch a = md::buildAcpBatch(data, items, options, true, 5, 1, 0);
        const md::AcpBatch b = md::buildAcpBatch(data, items, options, true, 5, 1, 0);
        QVERIFY(torch::equal(a.input, b.input));
        QVERIFY(torch::equal(a.target, b.target));
        QCOMPARE(a.input.sizes().vec(), (std::vector<std::int64_t>{6, 3, 128, 128}));
        QCOMPARE(a.hands.size(0), a.handIndex.size(0));
        const double t = a.target.sum().item<double>();
        QVERIFY(t >= 0 && t <= 6 * 64 * 64);
    }

    void optimiserStateKeepsTheLearningRate()
    {
        // LibTorch 1.13 does not load the lr back on its own; a schedule's lowered lr must
        // survive a resume, and a state for other parameter groups must be refused.
        torch::nn::Linear net(3, 2);
        torch::optim::Adam saved(net->parameters(), torch::optim::AdamOptions(3e-4));
        saved.param_groups()[0].options().set_lr(3e-5);
        const std::string bytes = md::optimizerState(saved);
        torch::optim::Adam resumed(net->parameters(), torch::optim::AdamOptions(3e-4));
        md::loadOptimizerState(resumed, bytes, "acp.pth");
        QCOMPARE(md::learningRate(resumed), 3e-5);
        torch::nn::Linear other(3, 2);
        torch::optim::Adam twoGroups(net->parameters(), torch::optim::AdamOptions(3e-4));
        twoGroups.add_param_group(torch::optim::OptimizerParamGroup(other->parameters()));
        QVERIFY_THROWS_EXCEPTION(core::FileError,
                                 md::loadOptimizerState(twoGroups, bytes, "acp.pth"));
    }

    void trainsAndResumesAcp()
    {
        const AcpDataset train = tinyDataset(8);
        const AcpDataset validation = tinyDataset(3);
        RecordingObserver observer;
        core::Feedback feedback;
        const fs::path out = file("acp.pth");
        const AcpTrainResult result =
            trainAcp(tinyAcpConfig(), train, validation, out, {}, observer, feedback);
        QCOMPARE(result.epochs, 2);
        QCOMPARE(result.steps, std::int64_t(4));
        QVERIFY(!result.graspTrained);
        QCOMPARE(int(result.epochLoss.size()), 2);
        QVERIFY(fs::exists(out));
        QVERIFY(fs::exists(snapshotPath(out, 1)));
        QVERIFY(!fs::exists(resumePath(out)));
        QCOMPARE(observer.series["loss"], 4);
        QCOMPARE(observer.series["val/loss_roi"], 2);
        QVERIFY(!observer.series.count("loss/grasp"));
        QVERIFY(readModelCheckpointInfo(out).resumable);
        QVERIFY(!readModelCheckpointInfo(snapshotPath(out, 1)).resumable);

        AcpTrainConfig longer = tinyAcpConfig();
        longer.epochs = 3;
        const AcpTrainResult resumed = trainAcp(longer, train, {}, out, out, observer, feedback);
        QCOMPARE(resumed.resumedFromEpoch, 2);
        QCOMPARE(resumed.epochs, 3);
        QCOMPARE(resumed.steps, std::int64_t(6));
        QCOMPARE(readModelCheckpointInfo(out).epoch, 3);
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 trainAcp(longer, train, {}, out, out, observer, feedback));
        QCOMPARE(readModelCheckpointInfo(out).epoch, 3);
        QVERIFY_THROWS_EXCEPTION(
            core::FileError,
            trainAcp(longer, train, {}, out, snapshotPath(out, 1), observer, feedback));

        AcpTrainConfig bad = tinyAcpConfig();
        bad.batch = 0;
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 trainAcp(bad, train, {}, out, {}, observer, feedback));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, trainAcp(tinyAcpConfig(), AcpDataset{}, {},
                                                                 out, {}, observer, feedback));
        QCOMPARE(AcpTrainConfig::fromJson(tinyAcpConfig().toJson()).toJson(),
                 tinyAcpConfig().toJson());
    }

    void trainsTheGraspClassifierAndUsesItForLabels()
    {
        // Three GUN-71 classes of coloured synthetic "hands" in the class-folder layout.
        const fs::path gun = file("gun71");
        QVERIFY(test::writeSyntheticGun71(gun));
        const std::vector<Gun71Image> images = readGun71Images(gun);
        QCOMPARE(int(images.size()), 12);
        QCOMPARE(images.front().label, 0);
        QCOMPARE(images.back().label, 27);
        QCOMPARE(QString::fromStdString(images.front().subject), QStringLiteral("S1"));

        std::vector<HandTrackCrops> tracks(2);
        for (int t = 0; t < 2; ++t) {
            tracks[std::size_t(t)].name = t ? "v_0_30_l" : "v_0_30_r";
            tracks[std::size_t(t)].left = t == 1;
            for (int k = 0; k < 20; ++k) {
                cv::Mat crop(128, 128, CV_8UC3, cv::Scalar(100 + 5 * k, 80, 60 + 40 * t));
                std::vector<std::uint8_t> jpg;
                cv::imencode(".jpg", crop, jpg);
                tracks[std::size_t(t)].crops.push_back(jpg);
            }
        }
        GraspTrainConfig config;
        config.epochs = 2;
        config.batchesPerEpoch = 2;
        config.batch = 4;
        config.threads = 1;
        config.snapshotEvery = 1;
        RecordingObserver observer;
        core::Feedback feedback;
        const fs::path out = file("gun71.pth");
        const GraspTrainResult result =
            trainGraspClassifier(config, images, images, tracks, out, {}, observer, feedback);
        QCOMPARE(result.epochs, 2);
        QVERIFY(result.adapted);
        QVERIFY(result.bestValidationMap && *result.bestValidationMap > 0);
        QCOMPARE(observer.series["loss/ntxent"], 4);
        QCOMPARE(observer.series["val/mAP"], 2);
        QCOMPARE(int(readModelCheckpointInfo(out).kind), int(CheckpointKind::Grasp));
        GraspTrainConfig longer = config;
        longer.epochs = 3;
        QCOMPARE(trainGraspClassifier(longer, images, images, tracks, out, out, observer, feedback)
                     .epochs,
                 3);
        QCOMPARE(readModelCheckpointInfo(out).epoch, 3);
        QVERIFY_THROWS_EXCEPTION(
            core::InvalidArgument,
            trainGraspClassifier(longer, images, images, tracks, out, out, observer, feedback));

        GraspClassifier classifier(out);
        const auto probabilities =
            classifier.classify({cv::Mat(128, 128, CV_8UC3, cv::Scalar(200, 30, 30))});
        double sum = 0;
        for (const float p : probabilities.front())
            sum += p;
        QVERIFY(std::abs(sum - 1) < 1e-4);

        AcpTrainConfig acp = tinyAcpConfig();
        acp.graspModel = out.string();
        acp.epochs = 1;
        RecordingObserver acpObserver;
        const AcpTrainResult trained =
            trainAcp(acp, tinyDataset(8), {}, file("acp-grasp.pth"), {}, acpObserver, feedback);
        QVERIFY(trained.graspTrained);
        QVERIFY(acpObserver.series["loss/grasp"] > 0);
        QVERIFY_THROWS_EXCEPTION(core::FileError, GraspClassifier(file("acp-grasp.pth")));
    }
};

QTEST_GUILESS_MAIN(TestAcpModel)
#include "tst_acpmodel.moc"
