// SPDX-License-Identifier: GPL-3.0-or-later
// Reading files written by Python's `torch.save` (and by torch::pickle_save) without Python:
// the zip container (PyTorch >= 1.6) and the legacy pickle stream, both decoded by our own
// bounded pickle machine. LibTorch's own torch::pickle_load turns `collections.OrderedDict`
// into None, so it cannot read a state dict; this reader can.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace hp::ml::detail {

class ByteSource;
struct PickleStorage;
struct PickleTensor;

/// One unpickled value. Containers are shared (pickle memoises a list before filling it), so
/// copying a PickleValue is cheap and aliases the same container. Values of classes this
/// reader does not model (argparse.Namespace, numpy scalars, ...) are `Object`s that keep only
/// their class name: they can be carried around but not inspected.
struct PickleValue {
    enum class Kind {
        None,
        Bool,
        Int,
        Float,
        String,
        Bytes,
        Tuple,
        List,
        Dict,
        Global,
        Storage,
        Tensor,
        Object
    };
    Kind kind = Kind::None;
    std::int64_t integer = 0; ///< Bool (0/1) and Int
    double real = 0;          ///< Float
    std::string text;         ///< String, Bytes, and "module.name" of Global and Object
    std::shared_ptr<std::vector<PickleValue>> items;                           ///< Tuple, List
    std::shared_ptr<std::vector<std::pair<PickleValue, PickleValue>>> entries; ///< Dict, ordered
    std::shared_ptr<PickleStorage> storage;
    std::shared_ptr<PickleTensor> tensor;

    bool isString() const noexcept { return kind == Kind::String; }
    bool isDict() const noexcept { return kind == Kind::Dict; }
    bool isTensor() const noexcept { return kind == Kind::Tensor; }
    /// The value under string key `key` of a Dict, or nullptr.
    const PickleValue* find(std::string_view key) const;
};

/// Where a tensor's bytes are: a storage of `numel` elements of `dtype`, filled once the
/// file's storage records are read.
struct PickleStorage {
    std::string key;
    torch::Dtype dtype = torch::kFloat;
    std::int64_t numel = 0;
    /// Where its bytes are (null until the container is read); they are read on first use.
    std::shared_ptr<const ByteSource> source;
    std::uint64_t offset = 0;
    /// The whole storage, read once when a tensor needs only part of it (a view).
    torch::Tensor data;
};

struct PickleTensor {
    std::shared_ptr<PickleStorage> storage;
    std::int64_t offset = 0;
    std::vector<std::int64_t> sizes;
    std::vector<std::int64_t> strides;
};

/// A decoded torch.save file: the pickled values, with tensor data read from the file only
/// when tensor() or blob() asks for it (so reading a checkpoint's metadata is cheap). Keeps
/// the file open while it lives. Not thread-safe.
struct TorchFile {
    std::filesystem::path path;
    PickleValue root;

    /// A contiguous tensor owning its memory (a copy of the stored view). Throws
    /// core::FileError naming the file when `value` is not a tensor or its data cannot be
    /// read (the file changed since it was opened).
    torch::Tensor tensor(const PickleValue& value, std::string_view what) const;
    /// The bytes of a 1-D uint8 tensor (a blob stored with byteView()), copied once. Throws
    /// core::FileError naming the file when `value` is not one.
    std::string blob(const PickleValue& value, std::string_view what) const;
};

/// Reads and decodes a torch.save file (at most `maxBytes`). Throws core::FileError naming the
/// file and the problem (not a PyTorch file, truncated, a TorchScript archive, a tensor that
/// points outside its storage, an unsupported pickle opcode), never crashes.
TorchFile readTorchFile(const std::filesystem::path& path, std::uint64_t maxBytes = std::uint64_t(4)
                                                                                    << 30);

/// Decodes the bytes of a torch.save file; `path` only names it in errors.
TorchFile decodeTorchFile(std::string bytes, const std::filesystem::path& path);

/// Name -> tensor pairs in file order.
using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

/// Writes `value` in torch.save's zip format, byte for byte what torch::pickle_save returns,
/// but streams each tensor's bytes to the file instead of assembling the whole file in
/// memory (a checkpoint of a few hundred MB is written without a copy of itself). Atomic
/// (temp file + rename): an error (a full disk) throws core::FileError naming `file` and
/// leaves any previous file in place. Tensors must be CPU tensors.
void writeTorchFile(const std::filesystem::path& file, const c10::IValue& value);

/// A dict of name -> tensor (detached, CPU, contiguous) for a writeTorchFile value.
c10::impl::GenericDict tensorDict(const NamedTensors& tensors);

/// The value under `key` of the file's root dict; throws core::FileError naming the file
/// when it is missing or not of `kind` (a checkpoint field).
const PickleValue& requiredField(const TorchFile& file, std::string_view key,
                                 PickleValue::Kind kind);

/// A 1-D uint8 tensor viewing `bytes` without copying, to store a blob (an optimiser archive)
/// in a writeTorchFile value; valid only while `bytes` lives.
torch::Tensor byteView(std::string_view bytes);

/// The state dict in a torch.save file: the root dict of string -> tensor, or the dict under
/// "state_dict" or "model" when the root is a training checkpoint. A "module." prefix that
/// every key carries (nn.DataParallel) is removed. Throws core::FileError otherwise.
NamedTensors readStateDict(const std::filesystem::path& path);

/// The tensors of a Dict value whose keys are strings (non-tensor values are skipped).
NamedTensors namedTensors(const TorchFile& file, const PickleValue& dict, std::string_view what);

} // namespace hp::ml::detail
