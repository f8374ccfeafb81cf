// SPDX-License-Identifier: GPL-3.0-or-later
// The EPIC-STATES linear probe (reference.md §4.2-§4.3) on precomputed frozen features.
#pragma once

#include "core/eval/statesmetric.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

enum class ProbeSplit { Train, Validation, Test };
/// "all": every object; "novel" (configs/novel.yaml): train on fridge, drawer, jar, egg,
/// carrot, potato, knife and evaluate on cupboard, microwave/oven, onion, bottle, spoon, fork.
enum class ProbeSetting { All, Novel };
ProbeSetting parseProbeSetting(std::string_view text, std::string_view what = "--setting");
std::string_view probeSettingName(ProbeSetting setting) noexcept;
/// Whether an object category takes part in `split` under `setting`.
bool probeUsesObject(ProbeSetting setting, ProbeSplit split, std::string_view object) noexcept;

/// One labelled crop: a row of the annotation CSV, pointing at its feature row.
struct ProbeSample {
    std::int64_t featureRow = 0;
    std::string object;
    core::StateSet states = 0;
    ProbeSplit split = ProbeSplit::Train;
};

struct ProbeConfig {
    ProbeSetting setting = ProbeSetting::All;
    double percent = 100; ///< 100 or 12.5: share of positives and negatives per class
    int runs = 5;         ///< linear-probe seeds firstSeed .. firstSeed + runs - 1
    std::uint64_t firstSeed = 0;
    int epochs = 25;
    int batch = 256;
    double lr = 1e-3; ///< AdamW
    double weightDecay = 1e-3;
    bool sampleOpposite = true; ///< the paper's --sample_opposite: negatives carry opposite(k)
    int threads = 0;
};

/// One select_k training example: sample `sample` as a positive or negative of `state` only.
struct ProbeExample {
    std::int64_t sample = 0; ///< index into the training samples given
    int state = 0;
    bool positive = true;
};

/// `select_k` (§4.2): for each class k in sorted order, the positives (state set contains k)
/// and the negatives (contains opposite(k); without sampleOpposite: lacks k) each subsampled
/// to round(percent/100 · n) rows without replacement (seeded; pandas' stream is not
/// reproducible in C++, only the counts are). A row appears once per class it takes part in.
std::vector<ProbeExample> selectProbeExamples(std::span<const ProbeSample> train, double percent,
                                              std::uint64_t seed, bool sampleOpposite = true);

struct ProbeRun {
    std::uint64_t seed = 0;
    int bestEpoch = 0; ///< 1-based epoch with the best validation mAP
    std::int64_t trainExamples = 0;
    core::StatesApResult validation; ///< at the best epoch
    core::StatesApResult test;       ///< at the best epoch
};

struct ProbeResult {
    std::vector<ProbeRun> runs;
    core::StatesApResult meanValidation; ///< per-class AP and mAP averaged over the runs
    core::StatesApResult meanTest;
    std::int64_t trainSamples = 0;
    std::int64_t validationSamples = 0;
    std::int64_t testSamples = 0;
};

/// Runs the probe `config.runs` times: `Linear(dim, 10) -> Sigmoid` trained on the select_k
/// examples with AdamW and ReduceLROnPlateau on the train loss (factor 0.1, patience 10,
/// threshold 1e-3 relative, cooldown 5, min lr 1e-5) for `epochs` shuffled passes; each
/// example's loss is -log(p_k + 1e-8) (positive) or -log(1 - p_k + 1e-8) (negative) of its own
/// class, averaged over the batch. The epoch with the best validation mAP (§4.3 metric) gives
/// the reported validation and test APs.
///
/// `features` is rows x dim row-major; every sample's featureRow must be < rows. Samples of
/// objects the setting excludes from their split are ignored. Without validation samples (a
/// small synthetic world) the last epoch is reported. Throws core::InvalidArgument when the
/// train or test split is empty or a row is out of range. Blocking; polls `feedback` per
/// epoch.
ProbeResult runLinearProbe(std::span<const float> features, int dim,
                           std::span<const ProbeSample> samples, const ProbeConfig& config,
                           core::Feedback& feedback);

} // namespace hp::ml
