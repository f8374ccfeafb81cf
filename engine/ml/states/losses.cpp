// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/detail/losses.h"

namespace hp::ml::detail {

torch::Tensor ntXentLoss(const torch::Tensor& zi, const torch::Tensor& zj, double temperature)
{
    TORCH_CHECK(zi.dim() == 2 && zi.sizes() == zj.sizes(), "NT-Xent needs two N x d batches");
    const int64_t n = zi.size(0);
    const torch::Tensor r = torch::cat({zj, zi}, 0);
    const torch::Tensor norms = r.norm(2, 1, /*keepdim=*/true);
    // torch CosineSimilarity: x·y / max(‖x‖‖y‖, eps), eps = 1e-8.
    const torch::Tensor s = r.matmul(r.t()) / (norms * norms.t()).clamp_min(1e-8);
    torch::Tensor logits = s / temperature;
    const torch::Tensor self = torch::eye(2 * n, logits.options().dtype(torch::kBool));
    logits = logits.masked_fill(self, -std::numeric_limits<double>::infinity());
    const torch::Tensor index =
        torch::arange(2 * n, torch::TensorOptions().dtype(torch::kLong).device(zi.device()));
    const torch::Tensor partner = (index + n) % (2 * n);
    const torch::Tensor positive = logits.index({index, partner});
    return (torch::logsumexp(logits, 1) - positive).sum() / double(2 * n);
}

torch::Tensor tripletLoss(const torch::Tensor& anchor, const torch::Tensor& positive,
                          const torch::Tensor& negative, double margin)
{
    const torch::Tensor dPos = (anchor - positive).pow(2).sum(1);
    const torch::Tensor dNeg = (anchor - negative).pow(2).sum(1);
    return torch::clamp_min(margin + dPos - dNeg, 0).mean();
}

} // namespace hp::ml::detail
