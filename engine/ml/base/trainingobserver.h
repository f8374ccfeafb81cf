// SPDX-License-Identifier: GPL-3.0-or-later
// The one interface through which every trainer (state features, ACP, GUN-71) reports its run:
// the CLI records it into the project's job rows, benches and tests read it directly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace hp::ml {

/// Receives a run's time series and checkpoints. Called on the training thread; an exception
/// stops training.
class TrainingObserver {
public:
    virtual ~TrainingObserver() = default;
    /// One value of `series` at optimiser step `step`, `epoch` fractional (completed epochs plus
    /// the share of the current one). Series every trainer reports: "loss" (each step),
    /// "epoch/loss" (each epoch's mean) and, with validation data, "val/loss" (states),
    /// "val/loss_roi" (ACP) or "val/mAP" (GUN-71). The states and ACP trainers add "img_per_s"
    /// (each step, over the epoch or run so far); ACP "loss/roi", "loss/grasp" and "lr";
    /// GUN-71 "loss/ce", "loss/ntxent" and "lr".
    virtual void onMetric(std::string_view series, std::int64_t step, double epoch, double value) {}
    /// A checkpoint was written after `epoch` epochs; `final` for the run's --out file.
    virtual void onCheckpoint(const std::filesystem::path& file, int epoch, bool final) {}
};

} // namespace hp::ml
