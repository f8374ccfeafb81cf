// SPDX-License-Identifier: GPL-3.0-or-later
// ResNet-18 and ResNet-50 (He et al. 2016, torchvision's "v1.5": stride on the 3x3 conv of a
// bottleneck) as LibTorch modules whose parameter and buffer names are torchvision's, so
// `torchvision.models.resnet50().state_dict()` saved with torch.save loads directly.
#pragma once

#include "ml/models/resnet.h"

#include <torch/torch.h>

namespace hp::ml::detail {

/// torchvision BasicBlock (ResNet-18/34): conv1 3x3, bn1, relu, conv2 3x3, bn2, + shortcut.
class BasicBlockImpl : public torch::nn::Module {
public:
    static constexpr int kExpansion = 1;
    BasicBlockImpl(int inPlanes, int planes, int stride);
    torch::Tensor forward(torch::Tensor x);

private:
    torch::nn::Conv2d m_conv1{nullptr}, m_conv2{nullptr};
    torch::nn::BatchNorm2d m_bn1{nullptr}, m_bn2{nullptr};
    torch::nn::Sequential m_downsample{nullptr};
};
TORCH_MODULE(BasicBlock);

/// torchvision Bottleneck (ResNet-50+): 1x1 reduce, 3x3 (with the stride), 1x1 expand x4.
class BottleneckImpl : public torch::nn::Module {
public:
    static constexpr int kExpansion = 4;
    BottleneckImpl(int inPlanes, int planes, int stride);
    torch::Tensor forward(torch::Tensor x);

private:
    torch::nn::Conv2d m_conv1{nullptr}, m_conv2{nullptr}, m_conv3{nullptr};
    torch::nn::BatchNorm2d m_bn1{nullptr}, m_bn2{nullptr}, m_bn3{nullptr};
    torch::nn::Sequential m_downsample{nullptr};
};
TORCH_MODULE(Bottleneck);

struct ResNetOptions {
    ResNetDepth depth = ResNetDepth::ResNet18;
    /// Output classes of the final `fc` layer; 0 builds the trunk only (no `fc`), whose
    /// forward() ends with the global average pool.
    int numClasses = 0;
};

/// A torchvision-compatible ResNet. Children: conv1, bn1, layer1..layer4 (Sequentials of
/// blocks named 0, 1, ...; a block's shortcut is `downsample.0` conv + `downsample.1` bn) and
/// fc when numClasses > 0. Random init as torchvision: Kaiming-normal (fan_out, ReLU) convs,
/// BN weight 1 / bias 0, the default Linear init for fc.
///
/// Input: N x 3 x H x W float (ImageNet-normalised RGB), any H, W >= 32.
/// Not thread-safe for concurrent forward() with training-mode BN (running stats update).
class ResNetImpl : public torch::nn::Module {
public:
    explicit ResNetImpl(ResNetOptions options = {});

    /// N x C x H/32 x W/32 layer4 map (C = 512 for ResNet-18, 2048 for ResNet-50).
    torch::Tensor featureMap(torch::Tensor x);
    /// N x C: featureMap averaged over space (the "trunk" output).
    torch::Tensor pooled(torch::Tensor x);
    /// N x numClasses logits when fc exists, else pooled(x).
    torch::Tensor forward(torch::Tensor x);

    const ResNetOptions& options() const noexcept { return m_options; }
    int featureDim() const noexcept { return resnetFeatureDim(m_options.depth); }

private:
    ResNetOptions m_options;
    torch::nn::Conv2d m_conv1{nullptr};
    torch::nn::BatchNorm2d m_bn1{nullptr};
    torch::nn::Sequential m_layer1{nullptr}, m_layer2{nullptr}, m_layer3{nullptr},
        m_layer4{nullptr};
    torch::nn::Linear m_fc{nullptr};
};
TORCH_MODULE(ResNet);

} // namespace hp::ml::detail
