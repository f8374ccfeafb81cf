// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/models/detail/statedict.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <unordered_map>
#include <unordered_set>

namespace hp::ml::detail {
namespace {

std::string shapeText(const torch::Tensor& t)
{
    std::string out = "[";
    for (int64_t d = 0; d < t.dim(); ++d)
        out += core::str(d ? ", " : "", t.size(d));
    return out + "]";
}

// LibTorch 1.13 writes each parameter group's options but does not read them back
// (pytorch/pytorch#125215, fixed in 2.4): a resumed run would restart at the configured lr
// instead of the one its schedule had reached. So the lrs travel beside them.
constexpr const char* kLearningRates = "hp_learning_rates";

} // namespace

NamedTensors moduleState(const torch::nn::Module& module)
{
    NamedTensors out;
    for (const auto& item : module.named_parameters(/*recurse=*/true))
        out.emplace_back(item.key(), item.value());
    for (const auto& item : module.named_buffers(/*recurse=*/true))
        out.emplace_back(item.key(), item.value());
    return out;
}

void loadModuleState(torch::nn::Module& module, const NamedTensors& tensors,
                     const std::filesystem::path& source, const LoadOptions& options)
{
    std::unordered_map<std::string, const torch::Tensor*> byName;
    for (const auto& [name, tensor] : tensors)
        byName.emplace(name, &tensor);
    std::unordered_set<std::string> used;
    torch::NoGradGuard noGrad;
    for (auto& [name, target] : moduleState(module)) {
        const std::string key = options.filePrefix + name;
        const auto it = byName.find(key);
        if (it == byName.end()) {
            if (name.ends_with("num_batches_tracked")) {
                target.zero_();
                continue;
            }
            throw core::FileError(source, core::str("missing ", key));
        }
        const torch::Tensor& value = *it->second;
        if (value.sizes() != target.sizes())
            throw core::FileError(source, core::str(key, " has shape ", shapeText(value),
                                                    ", the model expects ", shapeText(target)));
        target.copy_(value);
        used.insert(key);
    }
    if (options.allowUnused)
        return;
    for (const auto& [name, tensor] : tensors) {
        if (used.count(name) || !name.starts_with(options.filePrefix))
            continue;
        const std::string local = name.substr(options.filePrefix.size());
        bool ignored = false;
        for (const auto& prefix : options.ignoredKeys)
            ignored = ignored || local.starts_with(prefix);
        if (!ignored)
            throw core::FileError(
                source, core::str("unexpected ", name, " (not a parameter of the model)"));
    }
}

void loadResNetWeights(ResNetImpl& model, const std::filesystem::path& file)
{
    LoadOptions options;
    if (model.options().numClasses == 0)
        options.ignoredKeys = {"fc."};
    loadModuleState(model, readStateDict(file), file, options);
}

std::string optimizerState(const torch::optim::Optimizer& optimizer)
{
    torch::serialize::OutputArchive archive;
    optimizer.save(archive);
    std::vector<double> lrs;
    for (const auto& group : optimizer.param_groups())
        lrs.push_back(group.options().get_lr());
    archive.write(kLearningRates, torch::tensor(lrs, torch::kDouble));
    // Sized first, then written once: appending hundreds of MB to a growing string cost more
    // than the serialisation itself (reallocation copies and fresh pages).
    std::size_t total = 0;
    archive.save_to([&total](const void*, std::size_t size) {
        total += size;
        return size;
    });
    std::string bytes;
    bytes.reserve(total);
    archive.save_to([&bytes](const void* data, std::size_t size) {
        bytes.append(static_cast<const char*>(data), size);
        return size;
    });
    return bytes;
}

void loadOptimizerState(torch::optim::Optimizer& optimizer, std::string_view bytes,
                        const std::filesystem::path& source)
{
    try {
        torch::serialize::InputArchive archive;
        archive.load_from(bytes.data(), bytes.size());
        optimizer.load(archive);
        // Files written before the lrs were stored keep the configured lr.
        torch::Tensor lrs;
        if (archive.try_read(kLearningRates, lrs)) {
            auto& groups = optimizer.param_groups();
            if (lrs.numel() != std::int64_t(groups.size()))
                throw core::FileError(source, core::str("optimiser state has ", lrs.numel(),
                                                        " learning rates for ", groups.size(),
                                                        " parameter groups"));
            const torch::Tensor values = lrs.to(torch::kDouble).contiguous();
            for (std::size_t i = 0; i < groups.size(); ++i)
                groups[i].options().set_lr(values[std::int64_t(i)].item<double>());
        }
    } catch (const c10::Error& e) {
        throw core::FileError(source, core::str("optimiser state does not load: ",
                                                core::printable(e.what_without_backtrace(), 160)));
    }
}

} // namespace hp::ml::detail
