// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpbatch.h"
#include "ml/acp/detail/acplosses.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/graspmodel.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/detail/prefetcher.h"
#include "ml/base/detail/plateau.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"
#include "ml/states/samplerng.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::ml {
namespace {

constexpr std::uint64_t kValidationStream = ~std::uint64_t(0);

void require(bool ok, const char* option, const std::string& reason)
{
    if (!ok)
        throw core::InvalidArgument(option, reason);
}

/// The sample stream of epoch e's batches and the stream of its order (disjoint).
std::uint64_t sampleStream(int epoch)
{
    return (std::uint64_t(epoch) << 1) | 1;
}
std::uint64_t orderStream(int epoch)
{
    return std::uint64_t(epoch) << 1;
}

torch::Tensor historyTensor(const std::vector<double>& values)
{
    return torch::tensor(values.empty() ? std::vector<double>{} : values, torch::kDouble);
}

std::vector<double> doubles(const torch::Tensor& t)
{
    const torch::Tensor c = t.to(torch::kDouble).contiguous();
    return {c.data_ptr<double>(), c.data_ptr<double>() + c.numel()};
}

/// The trainer's mutable state, so checkpoints and resume see one place.
class AcpTrainer {
public:
    AcpTrainer(const AcpTrainConfig& config, const AcpDataset& train, const AcpDataset& validation,
               TrainingObserver& observer, core::Feedback& feedback)
        : m_config(config)
        , m_train(train)
        , m_validation(validation)
        , m_observer(observer)
        , m_feedback(feedback)
        , m_device(detail::parseDevice(config.device))
        , m_model(config.backbone)
        , m_plateau({0.1, 3, 0.005, 0, 1e-5})
    {
        if (!config.init.empty())
            detail::loadResNetWeights(*m_model->encoder(), config.init);
        m_model->to(m_device);
        m_optimizer = std::make_unique<torch::optim::Adam>(
            m_model->parameters(),
            torch::optim::AdamOptions(config.lr).weight_decay(config.weightDecay));
        if (!config.graspModel.empty() && config.sampling.useHands)
            m_grasp = detail::loadGraspNet(config.graspModel, m_device);
        else if (!config.sampling.useHands)
            feedback.message(core::LogLevel::Info, "--no-hand: no hand patches, so the grasp "
                                                   "head is not trained");
        else
            feedback.message(core::LogLevel::Warning,
                             "no --grasp-model: training the ROI head only (the grasp head "
                             "stays untrained; `handprobe train grasp` makes one)");
    }

    bool graspOn() const { return !m_grasp.is_empty(); }

    void resume(const fs::path& file)
    {
        const detail::ModelCheckpoint ckpt =
            detail::readResumeCheckpoint(file, CheckpointKind::Acp, m_config.epochs);
        const AcpTrainConfig saved = AcpTrainConfig::fromJson(ckpt.info.config);
        if (saved.backbone != m_config.backbone)
            throw core::FileError(file, core::str("was trained with ", resnetName(saved.backbone),
                                                  ", not ", resnetName(m_config.backbone)));
        detail::loadModuleState(*m_model, ckpt.model, file);
        detail::loadOptimizerState(*m_optimizer, ckpt.optimizer, file);
        if (auto counts = ckpt.stateTensor("grasp_counts"))
            m_counts.setCounts(*counts);
        if (auto plateau = ckpt.stateTensor("plateau"))
            m_plateau.setState(*plateau);
        if (auto history = ckpt.stateTensor("epoch_loss"))
            m_history = doubles(*history);
        m_epoch = ckpt.info.epoch;
        m_step = ckpt.info.step;
        m_resumedFrom = m_epoch;
    }

    AcpTrainResult run(const fs::path& out)
    {
        const int epochs = m_config.epochs;
        const std::int64_t totalSteps = std::int64_t(epochs) * m_config.itersPerEpoch;
        m_feedback.setStage("train ACP");
        const auto start = std::chrono::steady_clock::now();
        std::int64_t images = 0;
        AcpTrainResult result;
        result.resumedFromEpoch = m_resumedFrom;
        for (; m_epoch < epochs; ++m_epoch) {
            const double loss = trainEpoch(totalSteps, images, start);
            m_history.push_back(loss);
            result.epochLoss.push_back(loss);
            m_plateau.step(loss, *m_optimizer);
            const double epochDone = m_epoch + 1;
            m_observer.onMetric("epoch/loss", m_step, epochDone, loss);
            m_observer.onMetric("lr", m_step, epochDone, detail::learningRate(*m_optimizer));
            if (!m_validation.empty() && m_config.validationEvery > 0 &&
                (m_epoch + 1) % m_config.validationEvery == 0)
                validate();
            if (m_config.checkpointEvery > 0 && (m_epoch + 1) % m_config.checkpointEvery == 0 &&
                m_epoch + 1 < epochs) {
                save(snapshotPath(out, m_epoch + 1), m_epoch + 1, false);
                save(resumePath(out), m_epoch + 1, true);
                m_observer.onCheckpoint(snapshotPath(out, m_epoch + 1), m_epoch + 1, false);
            }
        }
        save(out, m_epoch, true);
        std::error_code ec;
        fs::remove(resumePath(out), ec);
        m_observer.onCheckpoint(out, m_epoch, true);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        result.checkpoint = out;
        result.epochs = m_epoch;
        result.steps = m_step;
        result.graspTrained = graspOn();
        result.imagesPerSecond = seconds > 0 ? double(images) / seconds : 0;
        return result;
    }

private:
    double trainEpoch(std::int64_t totalSteps, std::int64_t& images,
                      std::chrono::steady_clock::time_point start)
    {
        const int iters = m_config.itersPerEpoch;
        const int batchSize = m_config.batch;
        SampleRng orderRng(m_config.seed, orderStream(m_epoch), 0);
        const std::vector<std::int64_t> order =
            m_train.balancedOrder(std::int64_t(iters) * batchSize, orderRng);
        detail::Prefetcher<detail::AcpBatch> loader(iters, 2, [&](std::int64_t i) {
            const std::span<const std::int64_t> items(order.data() + i * batchSize,
                                                      std::size_t(batchSize));
            return detail::buildAcpBatch(m_train, items, m_config.sampling, true, m_config.seed,
                                         sampleStream(m_epoch), i * batchSize);
        });
        m_model->train();
        double sum = 0;
        for (int i = 0; i < iters; ++i) {
            m_feedback.throwIfCanceled();
            std::optional<detail::AcpBatch> batch = loader.next();
            const torch::Tensor input = batch->input.to(m_device);
            const torch::Tensor target = batch->target.to(m_device);
            const detail::AcpOutput out = m_model->forward(input);
            const torch::Tensor roi = detail::roiLoss(out.roi, target);
            torch::Tensor grasp = torch::zeros({}, roi.options());
            if (graspOn() && batch->hands.size(0) > 0) {
                detail::GraspTargets targets;
                {
                    torch::NoGradGuard noGrad;
                    targets = detail::graspTargets(m_grasp->classify(batch->hands.to(m_device)));
                }
                const torch::Tensor weights = m_counts.update(targets.top1);
                grasp = detail::graspLoss(out.grasp.index_select(0, batch->handIndex.to(m_device)),
                                          targets.labels, targets.mask, weights);
            }
            const torch::Tensor loss = roi + detail::kGraspLossWeight * grasp;
            m_optimizer->zero_grad();
            loss.backward();
            m_optimizer->step();
            ++m_step;
            images += batchSize;
            const double value = loss.item<double>();
            if (!std::isfinite(value))
                throw core::Error(core::str("ACP training diverged: the loss is ", value,
                                            " at step ", m_step, " (try a lower --lr)"));
            sum += value;
            const double epochPos = m_epoch + double(i + 1) / iters;
            m_observer.onMetric("loss", m_step, epochPos, value);
            m_observer.onMetric("loss/roi", m_step, epochPos, roi.item<double>());
            if (graspOn())
                m_observer.onMetric("loss/grasp", m_step, epochPos, grasp.item<double>());
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (seconds > 0)
                m_observer.onMetric("img_per_s", m_step, epochPos, double(images) / seconds);
            m_feedback.setProgress(double(m_step), double(totalSteps), "steps");
        }
        return sum / iters;
    }

    void validate()
    {
        SampleRng drawRng(0, kValidationStream - 1, 0);
        const std::vector<std::int64_t> items =
            m_validation.uniformDraw(m_config.validationItems, drawRng);
        const int batchSize = m_config.batch;
        const std::int64_t batches = (std::int64_t(items.size()) + batchSize - 1) / batchSize;
        detail::Prefetcher<detail::AcpBatch> loader(batches, 2, [&](std::int64_t i) {
            const std::size_t first = std::size_t(i * batchSize);
            const std::size_t n =
                std::min<std::size_t>(std::size_t(batchSize), items.size() - first);
            return detail::buildAcpBatch(m_validation, {items.data() + first, n}, m_config.sampling,
                                         false, 0, kValidationStream, std::int64_t(first));
        });
        m_model->eval();
        torch::NoGradGuard noGrad;
        double sum = 0;
        std::int64_t n = 0;
        while (std::optional<detail::AcpBatch> batch = loader.next()) {
            m_feedback.throwIfCanceled();
            const torch::Tensor logits = m_model->roiLogits(batch->input.to(m_device));
            const std::int64_t b = batch->input.size(0);
            sum += detail::roiLoss(logits, batch->target.to(m_device)).item<double>() * double(b);
            n += b;
        }
        m_model->train();
        if (n > 0)
            m_observer.onMetric("val/loss_roi", m_step, m_epoch + 1, sum / double(n));
    }

    void save(const fs::path& file, int epochsDone, bool full)
    {
        json config = json::parse(m_config.toJson());
        config["grasp_trained"] = graspOn();
        detail::writeTrainingCheckpoint(file, CheckpointKind::Acp, config.dump(), epochsDone,
                                        m_step, *m_model,
                                        {{"grasp_counts", m_counts.counts()},
                                         {"plateau", m_plateau.state()},
                                         {"epoch_loss", historyTensor(m_history)}},
                                        full ? m_optimizer.get() : nullptr);
    }

    const AcpTrainConfig& m_config;
    const AcpDataset& m_train;
    const AcpDataset& m_validation;
    TrainingObserver& m_observer;
    core::Feedback& m_feedback;
    torch::Device m_device;
    detail::AcpNet m_model;
    std::unique_ptr<torch::optim::Adam> m_optimizer;
    detail::GraspNet m_grasp{nullptr};
    detail::GraspClassWeights m_counts;
    detail::PlateauScheduler m_plateau;
    std::vector<double> m_history;
    int m_epoch = 0;
    std::int64_t m_step = 0;
    int m_resumedFrom = 0;
};

} // namespace

void AcpTrainConfig::validate() const
{
    require(epochs >= 1 && epochs <= 100000, "--epochs",
            core::str("must be 1..100000, not ", epochs));
    require(itersPerEpoch >= 1 && itersPerEpoch <= 1000000, "--iters-per-epoch",
            core::str("must be 1..1000000, not ", itersPerEpoch));
    require(batch >= 1 && batch <= 4096, "--batch", core::str("must be 1..4096, not ", batch));
    require(std::isfinite(lr) && lr > 0 && lr < 1, "--lr",
            core::str("must be in (0, 1), not ", lr));
    require(std::isfinite(weightDecay) && weightDecay >= 0, "--weight-decay", "must be 0 or more");
    require(threads >= 0 && threads <= 1024, "--threads", "must be 0..1024");
    require(checkpointEvery >= 0, "--checkpoint-every", "must be 0 or more");
    require(validationEvery >= 0, "--validation-every", "must be 0 or more");
    require(validationItems >= 0 && validationItems <= 10000000, "--validation-items",
            "must be 0..10000000");
}

std::string AcpTrainConfig::toJson() const
{
    const AcpSamplingOptions& s = sampling;
    json j{{"backbone", std::string(resnetName(backbone))},
           {"epochs", epochs},
           {"iters_per_epoch", itersPerEpoch},
           {"batch", batch},
           {"lr", lr},
           {"weight_decay", weightDecay},
           {"seed", seed},
           {"device", device},
           {"threads", threads},
           {"init", init},
           {"grasp_model", graspModel},
           {"context", std::string(contextLayoutName(s.context))},
           {"hand_hiding", s.hideHand},
           {"objects", s.useObjects},
           {"hands", s.useHands},
           {"motion_blur", s.motionBlur},
           {"flip", s.flip},
           {"contact_filter", contactFilter},
           {"checkpoint_every", checkpointEvery},
           {"validation_every", validationEvery},
           {"validation_items", validationItems}};
    return j.dump();
}

AcpTrainConfig AcpTrainConfig::fromJson(std::string_view text)
{
    AcpTrainConfig c;
    try {
        const json j = json::parse(text);
        if (!j.is_object())
            throw core::InvalidArgument("config", "not a JSON object");
        c.backbone = parseResNetDepth(j.value("backbone", std::string("resnet50")), "backbone");
        c.epochs = j.value("epochs", c.epochs);
        c.itersPerEpoch = j.value("iters_per_epoch", c.itersPerEpoch);
        c.batch = j.value("batch", c.batch);
        c.lr = j.value("lr", c.lr);
        c.weightDecay = j.value("weight_decay", c.weightDecay);
        c.seed = j.value("seed", c.seed);
        c.device = j.value("device", c.device);
        c.threads = j.value("threads", c.threads);
        c.init = j.value("init", c.init);
        c.graspModel = j.value("grasp_model", c.graspModel);
        c.sampling.context = parseContextLayout(j.value("context", std::string("bottom-centre")));
        c.sampling.hideHand = j.value("hand_hiding", true);
        c.sampling.useObjects = j.value("objects", true);
        c.sampling.useHands = j.value("hands", true);
        c.sampling.motionBlur = j.value("motion_blur", true);
        c.sampling.flip = j.value("flip", true);
        c.contactFilter = j.value("contact_filter", true);
        c.checkpointEvery = j.value("checkpoint_every", c.checkpointEvery);
        c.validationEvery = j.value("validation_every", c.validationEvery);
        c.validationItems = j.value("validation_items", c.validationItems);
    } catch (const json::exception& e) {
        throw core::InvalidArgument("config", core::str("bad ACP training config: ", e.what()));
    }
    c.validate();
    return c;
}

AcpTrainResult trainAcp(const AcpTrainConfig& config, const AcpDataset& train,
                        const AcpDataset& validation, const fs::path& out,
                        const std::optional<fs::path>& resume, TrainingObserver& observer,
                        core::Feedback& feedback)
{
    config.validate();
    if (train.empty())
        throw core::InvalidArgument("training data", "no frame with a contact hand to train on");
    configureRuntime(config.threads);
    torch::manual_seed(config.seed);
    feedback.message(core::LogLevel::Info,
                     core::str("ACP: ", train.size(), " training frames from ",
                               train.participants().size(), " participants, ", validation.size(),
                               " validation frames; ", describeRuntime(runtimeInfo())));
    AcpTrainer trainer(config, train, validation, observer, feedback);
    if (resume)
        trainer.resume(*resume);
    return trainer.run(out);
}

} // namespace hp::ml
