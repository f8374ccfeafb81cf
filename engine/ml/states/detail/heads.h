// SPDX-License-Identifier: GPL-3.0-or-later
// The networks of the state-sensitive feature methods (reference.md §3.1, §3.5): the
// FeatureExtractor (ResNet trunk + 512->512 head), the projections the losses act on, and the
// hand network of TSC+OHC with its positional-encoding branch.
#pragma once

#include "ml/models/detail/resnet.h"

#include <torch/torch.h>

namespace hp::ml::detail {

/// Reference §3.1: trunk φ (ResNet up to the average pool, 512-d) followed by
/// `Linear(512,512) -> Dropout(0.4) -> ReLU -> Linear(512,512) -> ReLU`. Children: `trunk`
/// (torchvision names below it) and `head` (Sequential 0..4).
class FeatureExtractorImpl : public torch::nn::Module {
public:
    explicit FeatureExtractorImpl(ResNetDepth depth = ResNetDepth::ResNet18);
    /// N x 3 x S x S normalised images -> N x 512 non-negative embedding.
    torch::Tensor forward(torch::Tensor x);
    ResNet& trunk() noexcept { return m_trunk; }

private:
    ResNet m_trunk{nullptr};
    torch::nn::Sequential m_head{nullptr};
};
TORCH_MODULE(FeatureExtractor);

/// `SimCLRLayer` / `SimCLRLayerMultiHead` (§3.1, §3.5): a FeatureExtractor `network` and
/// `heads` projections Linear(512,128) (`heads.0` = f_o, `heads.1` = f_h for TSC+OHC).
class ProjectionNetImpl : public torch::nn::Module {
public:
    ProjectionNetImpl(ResNetDepth depth, int projections, int projectionDim = 128);
    /// The 512-d FeatureExtractor output (§8's embedding).
    torch::Tensor embed(torch::Tensor x) { return m_network(std::move(x)); }
    /// Projection `head` of an embedding from embed().
    torch::Tensor project(const torch::Tensor& embedding, int head);
    FeatureExtractor& network() noexcept { return m_network; }

private:
    FeatureExtractor m_network{nullptr};
    torch::nn::ModuleList m_heads{nullptr};
};
TORCH_MODULE(ProjectionNet);

/// `SimCLRLayerWithPositionalEncoding(512,128,num_objects=1)` (§3.5): its own
/// FeatureExtractor φ_h, `pe_head` Linear(100,512) -> Dropout(0.4) -> ReLU -> Linear(512,512)
/// on PE(m(ohh)), `fuse` Linear(1024,512) -> Dropout(0.4) -> ReLU on [φ_h(hand), pe], and the
/// projection g_h Linear(512,128).
class HandPoseNetImpl : public torch::nn::Module {
public:
    explicit HandPoseNetImpl(ResNetDepth depth, int projectionDim = 128);
    /// hands N x 3 x S x S, pose N x 100 (encodeHandMotion) -> N x 128.
    torch::Tensor forward(torch::Tensor hands, torch::Tensor pose);
    FeatureExtractor& network() noexcept { return m_network; }

private:
    FeatureExtractor m_network{nullptr};
    torch::nn::Sequential m_peHead{nullptr};
    torch::nn::Sequential m_fuse{nullptr};
    torch::nn::Linear m_projection{nullptr};
};
TORCH_MODULE(HandPoseNet);

} // namespace hp::ml::detail
