// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/acp/acpcheckpoint.h"
#include "ml/models/detail/statedict.h"
#include "ml/models/detail/torchfile.h"

#include <torch/torch.h>

#include <optional>

namespace hp::ml::detail {

/// Everything in an ACP or GUN-71 checkpoint. Layout (a dict, as torch.save writes one):
///   format "handprobe-acp" | "handprobe-grasp", version 1, config (JSON text), epoch, step,
///   model {name: tensor} (the module's state_dict names), state {name: tensor} (training
///   state: counters, loss history), optimizer (uint8 tensor of a LibTorch archive; absent in
///   snapshots).
struct ModelCheckpoint {
    ModelCheckpointInfo info;
    NamedTensors model;
    NamedTensors state;
    std::string optimizer;

    /// The tensor `name` of `state`, or nullopt.
    std::optional<torch::Tensor> stateTensor(std::string_view name) const;
};

/// Writes atomically (temp file + rename); throws core::FileError.
void writeModelCheckpoint(const std::filesystem::path& file, const ModelCheckpoint& checkpoint);
/// Writes the checkpoint of a training run after `epoch` epochs and `step` steps: `model`'s
/// state dict, the run's `state` tensors and, when `optimizer` is given, its state (a resumable
/// file; snapshots pass nullptr). `config` is the run's configuration as JSON text. Throws like
/// writeModelCheckpoint().
void writeTrainingCheckpoint(const std::filesystem::path& file, CheckpointKind kind,
                             std::string config, int epoch, std::int64_t step,
                             const torch::nn::Module& model, NamedTensors state,
                             torch::optim::Optimizer* optimizer);
/// Reads a checkpoint of `kind`; throws core::FileError naming the file when it is not one.
ModelCheckpoint readModelCheckpoint(const std::filesystem::path& file, CheckpointKind kind);
/// Reads a checkpoint of `kind` to resume a run of `epochs` epochs from: throws
/// core::FileError for a model-only snapshot, and core::InvalidArgument("--epochs") when the
/// file has trained that many already (--epochs counts from the start of the run).
ModelCheckpoint readResumeCheckpoint(const std::filesystem::path& file, CheckpointKind kind,
                                     int epochs);

/// "cpu", "cuda", "cuda:1" -> a device; throws core::InvalidArgument("--device", ...) for
/// anything else and when CUDA is asked for but not available.
torch::Device parseDevice(std::string_view text);

} // namespace hp::ml::detail
