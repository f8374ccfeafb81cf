// SPDX-License-Identifier: GPL-3.0-or-later
// Embedding crops with a trained state-feature network or a torchvision ResNet (reference.md
// §4.2: the trunk for the linear probe; §8: the FeatureExtractor output for neighbours).
#pragma once

#include "ml/models/resnet.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

/// trunk: ResNet up to the average pool (512-d, what the linear probe evaluates);
/// head: the FeatureExtractor output (trunk + 512->512 head, what §8 searches).
enum class EmbeddingLayer { Trunk, Head };
/// Which network of a TSC+OHC checkpoint: φ_o for object crops, φ_h for hand crops (§8
/// hand -> object). Other methods have only the object network.
enum class EmbeddingNetwork { Object, Hand };

EmbeddingLayer parseEmbeddingLayer(std::string_view text, std::string_view what = "--layer");
EmbeddingNetwork parseEmbeddingNetwork(std::string_view text, std::string_view what = "--network");

struct EmbedderOptions {
    EmbeddingLayer layer = EmbeddingLayer::Trunk;
    EmbeddingNetwork network = EmbeddingNetwork::Object;
    int imageSize = 0; ///< input size; 0: the checkpoint's training size (128 for ResNets)
    int batch = 64;
    std::string device = "cpu";
    int threads = 0; ///< LibTorch threads (0: all cores)
};

/// A frozen network in eval mode (BN statistics fixed, no dropout) that maps 8-bit RGB crops
/// to embeddings. Input: the crop resized to imageSize x imageSize with Pillow's bilinear
/// filter unless it already has that size, scaled to [0,1] and ImageNet-normalised.
/// Not thread-safe: one thread uses an Embedder at a time.
class Embedder {
public:
    /// From a state-feature checkpoint, or from a bare torchvision ResNet-18/50 state dict
    /// (trunk only: `--layer head` and `--network hand` are refused). Throws core::FileError
    /// for an unreadable file and core::InvalidArgument for an impossible option.
    static Embedder load(const std::filesystem::path& checkpoint, const EmbedderOptions& options);
    /// A randomly initialised trunk (torchvision's init, seeded): the baseline the probe
    /// compares against.
    static Embedder randomTrunk(ResNetDepth depth, std::uint64_t seed,
                                const EmbedderOptions& options);

    Embedder(Embedder&&) noexcept;
    Embedder& operator=(Embedder&&) noexcept;
    ~Embedder();

    int dim() const noexcept;
    int imageSize() const noexcept;
    /// "checkpoint tsc+ohc (epoch 200), trunk" or "torchvision resnet18", for logs.
    std::string describe() const;

    /// Embeds `count` crops, fetching crop i with `crop(i)` (8-bit RGB) on a loader thread
    /// while the previous batch runs, and hands each batch's rows (n x dim row-major floats,
    /// valid during the call) to `onBatch` in order, so only one batch is held. Polls
    /// `feedback` per batch and reports progress in crops. Throws what `crop` or `onBatch`
    /// throws.
    void embed(std::int64_t count, const std::function<cv::Mat(std::int64_t)>& crop,
               const std::function<void(std::span<const float>)>& onBatch,
               core::Feedback& feedback);
    /// The same, collected: count x dim row-major floats.
    std::vector<float> embed(std::int64_t count, const std::function<cv::Mat(std::int64_t)>& crop,
                             core::Feedback& feedback);
    /// The same for crops in memory.
    std::vector<float> embed(std::span<const cv::Mat> crops, core::Feedback& feedback);

private:
    struct Impl;
    explicit Embedder(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

} // namespace hp::ml
