// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/base/detail/plateau.h"

#include <algorithm>

namespace hp::ml::detail {

bool PlateauScheduler::step(double metric, torch::optim::Optimizer& optimizer)
{
    if (metric < m_best * (1 - m_options.threshold)) {
        m_best = metric;
        m_bad = 0;
    } else {
        ++m_bad;
    }
    if (m_cooldownLeft > 0) {
        --m_cooldownLeft;
        m_bad = 0;
    }
    if (m_bad <= m_options.patience)
        return false;
    bool changed = false;
    for (auto& group : optimizer.param_groups()) {
        const double old = group.options().get_lr();
        const double lowered = std::max(old * m_options.factor, m_options.minLr);
        if (old - lowered > 1e-8) {
            group.options().set_lr(lowered);
            changed = true;
        }
    }
    m_cooldownLeft = m_options.cooldown;
    m_bad = 0;
    return changed;
}

torch::Tensor PlateauScheduler::state() const
{
    return torch::tensor({m_best, double(m_bad), double(m_cooldownLeft)}, torch::kDouble);
}

void PlateauScheduler::setState(const torch::Tensor& state)
{
    if (state.numel() != 3)
        return;
    const torch::Tensor s = state.to(torch::kDouble).contiguous();
    m_best = s[0].item<double>();
    m_bad = int(s[1].item<double>());
    m_cooldownLeft = int(s[2].item<double>());
}

double learningRate(torch::optim::Optimizer& optimizer)
{
    return optimizer.param_groups().empty() ? 0.0 : optimizer.param_groups()[0].options().get_lr();
}

} // namespace hp::ml::detail
