// SPDX-License-Identifier: GPL-3.0-or-later
// State-feature checkpoints: a torch.save-compatible file (Python's torch.load reads it) with
// the networks, the optimiser, the epoch, the RNG state and the training config.
#pragma once

#include "ml/states/statesconfig.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hp::ml {

/// What a checkpoint says about itself, without loading the networks.
struct CheckpointInfo {
    TrainConfig config;
    int epoch = 0;                      ///< completed epochs
    std::int64_t step = 0;              ///< optimiser steps taken
    bool hasHandNetwork = false;        ///< TSC+OHC: the hand network φ_h is included
    std::vector<double> trainLoss;      ///< mean training loss of each completed epoch
    std::vector<double> validationLoss; ///< per epoch; NaN where none was computed
};

/// Reads the header part of a checkpoint written by trainStates(). Throws core::FileError when
/// it is not one (a bare torchvision state dict included: use inspectResNetWeights for those).
CheckpointInfo readCheckpointInfo(const std::filesystem::path& file);

/// True when `file` decodes as a state-feature checkpoint (any error: false).
bool isStatesCheckpoint(const std::filesystem::path& file) noexcept;

/// The files a run with `--out OUT` writes: two interval files it alternates between (so a
/// crash or cancel loses at most one interval), snapshots every keepEvery epochs, and OUT.
std::filesystem::path intervalCheckpointPath(const std::filesystem::path& out, int slot);
std::filesystem::path snapshotCheckpointPath(const std::filesystem::path& out, int epoch);

/// The most advanced readable checkpoint among OUT and its two interval files, for --resume;
/// nullopt when there is none.
std::optional<std::filesystem::path> latestCheckpoint(const std::filesystem::path& out);

} // namespace hp::ml
