// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/models/detail/torchfile.h"
#include "ml/states/checkpoint.h"

#include <torch/torch.h>

namespace hp::ml::detail {

/// Everything in a checkpoint file. Layout (a dict, as torch.save writes one):
///   format "handprobe-states", version 1, method, config (JSON text), epoch, step,
///   object {name: tensor}, hand {name: tensor} (TSC+OHC), optimizer (uint8 tensor of a
///   LibTorch archive), rng_cpu (uint8), rng_cuda (uint8, when trained on CUDA),
///   train_loss / val_loss (float64 per epoch).
struct CheckpointData {
    CheckpointInfo info;
    NamedTensors object;
    NamedTensors hand;
    std::string optimizer;
    torch::Tensor rngCpu;
    torch::Tensor rngCuda;
};

/// Writes atomically (temp file + rename); throws core::FileError.
void writeCheckpoint(const std::filesystem::path& file, const CheckpointData& data);
/// Throws core::FileError naming the file when it is not a valid checkpoint.
CheckpointData readCheckpoint(const std::filesystem::path& file);

} // namespace hp::ml::detail
