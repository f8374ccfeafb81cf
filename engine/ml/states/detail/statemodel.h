// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/models/detail/torchfile.h"
#include "ml/states/dataset.h"
#include "ml/states/detail/heads.h"
#include "ml/states/statesconfig.h"

#include <torch/torch.h>

namespace hp::ml::detail {

/// The networks of one method and its loss (reference.md §3.4-§3.8):
///   tsc, simclr, simclr+tcn: SimCLRLayer, NT-Xent(f(φ(v1)), f(φ(v2)));
///   tcn: SimCLRLayer, triplet on the projections of anchor, positive, negative;
///   tsc+ohc: object net (φ_o, f_o, f_h) and hand net (φ_h + pose, g_h),
///            L = 0.5·NT-Xent(f_o φ_o(o), f_o φ_o(o')) + 0.5·NT-Xent(f_h φ_o(o_oh), g_h(h, pose)).
/// Each view goes through the network in its own forward call, as in the reference, so batch
/// norm sees one view per batch.
class StateModel {
public:
    explicit StateModel(const TrainConfig& config);

    /// Both networks' parameters ("object." / "hand." prefixed names), in a fixed order.
    std::vector<torch::Tensor> parameters();
    void train(bool on);
    void to(torch::Device device);
    /// The loss of `batch` (0-d tensor on `device`).
    torch::Tensor loss(const Batch& batch, torch::Device device);
    /// Loads torchvision weights into every trunk.
    void loadTrunkWeights(const std::filesystem::path& file);

    ProjectionNet& object() noexcept { return m_object; }
    HandPoseNet& hand() noexcept { return m_hand; }
    bool hasHand() const noexcept { return !m_hand.is_empty(); }

private:
    StatesMethod m_method;
    ProjectionNet m_object{nullptr};
    HandPoseNet m_hand{nullptr};
};

} // namespace hp::ml::detail
