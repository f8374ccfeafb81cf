// SPDX-License-Identifier: GPL-3.0-or-later
// The ACP network (reference §5.2, `SegmentationNetDeeperTwohead`) and the GUN-71 grasp
// classifier that supplies its grasp labels (§5.5, `SimCLRwGUN71`).
#pragma once

#include "ml/models/detail/resnet.h"

#include <torch/torch.h>

#include <vector>

namespace hp::ml::detail {

/// Both outputs of AcpNet for a batch.
struct AcpOutput {
    torch::Tensor roi;   ///< N x 1 x 64 x 64 logits (after the decoder's average pool)
    torch::Tensor grasp; ///< N x 33 logits
};

/// Encoder: a torchvision ResNet up to and including layer4 (no pool, no fc), so a 128x128
/// input gives C x 4 x 4 (C = 2048 for ResNet-50, the reference; 512 for ResNet-18).
/// ROI decoder: ConvT(C->256, k4 s2 p1)+BN+ReLU, twice ConvT(256->256)+BN+ReLU, ConvT(256->1)
/// to 64x64 logits, then AvgPool2d(5, stride 1, padding 2) with count_include_pad (the border
/// is averaged with zeros). Grasp head: the spatial mean of the encoder map ->
/// Linear(C, 512) -> ReLU -> Linear(512, 33).
/// Children: `encoder` (torchvision names below it), `decoder` (Sequential 0..9), `grasp`
/// (Sequential 0..2). Not thread-safe in training mode.
class AcpNetImpl : public torch::nn::Module {
public:
    explicit AcpNetImpl(ResNetDepth backbone = ResNetDepth::ResNet50);

    /// N x 3 x 128 x 128 ImageNet-normalised inputs (any size divisible by 32 works; the ROI
    /// output is 16x the encoder map).
    AcpOutput forward(const torch::Tensor& x);
    /// The ROI logits only (skips the grasp head).
    torch::Tensor roiLogits(const torch::Tensor& x);

    ResNet& encoder() noexcept { return m_encoder; }
    torch::nn::Sequential& decoder() noexcept { return m_decoder; }
    torch::nn::AvgPool2d& pool() noexcept { return m_pool; }
    torch::nn::Sequential& graspHead() noexcept { return m_grasp; }
    ResNetDepth backbone() const noexcept { return m_backbone; }

private:
    ResNetDepth m_backbone;
    ResNet m_encoder{nullptr};
    torch::nn::Sequential m_decoder{nullptr};
    torch::nn::AvgPool2d m_pool{nullptr};
    torch::nn::Sequential m_grasp{nullptr};
};
TORCH_MODULE(AcpNet);

/// AcpNet set up for dense inference (eval mode, no autograd): the encoder's convolution
/// weights and its inputs in channels-last layout (oneDNN then skips a reorder per layer,
/// measured ~30 % less CPU for the ResNet-18 trunk) and every decoder BatchNorm folded into the
/// transposed convolution before it (w' = w·γ/√(σ² + ε) per output channel, b' = (b - μ)·γ/√(σ²
/// + ε) + β), with ReLU in place: one pass over each 256-channel map instead of three.
/// The outputs equal AcpNet::forward in eval mode up to float rounding (~1e-5 on logits).
/// Shares (and re-lays out) the net's parameters, so the net must not be trained afterwards.
/// Not thread-safe.
class AcpInference {
public:
    explicit AcpInference(AcpNet net);

    /// N x 3 x 128 x 128 normalised inputs; the grasp logits only when `grasp`.
    AcpOutput forward(const torch::Tensor& x, bool grasp);

private:
    struct Layer {
        torch::Tensor weight, bias;
    };
    AcpNet m_net;
    std::vector<Layer> m_decoder; ///< the four transposed convolutions, BN folded into 0..2
};

/// `SimCLRwGUN71` (§5.5): ResNet-18 trunk (512, pooled) -> `head` Linear(512,512) ->
/// BatchNorm1d -> ReLU -> Linear(512,128) (the 128-d embedding), `classifier` Linear(128, 71)
/// and `projection` Linear(128, 128) for NT-Xent. Children: trunk, head, classifier,
/// projection.
class GraspNetImpl : public torch::nn::Module {
public:
    GraspNetImpl();

    /// N x 3 x 128 x 128 -> N x 128.
    torch::Tensor embed(const torch::Tensor& x);
    /// N x 71 GUN-71 logits (`forward_classifier`).
    torch::Tensor classify(const torch::Tensor& x) { return m_classifier(embed(x)); }
    torch::Tensor classifier(const torch::Tensor& embedding) { return m_classifier(embedding); }
    torch::Tensor project(const torch::Tensor& embedding) { return m_projection(embedding); }

    ResNet& trunk() noexcept { return m_trunk; }

private:
    ResNet m_trunk{nullptr};
    torch::nn::Sequential m_head{nullptr};
    torch::nn::Linear m_classifier{nullptr};
    torch::nn::Linear m_projection{nullptr};
};
TORCH_MODULE(GraspNet);

} // namespace hp::ml::detail
