// SPDX-License-Identifier: GPL-3.0-or-later
// Torch-free facts about the ResNet trunks in engine/ml/models (the modules themselves are in
// ml/models/detail/resnet.h, for other engine/ml modules).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::ml {

enum class ResNetDepth { ResNet18, ResNet50 };

/// "resnet18" / "resnet50".
std::string_view resnetName(ResNetDepth depth) noexcept;
/// Parses "resnet18"/"18"/"resnet50"/"50"; throws core::InvalidArgument naming `what`.
ResNetDepth parseResNetDepth(std::string_view text, std::string_view what = "depth");
/// Width of the pooled trunk output: 512 (ResNet-18) or 2048 (ResNet-50).
int resnetFeatureDim(ResNetDepth depth) noexcept;

/// What a torchvision ResNet state dict file holds, checked against our module.
struct ResNetWeightsInfo {
    ResNetDepth depth = ResNetDepth::ResNet18;
    bool hasFc = false; ///< the file includes the classifier (fc.weight, fc.bias)
    int fcClasses = 0;  ///< its output size (1000 for ImageNet weights)
    std::size_t tensors = 0;
};

/// Reads a torch.save'd torchvision ResNet-18/50 state dict and checks that every trunk
/// parameter and buffer of our module is present with the right shape (so `--init FILE` fails
/// early with one line naming the file and the first missing or mismatched key). Throws
/// core::FileError.
ResNetWeightsInfo inspectResNetWeights(const std::filesystem::path& file);

} // namespace hp::ml
