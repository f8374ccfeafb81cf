// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/detail/acplosses.h"

#include "ml/acp/graspclasses.h"

namespace F = torch::nn::functional;

namespace hp::ml::detail {

torch::Tensor roiLoss(const torch::Tensor& logits, const torch::Tensor& target,
                      double positiveWeight)
{
    return F::binary_cross_entropy_with_logits(
        logits, target,
        F::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(
            torch::full({1}, positiveWeight, logits.options())));
}

GraspTargets graspTargets(const torch::Tensor& gun71Logits)
{
    const torch::Tensor p = torch::softmax(gun71Logits.slice(1, 0, kGraspCount), 1);
    const torch::Tensor top1 = p.argmax(1);
    const torch::Tensor lowest = std::get<1>(p.topk(kGraspNegatives, 1, /*largest=*/false));
    torch::Tensor labels = torch::zeros_like(p);
    torch::Tensor mask = torch::zeros_like(p);
    labels.scatter_(1, top1.unsqueeze(1), 1.0);
    mask.scatter_(1, top1.unsqueeze(1), 1.0);
    mask.scatter_(1, lowest, 1.0);
    return {labels, mask, top1};
}

GraspClassWeights::GraspClassWeights()
    : m_counts(torch::ones({kGraspCount}, torch::kDouble))
{
}

torch::Tensor GraspClassWeights::update(const torch::Tensor& top1)
{
    m_counts +=
        torch::bincount(top1.to(torch::kCPU, torch::kLong), {}, kGraspCount).to(torch::kDouble);
    return weights();
}

torch::Tensor GraspClassWeights::weights() const
{
    const torch::Tensor inv = 1.0 / m_counts;
    return (inv / inv.sum() * double(kGraspCount)).to(torch::kFloat);
}

void GraspClassWeights::setCounts(const torch::Tensor& counts)
{
    TORCH_CHECK(counts.numel() == kGraspCount, "grasp class counter needs 33 values");
    m_counts = counts.to(torch::kDouble).reshape({kGraspCount}).clone();
}

torch::Tensor graspLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                        const torch::Tensor& mask, const torch::Tensor& weights)
{
    if (logits.size(0) == 0)
        return torch::zeros({}, logits.options());
    const torch::Tensor bce = F::binary_cross_entropy_with_logits(
        logits, labels, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
    return (bce * mask * weights.to(logits.device()).unsqueeze(0)).sum(1).mean();
}

torch::Tensor inverseFrequencyWeights(const std::vector<std::int64_t>& counts)
{
    double total = 0;
    for (const std::int64_t n : counts)
        total += double(n);
    std::vector<float> w(counts.size(), 0.0f);
    double norm = 0;
    int present = 0;
    for (std::size_t c = 0; c < counts.size(); ++c)
        if (counts[c] > 0) {
            norm += total / double(counts[c]);
            ++present;
        }
    for (std::size_t c = 0; c < counts.size(); ++c)
        if (counts[c] > 0)
            w[c] = float(total / double(counts[c]) * present / norm);
    return torch::tensor(w);
}

} // namespace hp::ml::detail
