// SPDX-License-Identifier: GPL-3.0-or-later
// What an ACP or GUN-71 checkpoint file says about itself, torch-free (for the CLI and GUI).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hp::ml {

enum class CheckpointKind {
    Acp,   ///< the two-head ACP network (train acp)
    Grasp, ///< the GUN-71 classifier (train grasp)
};

std::string_view checkpointKindName(CheckpointKind kind) noexcept; ///< "acp", "grasp"

struct ModelCheckpointInfo {
    CheckpointKind kind = CheckpointKind::Acp;
    std::string config;     ///< the training configuration as JSON text
    int epoch = 0;          ///< completed epochs
    std::int64_t step = 0;  ///< optimiser steps taken
    bool resumable = false; ///< holds the optimiser state (the final file and .resume files)
};

/// Reads a checkpoint written by trainAcp() or trainGraspClassifier() (a torch.save-format
/// file Python's torch.load also reads). Throws core::FileError naming the file when it is
/// not one (a plain torchvision state dict included).
ModelCheckpointInfo readModelCheckpointInfo(const std::filesystem::path& file);

/// The files a run with `--out OUT` writes besides OUT: model-only snapshots every N epochs
/// (`OUT-stem.epoch-N.ext`) and the full training state for --resume (`OUT-stem.resume.ext`,
/// replaced at each snapshot, removed when the run completes).
std::filesystem::path snapshotPath(const std::filesystem::path& out, int epoch);
std::filesystem::path resumePath(const std::filesystem::path& out);

} // namespace hp::ml
