// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/detail/checkpoint.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <cmath>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

constexpr const char* kFormat = "handprobe-states";
constexpr std::int64_t kVersion = 1;

using Kind = detail::PickleValue::Kind;

std::vector<double> doubles(const torch::Tensor& t)
{
    const torch::Tensor c = t.to(torch::kDouble).contiguous();
    return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

CheckpointInfo infoOf(const detail::TorchFile& file)
{
    if (!file.root.isDict())
        throw core::FileError(file.path, "not a state-feature checkpoint");
    const detail::PickleValue* format = file.root.find("format");
    if (!format || !format->isString() || format->text != kFormat) {
        if (file.root.find("conv1.weight") || file.root.find("state_dict"))
            throw core::FileError(file.path, "is a plain ResNet state dict, not a "
                                             "state-feature checkpoint");
        throw core::FileError(file.path, "not a state-feature checkpoint (no format tag)");
    }
    if (detail::requiredField(file, "version", Kind::Int).integer != kVersion)
        throw core::FileError(file.path, "checkpoint version is not supported");
    CheckpointInfo info;
    try {
        info.config =
            TrainConfig::fromJson(detail::requiredField(file, "config", Kind::String).text);
    } catch (const core::InvalidArgument& e) {
        throw core::FileError(file.path, std::string("bad config: ") + e.what());
    }
    info.epoch = int(detail::requiredField(file, "epoch", Kind::Int).integer);
    info.step = detail::requiredField(file, "step", Kind::Int).integer;
    info.hasHandNetwork = file.root.find("hand") != nullptr;
    info.trainLoss =
        doubles(file.tensor(detail::requiredField(file, "train_loss", Kind::Tensor), "train_loss"));
    info.validationLoss =
        doubles(file.tensor(detail::requiredField(file, "val_loss", Kind::Tensor), "val_loss"));
    if (info.epoch < 0 || info.trainLoss.size() != std::size_t(info.epoch) ||
        info.validationLoss.size() != std::size_t(info.epoch))
        throw core::FileError(file.path, "checkpoint epoch and loss history disagree");
    return info;
}

} // namespace

CheckpointInfo readCheckpointInfo(const fs::path& file)
{
    return infoOf(detail::readTorchFile(file));
}

bool isStatesCheckpoint(const fs::path& file) noexcept
{
    try {
        readCheckpointInfo(file);
        return true;
    } catch (...) {
        return false;
    }
}

fs::path intervalCheckpointPath(const fs::path& out, int slot)
{
    return out.parent_path() / core::str(out.stem().string(), slot == 0 ? ".last-a" : ".last-b",
                                         out.extension().string());
}

fs::path snapshotCheckpointPath(const fs::path& out, int epoch)
{
    return out.parent_path() /
           core::str(out.stem().string(), ".epoch-", epoch, out.extension().string());
}

std::optional<fs::path> latestCheckpoint(const fs::path& out)
{
    std::optional<fs::path> best;
    std::int64_t bestStep = -1;
    for (const fs::path& candidate :
         {out, intervalCheckpointPath(out, 0), intervalCheckpointPath(out, 1)}) {
        std::error_code ec;
        if (!fs::exists(candidate, ec))
            continue;
        try {
            const CheckpointInfo info = readCheckpointInfo(candidate);
            if (info.step > bestStep) {
                bestStep = info.step;
                best = candidate;
            }
        } catch (const core::Error&) {
            // A damaged file is skipped: the other one is the point of alternating.
        }
    }
    return best;
}

namespace detail {

void writeCheckpoint(const fs::path& file, const CheckpointData& data)
{
    c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
    const CheckpointInfo& info = data.info;
    root.insert("format", std::string(kFormat));
    root.insert("version", kVersion);
    root.insert("method", std::string(methodName(info.config.method)));
    root.insert("config", info.config.toJson());
    root.insert("epoch", std::int64_t(info.epoch));
    root.insert("step", info.step);
    root.insert("object", tensorDict(data.object));
    if (!data.hand.empty())
        root.insert("hand", tensorDict(data.hand));
    root.insert("optimizer", byteView(data.optimizer));
    root.insert("rng_cpu", data.rngCpu.cpu());
    if (data.rngCuda.defined())
        root.insert("rng_cuda", data.rngCuda.cpu());
    root.insert("train_loss", torch::tensor(info.trainLoss, torch::kDouble));
    root.insert("val_loss", torch::tensor(info.validationLoss, torch::kDouble));
    writeTorchFile(file, c10::IValue(root));
}

CheckpointData readCheckpoint(const fs::path& file)
{
    const TorchFile f = readTorchFile(file);
    CheckpointData data;
    data.info = infoOf(f);
    data.object = namedTensors(f, requiredField(f, "object", Kind::Dict), "object");
    if (const PickleValue* hand = f.root.find("hand"))
        data.hand = namedTensors(f, *hand, "hand");
    data.optimizer = f.blob(requiredField(f, "optimizer", Kind::Tensor), "optimizer");
    data.rngCpu = f.tensor(requiredField(f, "rng_cpu", Kind::Tensor), "rng_cpu");
    if (const PickleValue* cuda = f.root.find("rng_cuda"))
        data.rngCuda = f.tensor(*cuda, "rng_cuda");
    return data;
}

} // namespace detail
} // namespace hp::ml
