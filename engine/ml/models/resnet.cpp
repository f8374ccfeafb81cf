// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/models/detail/resnet.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "ml/models/detail/statedict.h"

namespace nn = torch::nn;

namespace hp::ml {

std::string_view resnetName(ResNetDepth depth) noexcept
{
    return depth == ResNetDepth::ResNet50 ? "resnet50" : "resnet18";
}

ResNetDepth parseResNetDepth(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    if (t == "resnet18" || t == "18")
        return ResNetDepth::ResNet18;
    if (t == "resnet50" || t == "50")
        return ResNetDepth::ResNet50;
    throw core::InvalidArgument(
        std::string(what),
        core::str("unknown ResNet '", core::printable(text), "' (resnet18 or resnet50)"));
}

int resnetFeatureDim(ResNetDepth depth) noexcept
{
    return depth == ResNetDepth::ResNet50 ? 2048 : 512;
}

ResNetWeightsInfo inspectResNetWeights(const std::filesystem::path& file)
{
    const detail::NamedTensors tensors = detail::readStateDict(file);
    ResNetWeightsInfo info;
    info.tensors = tensors.size();
    bool bottleneck = false;
    for (const auto& [name, tensor] : tensors) {
        if (name == "layer1.0.conv3.weight")
            bottleneck = true;
        if (name == "fc.weight" && tensor.dim() == 2) {
            info.hasFc = true;
            info.fcClasses = int(tensor.size(0));
        }
    }
    info.depth = bottleneck ? ResNetDepth::ResNet50 : ResNetDepth::ResNet18;
    // Loading into a fresh trunk checks every key and shape.
    detail::ResNet model(detail::ResNetOptions{info.depth, 0});
    detail::loadModuleState(*model, tensors, file, {"", {"fc."}, false});
    return info;
}

} // namespace hp::ml

namespace hp::ml::detail {
namespace {

nn::Conv2d conv(int in, int out, int kernel, int stride, int padding)
{
    return nn::Conv2d(
        nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(false));
}

/// torchvision's shortcut: 1x1 conv with the block's stride + BN, when the shape changes.
nn::Sequential shortcut(int in, int out, int stride)
{
    if (stride == 1 && in == out)
        return nn::Sequential(nullptr);
    return nn::Sequential(conv(in, out, 1, stride, 0), nn::BatchNorm2d(out));
}

template <typename Block>
nn::Sequential makeLayer(int& inPlanes, int planes, int blocks, int stride)
{
    nn::Sequential layer;
    for (int i = 0; i < blocks; ++i) {
        layer->push_back(Block(inPlanes, planes, i == 0 ? stride : 1));
        inPlanes = planes * Block::Impl::kExpansion;
    }
    return layer;
}

} // namespace

BasicBlockImpl::BasicBlockImpl(int inPlanes, int planes, int stride)
{
    m_conv1 = register_module("conv1", conv(inPlanes, planes, 3, stride, 1));
    m_bn1 = register_module("bn1", nn::BatchNorm2d(planes));
    m_conv2 = register_module("conv2", conv(planes, planes, 3, 1, 1));
    m_bn2 = register_module("bn2", nn::BatchNorm2d(planes));
    if (auto s = shortcut(inPlanes, planes * kExpansion, stride))
        m_downsample = register_module("downsample", s);
}

torch::Tensor BasicBlockImpl::forward(torch::Tensor x)
{
    torch::Tensor out = m_bn1(m_conv1(x)).relu_();
    out = m_bn2(m_conv2(out));
    out += m_downsample ? m_downsample->forward(x) : x;
    return torch::relu_(out);
}

BottleneckImpl::BottleneckImpl(int inPlanes, int planes, int stride)
{
    m_conv1 = register_module("conv1", conv(inPlanes, planes, 1, 1, 0));
    m_bn1 = register_module("bn1", nn::BatchNorm2d(planes));
    m_conv2 = register_module("conv2", conv(planes, planes, 3, stride, 1));
    m_bn2 = register_module("bn2", nn::BatchNorm2d(planes));
    m_conv3 = register_module("conv3", conv(planes, planes * kExpansion, 1, 1, 0));
    m_bn3 = register_module("bn3", nn::BatchNorm2d(planes * kExpansion));
    if (auto s = shortcut(inPlanes, planes * kExpansion, stride))
        m_downsample = register_module("downsample", s);
}

torch::Tensor BottleneckImpl::forward(torch::Tensor x)
{
    torch::Tensor out = m_bn1(m_conv1(x)).relu_();
    out = m_bn2(m_conv2(out)).relu_();
    out = m_bn3(m_conv3(out));
    out += m_downsample ? m_downsample->forward(x) : x;
    return torch::relu_(out);
}

ResNetImpl::ResNetImpl(ResNetOptions options)
    : m_options(options)
{
    m_conv1 = register_module("conv1", conv(3, 64, 7, 2, 3));
    m_bn1 = register_module("bn1", nn::BatchNorm2d(64));
    int inPlanes = 64;
    const bool deep = options.depth == ResNetDepth::ResNet50;
    const int counts[4] = {deep ? 3 : 2, deep ? 4 : 2, deep ? 6 : 2, deep ? 3 : 2};
    nn::Sequential* layers[4] = {&m_layer1, &m_layer2, &m_layer3, &m_layer4};
    for (int i = 0; i < 4; ++i) {
        const int planes = 64 << i;
        const int stride = i == 0 ? 1 : 2;
        *layers[i] = deep ? makeLayer<Bottleneck>(inPlanes, planes, counts[i], stride)
                          : makeLayer<BasicBlock>(inPlanes, planes, counts[i], stride);
        register_module(core::str("layer", i + 1), *layers[i]);
    }
    if (options.numClasses > 0)
        m_fc = register_module("fc", nn::Linear(inPlanes, options.numClasses));

    torch::NoGradGuard noGrad;
    for (auto& module : modules(/*include_self=*/false)) {
        if (auto* c = module->as<nn::Conv2d>()) {
            nn::init::kaiming_normal_(c->weight, 0.0, torch::kFanOut, torch::kReLU);
        } else if (auto* bn = module->as<nn::BatchNorm2d>()) {
            nn::init::ones_(bn->weight);
            nn::init::zeros_(bn->bias);
        }
    }
}

torch::Tensor ResNetImpl::featureMap(torch::Tensor x)
{
    x = m_bn1(m_conv1(x)).relu_();
    x = torch::max_pool2d(x, 3, 2, 1);
    x = m_layer1->forward(x);
    x = m_layer2->forward(x);
    x = m_layer3->forward(x);
    return m_layer4->forward(x);
}

torch::Tensor ResNetImpl::pooled(torch::Tensor x)
{
    return featureMap(std::move(x)).mean({2, 3});
}

torch::Tensor ResNetImpl::forward(torch::Tensor x)
{
    torch::Tensor features = pooled(std::move(x));
    return m_fc ? m_fc(features) : features;
}

} // namespace hp::ml::detail
