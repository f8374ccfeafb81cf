// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/detail/heads.h"

namespace nn = torch::nn;

namespace hp::ml::detail {

FeatureExtractorImpl::FeatureExtractorImpl(ResNetDepth depth)
{
    m_trunk = register_module("trunk", ResNet(ResNetOptions{depth, 0}));
    const int width = resnetFeatureDim(depth);
    m_head = register_module("head", nn::Sequential(nn::Linear(width, 512), nn::Dropout(0.4),
                                                    nn::ReLU(), nn::Linear(512, 512), nn::ReLU()));
}

torch::Tensor FeatureExtractorImpl::forward(torch::Tensor x)
{
    return m_head->forward(m_trunk->forward(std::move(x)));
}

ProjectionNetImpl::ProjectionNetImpl(ResNetDepth depth, int projections, int projectionDim)
{
    m_network = register_module("network", FeatureExtractor(depth));
    m_heads = register_module("heads", nn::ModuleList());
    for (int i = 0; i < projections; ++i)
        m_heads->push_back(nn::Linear(512, projectionDim));
}

torch::Tensor ProjectionNetImpl::project(const torch::Tensor& embedding, int head)
{
    return m_heads->ptr<nn::LinearImpl>(std::size_t(head))->forward(embedding);
}

HandPoseNetImpl::HandPoseNetImpl(ResNetDepth depth, int projectionDim)
{
    m_network = register_module("network", FeatureExtractor(depth));
    m_peHead = register_module("pe_head", nn::Sequential(nn::Linear(100, 512), nn::Dropout(0.4),
                                                         nn::ReLU(), nn::Linear(512, 512)));
    m_fuse = register_module("fuse",
                             nn::Sequential(nn::Linear(1024, 512), nn::Dropout(0.4), nn::ReLU()));
    m_projection = register_module("projection", nn::Linear(512, projectionDim));
}

torch::Tensor HandPoseNetImpl::forward(torch::Tensor hands, torch::Tensor pose)
{
    torch::Tensor joint =
        torch::cat({m_network(std::move(hands)), m_peHead->forward(std::move(pose))}, 1);
    return m_projection(m_fuse->forward(joint));
}

} // namespace hp::ml::detail
