// SPDX-License-Identifier: GPL-3.0-or-later
// Copying named tensors (a torch.save'd state dict, a checkpoint's model) into a module.
#pragma once

#include "ml/models/detail/resnet.h"
#include "ml/models/detail/torchfile.h"

#include <torch/torch.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::ml::detail {

/// Every parameter then every buffer of `module` with its dotted torch name ("layer1.0.bn1.
/// running_mean"), the keys of Python's `module.state_dict()`. The tensors alias the module's.
NamedTensors moduleState(const torch::nn::Module& module);

struct LoadOptions {
    /// Module key `k` is looked up in the file as `filePrefix + k` ("network.trunk." ...).
    std::string filePrefix;
    /// File keys (after the prefix) starting with one of these may be left unused ("fc.").
    std::vector<std::string> ignoredKeys;
    /// Accept file keys that match nothing in the module (a fuller checkpoint).
    bool allowUnused = false;
};

/// Copies the tensors named like the module's parameters and buffers into them (no grad,
/// converting dtype, keeping the module's device). Strict: a missing key, a shape mismatch or
/// (unless allowed) an unused key throws core::FileError naming `source` and the key. BN
/// `num_batches_tracked` may be absent (files from torch < 0.4.1). Not thread-safe with a
/// concurrent forward on the same module.
void loadModuleState(torch::nn::Module& module, const NamedTensors& tensors,
                     const std::filesystem::path& source, const LoadOptions& options = {});

/// The optimiser's state (Adam's moments and step counts, ...) and each parameter group's
/// learning rate, as the bytes of a LibTorch archive, the form training checkpoints store it
/// in. Loading restores both, so a resumed schedule goes on where it stopped.
std::string optimizerState(const torch::optim::Optimizer& optimizer);
/// Loads bytes from optimizerState() into `optimizer`; throws core::FileError naming `source`
/// when they do not fit it (another optimiser, other parameters).
void loadOptimizerState(torch::optim::Optimizer& optimizer, std::string_view bytes,
                        const std::filesystem::path& source);

/// Loads a torchvision ResNet state dict file into `model` (fc.* is ignored when the model
/// has no classifier). Throws core::FileError.
void loadResNetWeights(ResNetImpl& model, const std::filesystem::path& file);

} // namespace hp::ml::detail
