// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/acp/acpsampler.h"

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <span>

namespace hp::ml {
class AcpDataset;
}

namespace hp::ml::detail {

/// One ACP training batch on the CPU.
struct AcpBatch {
    torch::Tensor input;        ///< B x 3 x 128 x 128, jittered (train) and ImageNet-normalised
    torch::Tensor target;       ///< B x 1 x 64 x 64, 0/1 float
    torch::Tensor hands;        ///< H x 3 x 128 x 128 normalised grasp inputs of the hand positives
    torch::Tensor handIndex;    ///< H int64: their positions in the batch
    std::array<int, 4> kinds{}; ///< samples per PatchKind
};

/// Builds the batch of `items` (dataset indices): sample p draws from SampleRng(seed, stream,
/// firstPosition + p), so a batch does not depend on the thread that builds it and a resumed
/// run draws the same. When an item yields no sample, another item is drawn at random from
/// the same stream (up to 100 tries; then core::Error). `jitter`: §5.1 step 10
/// (ColorJitter(0.8, 0.8, 0.8, 0.2) with p = 0.8, after masking).
AcpBatch buildAcpBatch(const AcpDataset& dataset, std::span<const std::int64_t> items,
                       const AcpSamplingOptions& options, bool jitter, std::uint64_t seed,
                       std::uint64_t stream, std::int64_t firstPosition);

/// ImageNet-normalised CHW floats of an 8-bit RGB image into `out` (3·H·W floats).
void normalizeInto(const cv::Mat& rgb8, float* out);

} // namespace hp::ml::detail
