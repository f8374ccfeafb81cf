// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/detail/statemodel.h"

#include "ml/models/detail/statedict.h"
#include "ml/states/detail/losses.h"

namespace hp::ml::detail {

StateModel::StateModel(const TrainConfig& config)
    : m_method(config.method)
{
    const int projections = m_method == StatesMethod::TscOhc ? 2 : 1;
    m_object = ProjectionNet(config.depth, projections);
    if (m_method == StatesMethod::TscOhc)
        m_hand = HandPoseNet(config.depth);
}

std::vector<torch::Tensor> StateModel::parameters()
{
    std::vector<torch::Tensor> out = m_object->parameters();
    if (hasHand())
        for (auto& p : m_hand->parameters())
            out.push_back(p);
    return out;
}

void StateModel::train(bool on)
{
    m_object->train(on);
    if (hasHand())
        m_hand->train(on);
}

void StateModel::to(torch::Device device)
{
    m_object->to(device);
    if (hasHand())
        m_hand->to(device);
}

void StateModel::loadTrunkWeights(const std::filesystem::path& file)
{
    loadResNetWeights(*m_object->network()->trunk(), file);
    if (hasHand())
        loadResNetWeights(*m_hand->network()->trunk(), file);
}

torch::Tensor StateModel::loss(const Batch& batch, torch::Device device)
{
    const std::int64_t s = batch.imageSize;
    auto images = [&](int group) {
        // A view of the batch's memory; the caller keeps the batch alive through backward.
        return torch::from_blob(const_cast<float*>(batch.group(group)), {batch.rows, 3, s, s},
                                torch::kFloat)
            .to(device);
    };
    auto projected = [&](int group, int head) {
        return m_object->project(m_object->embed(images(group)), head);
    };
    switch (m_method) {
    case StatesMethod::Tcn:
        return tripletLoss(projected(0, 0), projected(1, 0), projected(2, 0));
    case StatesMethod::TscOhc: {
        const torch::Tensor temporal = ntXentLoss(projected(0, 0), projected(1, 0));
        const torch::Tensor pose =
            torch::from_blob(const_cast<float*>(batch.pose.data()),
                             {batch.rows, std::int64_t(batch.layout.poseWidth)}, torch::kFloat)
                .to(device);
        const torch::Tensor handObject =
            ntXentLoss(projected(2, 1), m_hand->forward(images(3), pose));
        return 0.5 * temporal + 0.5 * handObject;
    }
    default:
        return ntXentLoss(projected(0, 0), projected(1, 0));
    }
}

} // namespace hp::ml::detail
