// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/detail/acpbatch.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "ml/acp/acpdataset.h"
#include "ml/states/augment.h"
#include "ml/states/samplerng.h"

namespace hp::ml::detail {

void normalizeInto(const cv::Mat& rgb8, float* out)
{
    RgbImage image = toRgbImage(rgb8);
    normalizeImageNet(image);
    writeNormalized(image, out);
}

AcpBatch buildAcpBatch(const AcpDataset& dataset, std::span<const std::int64_t> items,
                       const AcpSamplingOptions& options, bool jitter, std::uint64_t seed,
                       std::uint64_t stream, std::int64_t firstPosition)
{
    constexpr int kTries = 100;
    const auto b = std::int64_t(items.size());
    AcpBatch batch;
    batch.input = torch::empty({b, 3, kAcpInputSize, kAcpInputSize});
    batch.target = torch::empty({b, 1, kAcpOutputSize, kAcpOutputSize});
    std::vector<cv::Mat> hands;
    std::vector<std::int64_t> handIndex;
    const std::int64_t inputSize = 3 * kAcpInputSize * kAcpInputSize;
    for (std::int64_t p = 0; p < b; ++p) {
        SampleRng rng(seed, stream, std::uint64_t(firstPosition + p));
        std::optional<AcpSample> sample;
        std::int64_t item = items[std::size_t(p)];
        for (int t = 0; t < kTries && !sample; ++t) {
            sample = sampleAcpPatch(dataset.image(std::size_t(item)),
                                    dataset.record(std::size_t(item)), options, rng);
            if (!sample)
                item = rng.index(std::int64_t(dataset.size()));
        }
        if (!sample)
            throw core::Error(core::str("no ACP sample could be drawn in ", kTries,
                                        " tries (frames without usable hands or objects)"));
        ++batch.kinds[std::size_t(sample->kind)];
        RgbImage image = toRgbImage(sample->input);
        if (jitter)
            applyColorJitter(image, drawColorJitter(rng));
        normalizeImageNet(image);
        writeNormalized(image, batch.input.data_ptr<float>() + p * inputSize);
        torch::Tensor target = batch.target[p][0];
        const cv::Mat t = sample->target;
        float* dst = target.data_ptr<float>();
        for (int y = 0; y < t.rows; ++y)
            for (int x = 0; x < t.cols; ++x)
                dst[y * t.cols + x] = float(t.at<std::uint8_t>(y, x));
        if (sample->handSampled) {
            hands.push_back(sample->hand);
            handIndex.push_back(p);
        }
    }
    const auto h = std::int64_t(hands.size());
    batch.hands = torch::empty({h, 3, kAcpInputSize, kAcpInputSize});
    for (std::int64_t i = 0; i < h; ++i)
        normalizeInto(hands[std::size_t(i)], batch.hands.data_ptr<float>() + i * inputSize);
    batch.handIndex = torch::tensor(handIndex, torch::kLong);
    return batch;
}

} // namespace hp::ml::detail
