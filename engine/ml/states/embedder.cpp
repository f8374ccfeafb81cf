// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/embedder.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"
#include "ml/states/augment.h"
#include "ml/states/detail/checkpoint.h"
#include "ml/states/detail/heads.h"

#include <future>

namespace fs = std::filesystem;

namespace hp::ml {

EmbeddingLayer parseEmbeddingLayer(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    if (t == "trunk")
        return EmbeddingLayer::Trunk;
    if (t == "head")
        return EmbeddingLayer::Head;
    throw core::InvalidArgument(std::string(what), "must be trunk or head");
}

EmbeddingNetwork parseEmbeddingNetwork(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    if (t == "object")
        return EmbeddingNetwork::Object;
    if (t == "hand")
        return EmbeddingNetwork::Hand;
    throw core::InvalidArgument(std::string(what), "must be object or hand");
}

struct Embedder::Impl {
    detail::FeatureExtractor network{nullptr};
    EmbedderOptions options;
    torch::Device device{torch::kCPU};
    std::string description;
    int dim = 512;

    Impl(ResNetDepth depth, EmbedderOptions o)
        : network(depth)
        , options(std::move(o))
    {
        if (options.device == "cuda") {
            if (!torch::cuda::is_available())
                throw core::InvalidArgument("--device", "cuda requested but this LibTorch has "
                                                        "no usable CUDA device");
            device = torch::Device(torch::kCUDA);
        } else if (options.device != "cpu") {
            throw core::InvalidArgument("--device", "must be cpu or cuda");
        }
        if (options.batch < 1)
            throw core::InvalidArgument("--batch", "must be >= 1");
        dim = options.layer == EmbeddingLayer::Head ? 512 : resnetFeatureDim(depth);
        configureRuntime(options.threads);
    }

    void finish()
    {
        network->eval();
        network->to(device);
    }

    torch::Tensor forward(const torch::Tensor& x)
    {
        return options.layer == EmbeddingLayer::Head ? network->forward(x)
                                                     : network->trunk()->forward(x);
    }
};

Embedder::Embedder(std::unique_ptr<Impl> impl)
    : m_impl(std::move(impl))
{
}
Embedder::Embedder(Embedder&&) noexcept = default;
Embedder& Embedder::operator=(Embedder&&) noexcept = default;
Embedder::~Embedder() = default;

Embedder Embedder::load(const fs::path& file, const EmbedderOptions& requested)
{
    EmbedderOptions options = requested;
    if (isStatesCheckpoint(file)) {
        detail::CheckpointData data = detail::readCheckpoint(file);
        const TrainConfig& config = data.info.config;
        const bool hand = options.network == EmbeddingNetwork::Hand;
        if (hand && data.hand.empty())
            throw core::InvalidArgument(
                "--network",
                core::str(file.string(), " (", methodName(config.method), ") has no hand network"));
        if (options.imageSize == 0)
            options.imageSize = config.imageSize;
        auto impl = std::make_unique<Impl>(config.depth, options);
        detail::loadModuleState(*impl->network, hand ? data.hand : data.object, file,
                                {"network.", {}, true});
        impl->description = core::str("checkpoint ", methodName(config.method), " (epoch ",
                                      data.info.epoch, "), ", hand ? "hand " : "",
                                      options.layer == EmbeddingLayer::Head ? "head" : "trunk");
        impl->finish();
        return Embedder(std::move(impl));
    }
    // Not one of ours: a torchvision state dict, or an error that names the file.
    const ResNetWeightsInfo weights = inspectResNetWeights(file);
    if (options.layer == EmbeddingLayer::Head || options.network == EmbeddingNetwork::Hand)
        throw core::InvalidArgument("--layer", file.string() +
                                                   " is a plain ResNet: only --layer trunk "
                                                   "--network object apply");
    if (options.imageSize == 0)
        options.imageSize = 128;
    auto impl = std::make_unique<Impl>(weights.depth, options);
    detail::loadResNetWeights(*impl->network->trunk(), file);
    impl->description = core::str("torchvision ", resnetName(weights.depth), " ", file.string());
    impl->finish();
    return Embedder(std::move(impl));
}

Embedder Embedder::randomTrunk(ResNetDepth depth, std::uint64_t seed,
                               const EmbedderOptions& requested)
{
    EmbedderOptions options = requested;
    if (options.imageSize == 0)
        options.imageSize = 128;
    options.layer = EmbeddingLayer::Trunk;
    torch::manual_seed(seed);
    auto impl = std::make_unique<Impl>(depth, options);
    impl->description = core::str("random ", resnetName(depth), " (seed ", seed, ")");
    impl->finish();
    return Embedder(std::move(impl));
}

int Embedder::dim() const noexcept
{
    return m_impl->dim;
}

int Embedder::imageSize() const noexcept
{
    return m_impl->options.imageSize;
}

std::string Embedder::describe() const
{
    return m_impl->description;
}

void Embedder::embed(std::int64_t count, const std::function<cv::Mat(std::int64_t)>& crop,
                     const std::function<void(std::span<const float>)>& onBatch,
                     core::Feedback& feedback)
{
    Impl& m = *m_impl;
    const int size = m.options.imageSize;
    const std::int64_t batch = m.options.batch;
    const std::size_t floats = std::size_t(3) * size * size;
    auto prepare = [&](std::int64_t first) {
        const std::int64_t n = std::min(batch, count - first);
        std::vector<float> input(std::size_t(n) * floats);
        for (std::int64_t i = 0; i < n; ++i) {
            const cv::Mat image = crop(first + i);
            if (image.type() != CV_8UC3 || image.empty())
                throw core::InvalidArgument(
                    "crop", core::str("crop ", first + i, " is not an 8-bit RGB image"));
            plainTransform(image, size, input.data() + std::size_t(i) * floats);
        }
        return input;
    };
    torch::NoGradGuard noGrad;
    std::future<std::vector<float>> next;
    if (count > 0)
        next = std::async(std::launch::async, prepare, std::int64_t(0));
    for (std::int64_t first = 0; first < count; first += batch) {
        feedback.throwIfCanceled();
        std::vector<float> input = next.get();
        if (first + batch < count)
            next = std::async(std::launch::async, prepare, first + batch);
        const std::int64_t n = std::int64_t(input.size() / floats);
        const torch::Tensor x =
            torch::from_blob(input.data(), {n, 3, size, size}, torch::kFloat).to(m.device);
        const torch::Tensor y = m.forward(x).to(torch::kCPU).contiguous();
        onBatch({y.data_ptr<float>(), std::size_t(n) * std::size_t(m.dim)});
        feedback.setProgress(double(first + n), double(count), "crops");
    }
}

std::vector<float> Embedder::embed(std::int64_t count,
                                   const std::function<cv::Mat(std::int64_t)>& crop,
                                   core::Feedback& feedback)
{
    std::vector<float> out;
    out.reserve(std::size_t(std::max<std::int64_t>(count, 0)) * std::size_t(m_impl->dim));
    embed(
        count, crop,
        [&](std::span<const float> rows) { out.insert(out.end(), rows.begin(), rows.end()); },
        feedback);
    return out;
}

std::vector<float> Embedder::embed(std::span<const cv::Mat> crops, core::Feedback& feedback)
{
    return embed(
        std::int64_t(crops.size()), [&](std::int64_t i) { return crops[std::size_t(i)]; },
        feedback);
}

} // namespace hp::ml
