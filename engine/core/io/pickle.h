// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/io/pyvalue.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace hp::core {

/// Bounds on what one pickle may make the reader build. Input-driven sizes (a claimed string
/// length, a memo index) are checked against the input before anything is allocated; these
/// bound what sharing (one object referenced many times) and nesting could multiply.
struct PickleLimits {
    std::size_t maxDepth = 100;                        ///< nesting of containers in the result
    std::uint64_t maxObjects = std::uint64_t(1) << 24; ///< objects built, and values in the result
    std::uint64_t maxBytes = std::uint64_t(2) << 30;   ///< str/bytes/array bytes in the result
};

/// The safe unpickler. Reads a pickle of protocol 0-5 (the binary opcodes of protocols 2-5
/// and the text ones Python 2 wrote) and builds plain data only: None, bool, int, float, str,
/// bytes, tuple, list, dict, plus NumPy arrays and scalars. The only callables it accepts are
/// an explicit allow-list, interpreted here and never executed:
/// `numpy.core.multiarray._reconstruct`, `numpy.ndarray`, `numpy.dtype`,
/// `numpy.core.multiarray.scalar`, `numpy.core.numeric._frombuffer` (and their `numpy._core`
/// spellings), and `_codecs.encode` / `builtins.bytes` (how protocol 2 spells bytes).
/// Any other GLOBAL, STACK_GLOBAL or INST (`os.system`, `builtins.eval`, ...) is refused when
/// it is loaded, with the name in the message; OBJ, NEWOBJ, persistent ids, extension codes,
/// sets and out-of-band buffers are refused too. Python 2 byte strings (STRING opcodes)
/// become bytes.
///
/// Throws core::Error "<reason> (at byte N)" on any malformed, truncated or refused input and
/// when a PickleLimits bound is exceeded. Thread-safe (no shared state).
PyValue readPickle(std::span<const std::byte> data, const PickleLimits& limits = {});

/// Reads a whole pickle file (at most `maxFileBytes`). Throws core::FileError "path: reason".
PyValue readPickleFile(const std::filesystem::path& path, const PickleLimits& limits = {},
                       std::uint64_t maxFileBytes = std::uint64_t(4) << 30);

/// Serialises plain data as a protocol-4 pickle that Python's `pickle.loads` reads back as
/// the same value: NdArray values become `numpy.ndarray`s written the way NumPy pickles them.
/// Throws core::Error for an int wider than 64 bits (cannot happen: PyValue holds int64).
std::string writePickle(const PyValue& value);

} // namespace hp::core
