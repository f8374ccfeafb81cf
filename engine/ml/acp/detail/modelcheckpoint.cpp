// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/detail/modelcheckpoint.h"

#include "core/base/error.h"
#include "core/base/text.h"

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

constexpr std::int64_t kVersion = 1;
using Kind = detail::PickleValue::Kind;

std::string_view formatTag(CheckpointKind kind) noexcept
{
    return kind == CheckpointKind::Grasp ? "handprobe-grasp" : "handprobe-acp";
}

ModelCheckpointInfo infoOf(const detail::TorchFile& file)
{
    const detail::PickleValue* format = file.root.isDict() ? file.root.find("format") : nullptr;
    if (!format || !format->isString()) {
        if (file.root.isDict() && (file.root.find("conv1.weight") || file.root.find("state_dict")))
            throw core::FileError(file.path, "is a plain ResNet state dict, not an ACP or "
                                             "GUN-71 checkpoint");
        throw core::FileError(file.path, "not an ACP or GUN-71 checkpoint (no format tag)");
    }
    ModelCheckpointInfo info;
    if (format->text == formatTag(CheckpointKind::Acp))
        info.kind = CheckpointKind::Acp;
    else if (format->text == formatTag(CheckpointKind::Grasp))
        info.kind = CheckpointKind::Grasp;
    else
        throw core::FileError(file.path, core::str("is a '", core::printable(format->text),
                                                   "' checkpoint, not an ACP or GUN-71 one"));
    if (detail::requiredField(file, "version", Kind::Int).integer != kVersion)
        throw core::FileError(file.path, "checkpoint version is not supported");
    info.config = detail::requiredField(file, "config", Kind::String).text;
    info.epoch = int(detail::requiredField(file, "epoch", Kind::Int).integer);
    info.step = detail::requiredField(file, "step", Kind::Int).integer;
    info.resumable = file.root.find("optimizer") != nullptr;
    if (info.epoch < 0 || info.step < 0)
        throw core::FileError(file.path, "checkpoint epoch or step is negative");
    return info;
}

} // namespace

std::string_view checkpointKindName(CheckpointKind kind) noexcept
{
    return kind == CheckpointKind::Grasp ? "grasp" : "acp";
}

ModelCheckpointInfo readModelCheckpointInfo(const fs::path& file)
{
    return infoOf(detail::readTorchFile(file));
}

fs::path snapshotPath(const fs::path& out, int epoch)
{
    return out.parent_path() /
           core::str(out.stem().string(), ".epoch-", epoch, out.extension().string());
}

fs::path resumePath(const fs::path& out)
{
    return out.parent_path() / core::str(out.stem().string(), ".resume", out.extension().string());
}

namespace detail {

std::optional<torch::Tensor> ModelCheckpoint::stateTensor(std::string_view name) const
{
    for (const auto& [key, tensor] : state)
        if (key == name)
            return tensor;
    return std::nullopt;
}

void writeModelCheckpoint(const fs::path& file, const ModelCheckpoint& checkpoint)
{
    c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
    const ModelCheckpointInfo& info = checkpoint.info;
    root.insert("format", std::string(formatTag(info.kind)));
    root.insert("version", kVersion);
    root.insert("config", info.config);
    root.insert("epoch", std::int64_t(info.epoch));
    root.insert("step", info.step);
    root.insert("model", tensorDict(checkpoint.model));
    root.insert("state", tensorDict(checkpoint.state));
    if (!checkpoint.optimizer.empty()) {
        root.insert("optimizer", byteView(checkpoint.optimizer));
    }
    writeTorchFile(file, c10::IValue(root));
}

ModelCheckpoint readModelCheckpoint(const fs::path& file, CheckpointKind kind)
{
    const TorchFile f = readTorchFile(file);
    ModelCheckpoint out;
    out.info = infoOf(f);
    if (out.info.kind != kind)
        throw core::FileError(file, core::str("is a ", checkpointKindName(out.info.kind),
                                              " checkpoint; expected a ", checkpointKindName(kind),
                                              " one"));
    out.model = namedTensors(f, requiredField(f, "model", Kind::Dict), "model");
    out.state = namedTensors(f, requiredField(f, "state", Kind::Dict), "state");
    if (const PickleValue* opt = f.root.find("optimizer")) {
        out.optimizer = f.blob(*opt, "optimizer");
    }
    return out;
}

ModelCheckpoint readResumeCheckpoint(const fs::path& file, CheckpointKind kind, int epochs)
{
    ModelCheckpoint ckpt = readModelCheckpoint(file, kind);
    if (ckpt.optimizer.empty())
        throw core::FileError(file, "is a model-only snapshot; resume from the run's --out "
                                    "file or its .resume file");
    // An empty continuation would rewrite the file and report no loss.
    if (ckpt.info.epoch >= epochs)
        throw core::InvalidArgument(
            "--epochs", core::str("counts from the start of the run: ", file.string(),
                                  " already has ", ckpt.info.epoch, " epochs, so ask for more"));
    return ckpt;
}

void writeTrainingCheckpoint(const fs::path& file, CheckpointKind kind, std::string config,
                             int epoch, std::int64_t step, const torch::nn::Module& model,
                             NamedTensors state, torch::optim::Optimizer* optimizer)
{
    ModelCheckpoint ckpt;
    ckpt.info.kind = kind;
    ckpt.info.config = std::move(config);
    ckpt.info.epoch = epoch;
    ckpt.info.step = step;
    ckpt.model = moduleState(model);
    ckpt.state = std::move(state);
    if (optimizer)
        ckpt.optimizer = optimizerState(*optimizer);
    writeModelCheckpoint(file, ckpt);
}

torch::Device parseDevice(std::string_view text)
{
    const std::string t = core::toLower(core::trim(text));
    if (t.empty() || t == "cpu")
        return torch::kCPU;
    if (t == "cuda" || core::startsWith(t, "cuda:")) {
        if (!torch::cuda::is_available())
            throw core::InvalidArgument("--device", "CUDA is not available in this build of "
                                                    "LibTorch or on this machine");
        const int index = t == "cuda" ? 0 : int(core::parseInt(t.substr(5), "--device"));
        if (index < 0 || index >= int(torch::cuda::device_count()))
            throw core::InvalidArgument("--device", core::str("no CUDA device ", index));
        return {torch::kCUDA, c10::DeviceIndex(index)};
    }
    throw core::InvalidArgument("--device", core::str("unknown device '", core::printable(text),
                                                      "' (cpu, cuda or cuda:N)"));
}

} // namespace detail
} // namespace hp::ml
