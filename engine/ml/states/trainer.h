// SPDX-License-Identifier: GPL-3.0-or-later
// Pretraining of state-sensitive features (reference.md §3): the five methods, their models and
// losses, Adam, the epoch and checkpoint schedule, and exact resumption.
#pragma once

#include "ml/base/trainingobserver.h"
#include "ml/states/statesconfig.h"
#include "ml/states/strips.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

struct EpochSummary {
    int epoch = 0; ///< 0-based
    double trainLoss = 0;
    std::optional<double> validationLoss;
    double seconds = 0;
    double imagesPerSecond = 0;
};

struct TrainData {
    std::vector<TrackStrip> train;
    std::vector<TrackStrip> validation; ///< may be empty: no validation loss
};

struct TrainResult {
    std::filesystem::path checkpoint; ///< the final file (--out)
    int epochs = 0;
    std::int64_t steps = 0;
    std::vector<EpochSummary> history; ///< the epochs trained by this call
    int resumedFromEpoch = 0;          ///< 0 when started fresh
};

/// Trains `config.method` on `data.train` and writes checkpoints for `out` (see
/// checkpoint.h): every effectiveCheckpointEvery() epochs a validation loss (when validation
/// data exists) and an interval file, every keepEvery epochs a snapshot, at the end `out`.
/// With `resume`, continues from that checkpoint: the model, the Adam state, the RNG state and
/// the epoch are restored and the remaining epochs give the same result as an uninterrupted
/// run; `config.epochs` may extend the run, the other fields must match the checkpoint's.
///
/// Reports "loss" and "img_per_s" each step and "epoch/loss" (and "val/loss") each epoch to
/// `observer`. Blocking; polls `feedback` once per batch (cancel keeps the last interval
/// checkpoint) and reports progress in steps. Throws core::InvalidArgument (config, no usable
/// tracks, CUDA unavailable), core::FileError (strips, --init, checkpoints), core::CanceledError.
TrainResult trainStates(const TrainConfig& config, const TrainData& data,
                        const std::filesystem::path& out,
                        const std::optional<std::filesystem::path>& resume,
                        TrainingObserver& observer, core::Feedback& feedback);

/// The pure compute rate of one method's training step, for benchmarks: forward, loss,
/// backward and Adam step of the same model on random tensors (no data loading), after one
/// warm-up step. Returns images per second (all views counted). Uses config.threads.
double measureTrainingStepRate(const TrainConfig& config, int steps);

} // namespace hp::ml
