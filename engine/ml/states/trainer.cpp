// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/trainer.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"
#include "ml/states/detail/checkpoint.h"
#include "ml/states/detail/statemodel.h"
#include "ml/states/loader.h"

#include <ATen/Context.h>

#include <cstring>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since)
{
    return std::chrono::duration<double>(Clock::now() - since).count();
}

torch::Device pickDevice(const TrainConfig& config)
{
    if (config.device == "cuda") {
        if (!torch::cuda::is_available())
            throw core::InvalidArgument("--device", "cuda requested but this LibTorch has no "
                                                    "usable CUDA device");
        return torch::Device(torch::kCUDA);
    }
    return torch::Device(torch::kCPU);
}

/// Fields that must match between a checkpoint and the resumed run (epochs may grow).
void checkResumable(const TrainConfig& saved, const TrainConfig& requested, const fs::path& file)
{
    TrainConfig a = saved;
    TrainConfig b = requested;
    a.epochs = b.epochs = 0;
    // Run-time settings that do not change the result may differ.
    a.threads = b.threads = 0;
    a.workers = b.workers = 1;
    a.queueDepth = b.queueDepth = 1;
    a.cacheBytes = b.cacheBytes = 0;
    if (a.toJson() != b.toJson())
        throw core::InvalidArgument("--resume",
                                    core::str(file.string(), " was trained with ", saved.toJson(),
                                              "; the resumed run must use the same settings"));
}

/// Generators are shared handles: a copy sets the state of the process-wide one.
void setGeneratorState(at::Generator generator, const torch::Tensor& state)
{
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(state);
}

class Run {
public:
    Run(const TrainConfig& config, const TrainData& data, const fs::path& out,
        TrainingObserver& observer, core::Feedback& feedback)
        : m_config(config)
        , m_out(out)
        , m_observer(observer)
        , m_feedback(feedback)
        , m_device(pickDevice(config))
        , m_cache(std::make_shared<StripCache>(config.cacheBytes))
        , m_train(config.method, data.train, config.imageSize, m_cache)
        , m_validation(config.method, data.validation, config.imageSize, m_cache)
    {
        if (m_train.size() < 2)
            throw core::InvalidArgument(
                "tracks",
                core::str("method ", methodName(config.method), " needs at least 2 ",
                          "training samples, found ", m_train.size(),
                          config.method == StatesMethod::TscOhc ? " (tracks with >= 4 hand frames)"
                                                                : ""));
        torch::manual_seed(config.seed);
        m_model = std::make_unique<detail::StateModel>(config);
        if (!config.init.empty())
            m_model->loadTrunkWeights(config.init);
        m_model->to(m_device);
        m_optimizer = std::make_unique<torch::optim::Adam>(m_model->parameters(),
                                                           torch::optim::AdamOptions(config.lr));
    }

    void resume(const fs::path& file)
    {
        detail::CheckpointData data = detail::readCheckpoint(file);
        checkResumable(data.info.config, m_config, file);
        if (data.info.epoch > m_config.epochs)
            throw core::InvalidArgument(
                "--epochs", core::str("the checkpoint has ", data.info.epoch, " epochs already"));
        detail::loadModuleState(*m_model->object(), data.object, file);
        if (m_model->hasHand())
            detail::loadModuleState(*m_model->hand(), data.hand, file);
        detail::loadOptimizerState(*m_optimizer, data.optimizer, file);
        setGeneratorState(at::detail::getDefaultCPUGenerator(), data.rngCpu);
        if (m_device.is_cuda() && data.rngCuda.defined())
            setGeneratorState(at::globalContext().defaultGenerator(m_device), data.rngCuda);
        m_epoch = data.info.epoch;
        m_step = data.info.step;
        m_trainLoss = data.info.trainLoss;
        m_validationLoss = data.info.validationLoss;
        m_result.resumedFromEpoch = m_epoch;
        // Keep the file we resumed from until the next interval has been written.
        std::error_code ec;
        m_nextSlot = fs::equivalent(file, intervalCheckpointPath(m_out, 0), ec) ? 1 : 0;
    }

    TrainResult run()
    {
        const int every = m_config.effectiveCheckpointEvery();
        const std::int64_t perEpoch = batchesPerEpoch();
        const std::int64_t totalSteps = perEpoch * (m_config.epochs - m_epoch);
        std::int64_t stepsDone = 0;
        for (; m_epoch < m_config.epochs; ++m_epoch) {
            m_feedback.setStage(core::str("epoch ", m_epoch + 1, "/", m_config.epochs));
            EpochSummary summary = trainEpoch(perEpoch, totalSteps, stepsDone);
            const int done = m_epoch + 1;
            const bool last = done == m_config.epochs;
            if (done % every == 0 || last)
                summary.validationLoss = validationLoss();
            m_trainLoss.push_back(summary.trainLoss);
            m_validationLoss.push_back(
                summary.validationLoss.value_or(std::numeric_limits<double>::quiet_NaN()));
            m_result.history.push_back(summary);
            m_observer.onMetric("epoch/loss", m_step, done, summary.trainLoss);
            if (summary.validationLoss)
                m_observer.onMetric("val/loss", m_step, done, *summary.validationLoss);
            m_feedback.message(core::LogLevel::Info, describe(summary));
            if (done % every == 0 || last) {
                const fs::path interval = intervalCheckpointPath(m_out, m_nextSlot);
                save(interval, done);
                m_nextSlot = 1 - m_nextSlot;
                m_observer.onCheckpoint(interval, done, false);
            }
            if (m_config.keepEvery > 0 && done % m_config.keepEvery == 0 && !last) {
                const fs::path snapshot = snapshotCheckpointPath(m_out, done);
                save(snapshot, done);
                m_observer.onCheckpoint(snapshot, done, false);
            }
        }
        save(m_out, m_epoch);
        m_observer.onCheckpoint(m_out, m_epoch, true);
        m_result.checkpoint = m_out;
        m_result.epochs = m_epoch;
        m_result.steps = m_step;
        return m_result;
    }

private:
    std::int64_t batchesPerEpoch() const
    {
        const std::int64_t all = (m_train.size() + m_config.batch - 1) / m_config.batch;
        // The reference breaks *after* batch index num_batches: num_batches + 1 batches.
        return std::min<std::int64_t>(all, m_config.effectiveMaxBatches() + 1);
    }

    EpochSummary trainEpoch(std::int64_t perEpoch, std::int64_t totalSteps, std::int64_t& stepsDone)
    {
        m_model->train(true);
        BatchLoader loader(m_train, m_train.epochOrder(m_config.seed, m_epoch), m_config.batch,
                           perEpoch, m_config.seed, m_epoch, m_config.workers, m_config.queueDepth);
        const auto start = Clock::now();
        double lossSum = 0;
        std::int64_t images = 0;
        int index = 0;
        while (auto batch = loader.next()) {
            m_feedback.throwIfCanceled();
            m_optimizer->zero_grad();
            torch::Tensor loss = m_model->loss(*batch, m_device);
            loss.backward();
            m_optimizer->step();
            const double value = loss.item<double>();
            if (!std::isfinite(value))
                throw core::Error(core::str("training diverged: loss ", value, " at epoch ",
                                            m_epoch + 1, " step ", m_step + 1));
            lossSum += value;
            images += batch->imageCount();
            ++m_step;
            ++stepsDone;
            ++index;
            const double epochPos = m_epoch + double(index) / double(perEpoch);
            m_observer.onMetric("loss", m_step, epochPos, value);
            m_observer.onMetric("img_per_s", m_step, epochPos,
                                double(images) / std::max(1e-9, seconds(start)));
            m_feedback.setProgress(double(stepsDone), double(totalSteps), "steps");
            loader.recycle(std::move(batch)); // backward has released the graph's views
        }
        EpochSummary summary;
        summary.epoch = m_epoch;
        summary.trainLoss = index > 0 ? lossSum / index : 0;
        summary.seconds = seconds(start);
        summary.imagesPerSecond = double(images) / std::max(1e-9, summary.seconds);
        return summary;
    }

    std::optional<double> validationLoss()
    {
        if (m_validation.size() < 2)
            return std::nullopt;
        m_model->train(false);
        torch::NoGradGuard noGrad;
        const std::int64_t all = (m_validation.size() + m_config.batch - 1) / m_config.batch;
        // A separate stream from training's (seed + 1), the same one at every validation.
        BatchLoader loader(m_validation, m_validation.epochOrder(m_config.seed + 1, 0),
                           m_config.batch,
                           std::min<std::int64_t>(all, m_config.effectiveMaxBatches() + 1),
                           m_config.seed + 1, 0, m_config.workers, m_config.queueDepth);
        double sum = 0;
        int count = 0;
        while (auto batch = loader.next()) {
            m_feedback.throwIfCanceled();
            if (batch->items < 2)
                continue; // NT-Xent of a single pair has no negatives
            sum += m_model->loss(*batch, m_device).item<double>();
            ++count;
            loader.recycle(std::move(batch));
        }
        m_model->train(true);
        if (count == 0)
            return std::nullopt;
        return sum / count;
    }

    void save(const fs::path& file, int epochsDone)
    {
        detail::CheckpointData data;
        data.info.config = m_config;
        data.info.epoch = epochsDone;
        data.info.step = m_step;
        data.info.hasHandNetwork = m_model->hasHand();
        data.info.trainLoss = m_trainLoss;
        data.info.validationLoss = m_validationLoss;
        data.object = detail::moduleState(*m_model->object());
        if (m_model->hasHand())
            data.hand = detail::moduleState(*m_model->hand());
        data.optimizer = detail::optimizerState(*m_optimizer);
        data.rngCpu = at::detail::getDefaultCPUGenerator().get_state();
        if (m_device.is_cuda())
            data.rngCuda = at::globalContext().defaultGenerator(m_device).get_state();
        detail::writeCheckpoint(file, data);
    }

    std::string describe(const EpochSummary& s) const
    {
        std::string text =
            core::str("epoch ", s.epoch + 1, "/", m_config.epochs, ": loss ", s.trainLoss);
        if (s.validationLoss)
            text += core::str(", validation ", *s.validationLoss);
        return text + core::str(", ", std::lround(s.imagesPerSecond), " img/s, ",
                                core::formatDuration(s.seconds));
    }

    TrainConfig m_config;
    fs::path m_out;
    TrainingObserver& m_observer;
    core::Feedback& m_feedback;
    torch::Device m_device;
    std::shared_ptr<StripCache> m_cache;
    StatesDataset m_train;
    StatesDataset m_validation;
    std::unique_ptr<detail::StateModel> m_model;
    std::unique_ptr<torch::optim::Adam> m_optimizer;
    int m_epoch = 0;
    std::int64_t m_step = 0;
    int m_nextSlot = 0;
    std::vector<double> m_trainLoss;
    std::vector<double> m_validationLoss;
    TrainResult m_result;
};

} // namespace

double measureTrainingStepRate(const TrainConfig& config, int steps)
{
    config.validate();
    configureRuntime(config.threads);
    const torch::Device device = pickDevice(config);
    torch::manual_seed(config.seed);
    detail::StateModel model(config);
    model.to(device);
    model.train(true);
    torch::optim::Adam adam(model.parameters(), torch::optim::AdamOptions(config.lr));
    Batch batch(batchLayout(config.method), config.batch, config.imageSize);
    const torch::Tensor random = torch::randn({std::int64_t(batch.images.size())});
    std::memcpy(batch.images.data(), random.data_ptr<float>(), batch.images.size() * 4);
    std::fill(batch.pose.begin(), batch.pose.end(), 0.5f);
    auto step = [&] {
        adam.zero_grad();
        torch::Tensor loss = model.loss(batch, device);
        loss.backward();
        adam.step();
        loss.item<double>();
    };
    step();
    const auto start = Clock::now();
    for (int i = 0; i < steps; ++i)
        step();
    return double(batch.imageCount()) * steps / seconds(start);
}

TrainResult trainStates(const TrainConfig& config, const TrainData& data, const fs::path& out,
                        const std::optional<fs::path>& resume, TrainingObserver& observer,
                        core::Feedback& feedback)
{
    config.validate();
    configureRuntime(config.threads);
    if (out.has_parent_path())
        fs::create_directories(out.parent_path());
    Run run(config, data, out, observer, feedback);
    if (resume)
        run.resume(*resume);
    return run.run();
}

} // namespace hp::ml
