// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/linearprobe.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/base/detail/plateau.h"
#include "ml/base/runtime.h"
#include "ml/states/samplerng.h"
#include "ml/states/samplers.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>

namespace hp::ml {
namespace {

constexpr std::array<std::string_view, 7> kNovelTrain{"fridge", "drawer", "jar",  "egg",
                                                      "carrot", "potato", "knife"};
constexpr std::array<std::string_view, 6> kNovelEval{"cupboard", "microwave/oven", "onion",
                                                     "bottle",   "spoon",          "fork"};
constexpr std::uint64_t kSelectStream = 0x73656c656374ull; // "select"
constexpr std::uint64_t kShuffleStream = 0x73687566ull;    // "shuf"

/// pandas sample(frac): n = round(frac · len) rows without replacement.
std::vector<std::int64_t> subsample(std::vector<std::int64_t> rows, double fraction, SampleRng& rng)
{
    const auto n = std::int64_t(std::nearbyint(fraction * double(rows.size())));
    if (n >= std::int64_t(rows.size()))
        return rows;
    const auto order = shuffledOrder(std::int64_t(rows.size()), rng);
    std::vector<std::int64_t> out;
    for (std::int64_t i = 0; i < n; ++i)
        out.push_back(rows[std::size_t(order[std::size_t(i)])]);
    std::sort(out.begin(), out.end());
    return out;
}

/// Sigmoid scores of every sample in `subset` (N x 10, row-major, double for the metric).
std::vector<double> scoresOf(torch::nn::Linear& classifier, const torch::Tensor& x)
{
    torch::NoGradGuard noGrad;
    const torch::Tensor p = torch::sigmoid(classifier->forward(x)).to(torch::kDouble).contiguous();
    return std::vector<double>(p.data_ptr<double>(), p.data_ptr<double>() + p.numel());
}

core::StatesApResult meanOf(const std::vector<core::StatesApResult>& runs)
{
    core::StatesApResult mean;
    if (runs.empty())
        return mean;
    for (std::size_t k = 0; k < core::kObjectStateCount; ++k) {
        double sum = 0;
        int n = 0;
        for (const auto& r : runs)
            if (r.states[k].ap) {
                sum += *r.states[k].ap;
                ++n;
            }
        mean.states[k].positives = runs.front().states[k].positives;
        mean.states[k].negatives = runs.front().states[k].negatives;
        if (n > 0)
            mean.states[k].ap = sum / n;
    }
    double sum = 0;
    int n = 0;
    for (const auto& r : runs)
        if (r.mAP) {
            sum += *r.mAP;
            ++n;
        }
    if (n > 0)
        mean.mAP = sum / n;
    return mean;
}

struct SplitData {
    torch::Tensor x; ///< N x dim
    std::vector<core::StateSet> labels;
    std::vector<std::int64_t> samples; ///< indices into the given samples
};

} // namespace

ProbeSetting parseProbeSetting(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    if (t == "all")
        return ProbeSetting::All;
    if (t == "novel")
        return ProbeSetting::Novel;
    throw core::InvalidArgument(std::string(what), "must be all or novel");
}

std::string_view probeSettingName(ProbeSetting setting) noexcept
{
    return setting == ProbeSetting::Novel ? "novel" : "all";
}

bool probeUsesObject(ProbeSetting setting, ProbeSplit split, std::string_view object) noexcept
{
    if (setting == ProbeSetting::All)
        return true;
    if (split == ProbeSplit::Train)
        return std::find(kNovelTrain.begin(), kNovelTrain.end(), object) != kNovelTrain.end();
    return std::find(kNovelEval.begin(), kNovelEval.end(), object) != kNovelEval.end();
}

std::vector<ProbeExample> selectProbeExamples(std::span<const ProbeSample> train, double percent,
                                              std::uint64_t seed, bool sampleOpposite)
{
    if (!(percent > 0 && percent <= 100))
        throw core::InvalidArgument("--percent", "must be in (0, 100]");
    std::vector<ProbeExample> out;
    for (int k = 0; k < int(core::kObjectStateCount); ++k) {
        const auto state = core::ObjectState(k);
        const core::StateSet bit = core::stateBit(state);
        const core::StateSet opposite = core::stateBit(core::oppositeState(state));
        std::vector<std::int64_t> positives, negatives;
        for (std::size_t i = 0; i < train.size(); ++i) {
            const core::StateSet s = train[i].states;
            if (s & bit)
                positives.push_back(std::int64_t(i));
            if (sampleOpposite ? (s & opposite) != 0 : (s & bit) == 0)
                negatives.push_back(std::int64_t(i));
        }
        SampleRng rng(seed ^ kSelectStream, std::uint64_t(k));
        for (std::int64_t i : subsample(positives, percent / 100.0, rng))
            out.push_back({i, k, true});
        for (std::int64_t i : subsample(negatives, percent / 100.0, rng))
            out.push_back({i, k, false});
    }
    return out;
}

ProbeResult runLinearProbe(std::span<const float> features, int dim,
                           std::span<const ProbeSample> samples, const ProbeConfig& config,
                           core::Feedback& feedback)
{
    if (dim < 1 || features.size() % std::size_t(dim) != 0)
        throw core::InvalidArgument("features", "size is not a multiple of the dimension");
    if (config.runs < 1 || config.epochs < 1 || config.batch < 1)
        throw core::InvalidArgument("--runs", "runs, epochs and batch must be >= 1");
    configureRuntime(config.threads);
    const std::int64_t rows = std::int64_t(features.size()) / dim;
    const torch::Tensor all =
        torch::from_blob(const_cast<float*>(features.data()), {rows, dim}, torch::kFloat);

    auto collect = [&](ProbeSplit split) {
        SplitData d;
        std::vector<std::int64_t> featureRows;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const ProbeSample& s = samples[i];
            if (s.split != split || !probeUsesObject(config.setting, split, s.object))
                continue;
            if (s.featureRow < 0 || s.featureRow >= rows)
                throw core::InvalidArgument("features", core::str("sample ", i, " points at row ",
                                                                  s.featureRow, " of ", rows));
            featureRows.push_back(s.featureRow);
            d.labels.push_back(s.states);
            d.samples.push_back(std::int64_t(i));
        }
        d.x = all.index_select(0, torch::tensor(featureRows, torch::kLong)).clone();
        return d;
    };
    const SplitData train = collect(ProbeSplit::Train);
    const SplitData validation = collect(ProbeSplit::Validation);
    const SplitData test = collect(ProbeSplit::Test);
    for (const auto& [d, name] : {std::pair{&train, "train"}, std::pair{&test, "test"}})
        if (d->labels.empty())
            throw core::InvalidArgument("labels",
                                        core::str("no ", name, " samples for the '",
                                                  probeSettingName(config.setting), "' setting"));
    std::vector<ProbeSample> trainSamples;
    for (std::int64_t i : train.samples)
        trainSamples.push_back(samples[std::size_t(i)]);

    ProbeResult result;
    result.trainSamples = std::int64_t(train.labels.size());
    result.validationSamples = std::int64_t(validation.labels.size());
    result.testSamples = std::int64_t(test.labels.size());
    const int totalEpochs = config.runs * config.epochs;
    for (int run = 0; run < config.runs; ++run) {
        const std::uint64_t seed = config.firstSeed + std::uint64_t(run);
        const std::vector<ProbeExample> examples =
            selectProbeExamples(trainSamples, config.percent, seed, config.sampleOpposite);
        if (examples.empty())
            throw core::InvalidArgument("labels", "the training split has no usable example");
        std::vector<std::int64_t> exampleRows, exampleStates;
        std::vector<float> exampleTargets;
        for (const auto& e : examples) {
            exampleRows.push_back(e.sample);
            exampleStates.push_back(e.state);
            exampleTargets.push_back(e.positive ? 1.0f : 0.0f);
        }
        const torch::Tensor rowsT = torch::tensor(exampleRows, torch::kLong);
        const torch::Tensor statesT = torch::tensor(exampleStates, torch::kLong);
        const torch::Tensor targetsT = torch::tensor(exampleTargets, torch::kFloat);

        torch::manual_seed(seed);
        torch::nn::Linear classifier(dim, int(core::kObjectStateCount));
        torch::optim::AdamW adamw(
            classifier->parameters(),
            torch::optim::AdamWOptions(config.lr).weight_decay(config.weightDecay));
        detail::PlateauScheduler plateau({0.1, 10, 1e-3, 5, 1e-5});
        ProbeRun best;
        best.seed = seed;
        best.trainExamples = std::int64_t(examples.size());
        double bestMap = -1;
        for (int epoch = 0; epoch < config.epochs; ++epoch) {
            feedback.throwIfCanceled();
            classifier->train();
            SampleRng rng(seed ^ kShuffleStream, std::uint64_t(epoch));
            const auto order = shuffledOrder(std::int64_t(examples.size()), rng);
            const torch::Tensor orderT = torch::tensor(order, torch::kLong);
            double lossSum = 0;
            int batches = 0;
            for (std::int64_t first = 0; first < std::int64_t(order.size());
                 first += config.batch) {
                const torch::Tensor pick = orderT.slice(0, first, first + config.batch);
                const torch::Tensor x = train.x.index_select(0, rowsT.index_select(0, pick));
                const torch::Tensor k = statesT.index_select(0, pick);
                const torch::Tensor y = targetsT.index_select(0, pick);
                const torch::Tensor p =
                    torch::sigmoid(classifier->forward(x)).gather(1, k.unsqueeze(1)).squeeze(1);
                // Positives: -log(p + 1e-8); negatives: -log(1 - p + 1e-8); the batch mean
                // equals (n_pos·mean_pos + n_neg·mean_neg) / (n_pos + n_neg).
                const torch::Tensor loss =
                    -(y * torch::log(p + 1e-8) + (1 - y) * torch::log(1 - p + 1e-8)).mean();
                adamw.zero_grad();
                loss.backward();
                adamw.step();
                lossSum += loss.item<double>();
                ++batches;
            }
            plateau.step(lossSum / std::max(1, batches), adamw);
            classifier->eval();
            // Without validation samples the last epoch is taken (each epoch replaces it).
            const core::StatesApResult val =
                validation.labels.empty()
                    ? core::StatesApResult{}
                    : core::statesAveragePrecision(validation.labels,
                                                   scoresOf(classifier, validation.x));
            const double map = validation.labels.empty() ? double(epoch) : val.mAP.value_or(-1);
            if (map > bestMap) {
                bestMap = map;
                best.bestEpoch = epoch + 1;
                best.validation = val;
                best.test = core::statesAveragePrecision(test.labels, scoresOf(classifier, test.x));
            }
            feedback.setProgress(double(run * config.epochs + epoch + 1), double(totalEpochs),
                                 "epochs");
        }
        result.runs.push_back(best);
    }
    std::vector<core::StatesApResult> vals, tests;
    for (const auto& r : result.runs) {
        vals.push_back(r.validation);
        tests.push_back(r.test);
    }
    result.meanValidation = meanOf(vals);
    result.meanTest = meanOf(tests);
    return result;
}

} // namespace hp::ml
