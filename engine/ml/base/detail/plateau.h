// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <torch/torch.h>

#include <limits>

namespace hp::ml::detail {

/// torch.optim.lr_scheduler.ReduceLROnPlateau (mode 'min', threshold_mode 'rel'): an epoch
/// improves when metric < best·(1 - threshold); after more than `patience` epochs without
/// improvement every learning rate is multiplied by `factor` (not below `minLr`, and only when
/// the change exceeds eps = 1e-8), then `cooldown` epochs pass before counting again.
struct PlateauOptions {
    double factor = 0.1;
    int patience = 10;
    double threshold = 1e-4;
    int cooldown = 0;
    double minLr = 0;
};

class PlateauScheduler {
public:
    explicit PlateauScheduler(PlateauOptions options)
        : m_options(options)
    {
    }

    /// Feeds one epoch's metric; lowers the optimiser's learning rates when due. Returns true
    /// when it did.
    bool step(double metric, torch::optim::Optimizer& optimizer);

    /// The state for checkpoints: best, bad epochs, cooldown left.
    torch::Tensor state() const;
    /// Restores state(); ignores a tensor of the wrong size.
    void setState(const torch::Tensor& state);

private:
    PlateauOptions m_options;
    double m_best = std::numeric_limits<double>::infinity();
    int m_bad = 0;
    int m_cooldownLeft = 0;
};

/// The learning rate of the optimiser's first parameter group.
double learningRate(torch::optim::Optimizer& optimizer);

} // namespace hp::ml::detail
