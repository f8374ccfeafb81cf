// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/models/resnet.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace hp::ml {

/// The pretraining methods of reference.md §3: TSC (§3.4), TSC+OHC (§3.5), and the SimCLR
/// (§3.6), TCN (§3.7) and SimCLR+TCN (§3.8) baselines.
enum class StatesMethod { Tsc, TscOhc, SimClr, Tcn, SimClrTcn };

/// "tsc", "tsc+ohc", "simclr", "tcn", "simclr+tcn".
std::string_view methodName(StatesMethod method) noexcept;
/// Parses a method name; throws core::InvalidArgument naming `what`.
StatesMethod parseStatesMethod(std::string_view text, std::string_view what = "--method");

/// Everything that defines a training run (stored in the checkpoint and the job row).
/// Defaults are the reference's (§3.1): Adam lr 1e-4, batch 256, 200 epochs, 128 px.
struct TrainConfig {
    StatesMethod method = StatesMethod::Tsc;
    ResNetDepth depth = ResNetDepth::ResNet18;
    int epochs = 200;
    int batch = 256;
    int imageSize = 128;
    double lr = 1e-4;
    std::uint64_t seed = 0;
    std::string device = "cpu"; ///< "cpu" or "cuda"
    int threads = 0;            ///< LibTorch intra-op threads (0: all cores)
    int workers = 1;            ///< loader threads building batches ahead of the step
    int queueDepth = 2;         ///< batches built ahead at most
    std::string init;           ///< torchvision ResNet state dict for every trunk (empty: random)
    /// An epoch stops after batch index `maxBatches` (num_batches: 512, TCN 1024; §3.1).
    int maxBatches = 0;      ///< 0: the method's default
    int checkpointEvery = 0; ///< epochs between validation + checkpoint (0: 10, TCN 1)
    int keepEvery = 50;      ///< epochs between kept snapshots (checkpoint_{e}.pth)
    std::size_t cacheBytes = std::size_t(512) << 20; ///< decoded-strip cache

    int effectiveMaxBatches() const noexcept;
    int effectiveCheckpointEvery() const noexcept;
    /// Throws core::InvalidArgument naming the option ("--batch", ...) when out of range.
    void validate() const;
    /// JSON object with every field (for checkpoints, job rows and re-runs).
    std::string toJson() const;
    /// Parses toJson()'s output; unknown keys are ignored, missing ones keep their defaults.
    /// Throws core::InvalidArgument on malformed JSON or bad values.
    static TrainConfig fromJson(std::string_view json);
};

} // namespace hp::ml
