// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/detail/acpnet.h"

#include "ml/acp/graspclasses.h"

namespace nn = torch::nn;

namespace hp::ml::detail {
namespace {

nn::ConvTranspose2d upsample(int in, int out)
{
    return nn::ConvTranspose2d(nn::ConvTranspose2dOptions(in, out, 4).stride(2).padding(1));
}

} // namespace

AcpNetImpl::AcpNetImpl(ResNetDepth backbone)
    : m_backbone(backbone)
{
    m_encoder = register_module("encoder", ResNet(ResNetOptions{backbone, 0}));
    const int c = resnetFeatureDim(backbone);
    m_decoder = register_module("decoder",
                                nn::Sequential(upsample(c, 256), nn::BatchNorm2d(256), nn::ReLU(),
                                               upsample(256, 256), nn::BatchNorm2d(256), nn::ReLU(),
                                               upsample(256, 256), nn::BatchNorm2d(256), nn::ReLU(),
                                               upsample(256, 1)));
    m_pool = register_module(
        "pool",
        nn::AvgPool2d(nn::AvgPool2dOptions(5).stride(1).padding(2).count_include_pad(true)));
    m_grasp = register_module(
        "grasp", nn::Sequential(nn::Linear(c, 512), nn::ReLU(), nn::Linear(512, kGraspCount)));
}

AcpOutput AcpNetImpl::forward(const torch::Tensor& x)
{
    const torch::Tensor features = m_encoder->featureMap(x);
    return {m_pool(m_decoder->forward(features)), m_grasp->forward(features.mean({2, 3}))};
}

torch::Tensor AcpNetImpl::roiLogits(const torch::Tensor& x)
{
    return m_pool(m_decoder->forward(m_encoder->featureMap(x)));
}

AcpInference::AcpInference(AcpNet net)
    : m_net(std::move(net))
{
    torch::NoGradGuard noGrad;
    m_net->eval();
    for (torch::Tensor& p : m_net->encoder()->parameters())
        if (p.dim() == 4)
            p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
    torch::nn::Sequential& decoder = m_net->decoder();
    for (std::size_t i = 0; i < decoder->size(); ++i) {
        const auto* conv = decoder[i]->as<nn::ConvTranspose2d>();
        if (!conv)
            continue;
        Layer layer{conv->weight.detach().clone(), conv->bias.detach().clone()};
        if (i + 1 < decoder->size())
            if (const auto* bn = decoder[i + 1]->as<nn::BatchNorm2d>()) {
                const torch::Tensor scale =
                    bn->weight / torch::sqrt(bn->running_var + bn->options.eps());
                layer.weight.mul_(scale.view({1, -1, 1, 1}));
                layer.bias = (layer.bias - bn->running_mean) * scale + bn->bias;
            }
        m_decoder.push_back(std::move(layer));
    }
}

AcpOutput AcpInference::forward(const torch::Tensor& x, bool grasp)
{
    torch::NoGradGuard noGrad;
    const torch::Tensor features =
        m_net->encoder()->featureMap(x.contiguous(torch::MemoryFormat::ChannelsLast));
    torch::Tensor h = features;
    for (std::size_t i = 0; i < m_decoder.size(); ++i) {
        h = torch::conv_transpose2d(h, m_decoder[i].weight, m_decoder[i].bias, 2, 1);
        if (i + 1 < m_decoder.size())
            h.relu_();
    }
    AcpOutput out;
    out.roi = m_net->pool()(h);
    if (grasp)
        out.grasp = m_net->graspHead()->forward(features.mean({2, 3}));
    return out;
}

GraspNetImpl::GraspNetImpl()
{
    m_trunk = register_module("trunk", ResNet(ResNetOptions{ResNetDepth::ResNet18, 0}));
    m_head = register_module("head", nn::Sequential(nn::Linear(512, 512), nn::BatchNorm1d(512),
                                                    nn::ReLU(), nn::Linear(512, 128)));
    m_classifier = register_module("classifier", nn::Linear(128, kGun71ClassCount));
    m_projection = register_module("projection", nn::Linear(128, 128));
}

torch::Tensor GraspNetImpl::embed(const torch::Tensor& x)
{
    return m_head->forward(m_trunk->pooled(x));
}

} // namespace hp::ml::detail
