// SPDX-License-Identifier: GPL-3.0-or-later
// Training end to end on tiny synthetic strips: every method runs, checkpoints follow the
// schedule, a resumed run equals an uninterrupted one, cancel keeps the last interval, and
// Python reads the checkpoint.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "ml/models/detail/statedict.h"
#include "ml/states/checkpoint.h"
#include "ml/states/detail/checkpoint.h"
#include "ml/states/detail/statemodel.h"
#include "ml/states/trainer.h"

#include "stripfixtures.h"
#include "testsupport.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <string_view>

using namespace hp::ml;
namespace fs = std::filesystem;

namespace {

TrainConfig tinyConfig(StatesMethod method)
{
    TrainConfig c;
    c.method = method;
    c.epochs = 2;
    c.batch = 4;
    c.imageSize = 32;
    c.seed = 11;
    c.threads = 1; // ctest runs tests side by side on 2 cores: no OpenMP barriers to wait on
    c.workers = 1;
    c.checkpointEvery = 1;
    c.keepEvery = 0;
    return c;
}

struct Recorder final : TrainingObserver {
    std::map<std::string, std::vector<double>, std::less<>> series;
    std::vector<std::pair<fs::path, bool>> checkpoints;
    int cancelAfter = -1;
    hp::core::Feedback* feedback = nullptr;

    void onMetric(std::string_view name, std::int64_t, double, double value) override
    {
        auto& values = series[std::string(name)];
        values.push_back(value);
        if (name == "loss" && cancelAfter >= 0 && int(values.size()) == cancelAfter)
            feedback->cancel();
    }
    void onCheckpoint(const fs::path& f, int, bool final) override
    {
        checkpoints.emplace_back(f, final);
    }
};

bool sameTensors(const hp::ml::detail::NamedTensors& x, const hp::ml::detail::NamedTensors& y)
{
    if (x.size() != y.size())
        return false;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i].first != y[i].first || !torch::equal(x[i].second, y[i].second))
            return false;
    return true;
}

/// Adam's moments and step counts in parameter order. The archive bytes themselves cannot be
/// compared: LibTorch keys its state by tensor address.
std::vector<torch::Tensor> adamState(const hp::ml::detail::CheckpointData& data)
{
    hp::ml::detail::StateModel model(data.info.config);
    torch::optim::Adam adam(model.parameters());
    torch::serialize::InputArchive archive;
    archive.load_from(data.optimizer.data(), data.optimizer.size());
    adam.load(archive);
    std::vector<torch::Tensor> out;
    for (const torch::Tensor& p : adam.param_groups()[0].params()) {
        const auto& s = static_cast<const torch::optim::AdamParamState&>(
            *adam.state().at(c10::guts::to_string(p.unsafeGetTensorImpl())));
        out.insert(out.end(), {s.exp_avg(), s.exp_avg_sq(), torch::tensor(s.step())});
    }
    return out;
}

bool sameTensors(const std::vector<torch::Tensor>& x, const std::vector<torch::Tensor>& y)
{
    if (x.size() != y.size())
        return false;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!torch::equal(x[i], y[i]))
            return false;
    return true;
}

} // namespace

class TestTrainer : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    TrainData m_data;

    fs::path path(const std::string& name) const { return hp::test::path(m_dir, name.c_str()); }

private Q_SLOTS:
    void initTestCase()
    {
        fs::create_directories(path("train"));
        fs::create_directories(path("val"));
        // 10 strips, batch 4: batches of 4, 4, 2. A last batch of one hand crop cannot pass
        // train-mode BatchNorm at 32x32 (layer4 is 1x1), in torch as here.
        m_data.train = hp::test::makeStrips(path("train"), 10, 10, 32, 2, "P01");
        m_data.validation = hp::test::makeStrips(path("val"), 4, 10, 32, 2, "P04");
    }

    void everyMethodTrains_data()
    {
        QTest::addColumn<int>("method");
        QTest::newRow("tsc") << int(StatesMethod::Tsc);
        QTest::newRow("tsc+ohc") << int(StatesMethod::TscOhc);
        QTest::newRow("simclr") << int(StatesMethod::SimClr);
        QTest::newRow("tcn") << int(StatesMethod::Tcn);
        QTest::newRow("simclr+tcn") << int(StatesMethod::SimClrTcn);
    }
    void everyMethodTrains()
    {
        QFETCH(int, method);
        TrainConfig config = tinyConfig(StatesMethod(method));
        config.epochs = 1;
        config.maxBatches = 1; // SimCLR has 100 crops: two batches of 4 per epoch
        Recorder recorder;
        hp::core::Feedback feedback;
        const fs::path out = path(std::string(methodName(config.method)) + ".pt");
        const TrainResult result =
            trainStates(config, m_data, out, std::nullopt, recorder, feedback);
        QCOMPARE(result.epochs, 1);
        const std::vector<double>& losses = recorder.series["loss"];
        QVERIFY(!losses.empty());
        QVERIFY(losses.size() <= 2);
        QCOMPARE(recorder.series["img_per_s"].size(), losses.size());
        for (std::size_t i = 0; i < losses.size(); ++i)
            QVERIFY(std::isfinite(losses[i]) && losses[i] > 0 &&
                    recorder.series["img_per_s"][i] > 0);
        QCOMPARE(recorder.series["epoch/loss"].size(), std::size_t(1));
        QCOMPARE(recorder.series["val/loss"].size(), std::size_t(1));
        QVERIFY(result.history.back().validationLoss.has_value());
        const CheckpointInfo info = readCheckpointInfo(out);
        QCOMPARE(int(info.config.method), method);
        QCOMPARE(info.epoch, 1);
        QCOMPARE(info.hasHandNetwork, config.method == StatesMethod::TscOhc);
        QCOMPARE(int(info.trainLoss.size()), 1);
        QVERIFY(recorder.checkpoints.back().second);
    }

    void resumeContinuesExactly()
    {
        const TrainConfig config = tinyConfig(StatesMethod::TscOhc);
        Recorder a;
        hp::core::Feedback fa;
        const fs::path straight = path("straight.pt");
        trainStates(config, m_data, straight, std::nullopt, a, fa);

        TrainConfig first = config;
        first.epochs = 1;
        const fs::path split = path("split.pt");
        Recorder b;
        hp::core::Feedback fb;
        trainStates(first, m_data, split, std::nullopt, b, fb);
        Recorder c;
        hp::core::Feedback fc;
        TrainConfig resumed = config;
        resumed.workers = 1; // run-time settings may differ
        const TrainResult r = trainStates(resumed, m_data, split, latestCheckpoint(split), c, fc);
        QCOMPARE(r.resumedFromEpoch, 1);
        QCOMPARE(r.epochs, 2);
        const auto x = hp::ml::detail::readCheckpoint(straight);
        const auto y = hp::ml::detail::readCheckpoint(split);
        QVERIFY(sameTensors(x.object, y.object));
        QVERIFY(sameTensors(x.hand, y.hand));
        QVERIFY(sameTensors(adamState(x), adamState(y)));
        QVERIFY(torch::equal(x.rngCpu, y.rngCpu));
        QCOMPARE(readCheckpointInfo(split).trainLoss, readCheckpointInfo(straight).trainLoss);
    }

    void resumeRefusesOtherSettings()
    {
        const fs::path out = path("other.pt");
        TrainConfig config = tinyConfig(StatesMethod::Tsc);
        config.epochs = 1;
        Recorder r;
        hp::core::Feedback f;
        trainStates(config, m_data, out, std::nullopt, r, f);
        config.epochs = 2;
        config.lr = 1e-3;
        QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument,
                                 trainStates(config, m_data, out, out, r, f));
    }

    void checkpointScheduleAndCancel()
    {
        TrainConfig config = tinyConfig(StatesMethod::Tsc);
        config.epochs = 5;
        config.checkpointEvery = 2;
        config.keepEvery = 3;
        const fs::path out = path("schedule.pt");
        Recorder r;
        hp::core::Feedback f;
        r.feedback = &f;
        r.cancelAfter = 3 * 3 + 1; // 10 strips, batch 4: 3 steps per epoch; cancel in epoch 4
        QVERIFY_THROWS_EXCEPTION(hp::core::CanceledError,
                                 trainStates(config, m_data, out, std::nullopt, r, f));
        QVERIFY(!fs::exists(out));
        QCOMPARE(readCheckpointInfo(intervalCheckpointPath(out, 0)).epoch, 2);
        QCOMPARE(readCheckpointInfo(snapshotCheckpointPath(out, 3)).epoch, 3);
        QCOMPARE(*latestCheckpoint(out), intervalCheckpointPath(out, 0));
        // A damaged newer interval file is skipped in favour of the intact one.
        hp::core::writeFileAtomic(intervalCheckpointPath(out, 1), "garbage");
        QCOMPARE(*latestCheckpoint(out), intervalCheckpointPath(out, 0));

        Recorder again;
        hp::core::Feedback g;
        const TrainResult done = trainStates(config, m_data, out, latestCheckpoint(out), again, g);
        QCOMPARE(done.resumedFromEpoch, 2);
        QCOMPARE(readCheckpointInfo(out).epoch, 5);
        QCOMPARE(readCheckpointInfo(intervalCheckpointPath(out, 1)).epoch, 4);
        const auto history = readCheckpointInfo(out).validationLoss;
        QVERIFY(std::isnan(history[0]) && !std::isnan(history[1]) && !std::isnan(history[4]));
    }

    void refusesBadInput()
    {
        TrainConfig config = tinyConfig(StatesMethod::TscOhc);
        Recorder r;
        hp::core::Feedback f;
        TrainData handless;
        handless.train = hp::test::makeStrips(path("train"), 3, 10, 32, 0, "P02");
        QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument,
                                 trainStates(config, handless, path("x.pt"), std::nullopt, r, f));
        config.device = "cuda";
        if (!torch::cuda::is_available())
            QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument,
                                     trainStates(config, m_data, path("x.pt"), std::nullopt, r, f));
        config.device = "cpu";
        config.init = path("missing.pth").string();
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError,
                                 trainStates(config, m_data, path("x.pt"), std::nullopt, r, f));
    }

    void pythonReadsCheckpoint()
    {
        const fs::path out = path("tsc.pt");
        if (!fs::exists(out))
            QSKIP("everyMethodTrains did not run");
        QProcess python;
        python.start(QStringLiteral("/usr/bin/python3"),
                     {QStringLiteral(HP_SOURCE_DIR "/tests/ml/states/checkpointreference.py"),
                      QString::fromStdString(out.string())});
        if (!python.waitForStarted(10000))
            QSKIP("/usr/bin/python3 not installed");
        QVERIFY(python.waitForFinished(60000));
        const QString err = QString::fromUtf8(python.readAllStandardError());
        if (err.contains(QStringLiteral("No module named")))
            QSKIP(qPrintable(err));
        QVERIFY2(python.exitCode() == 0, qPrintable(err));
        const auto j = nlohmann::json::parse(python.readAllStandardOutput().toStdString());
        QCOMPARE(QString::fromStdString(j["method"]), QStringLiteral("tsc"));
        QCOMPARE(j["epoch"].get<int>(), 1);
        QCOMPARE(j["batch"].get<int>(), 4);
    }
};

QTEST_GUILESS_MAIN(TestTrainer)
#include "tst_trainer.moc"
