// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/io/ndarray.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace hp::core {

/// Default bound on the data a .npy may claim (a guard against hostile or mistaken headers).
inline constexpr std::uint64_t kNpyMaxBytes = std::uint64_t(4) << 30;

/// Reads a NumPy .npy file: format versions 1.0, 2.0 and 3.0, any of the NdArray dtypes,
/// either byte order and C or Fortran order (both normalised, see NdArray). The header is
/// parsed as data, never evaluated. The claimed size is checked against `maxBytes` and the
/// file's size before anything is allocated, so a header claiming 10 GB is refused at once.
/// Throws core::FileError "path: reason" (bad magic, unsupported version or dtype, malformed
/// header, size mismatch, structured arrays).
NdArray readNpy(const std::filesystem::path& path, std::uint64_t maxBytes = kNpyMaxBytes);

/// The same on bytes in memory; throws core::Error "reason".
NdArray parseNpy(std::span<const std::byte> data, std::uint64_t maxBytes = kNpyMaxBytes);

/// The .npy bytes of `array` as `numpy.save` writes them: version 1.0 (2.0 when the header
/// needs it), little-endian, C order, header padded to a multiple of 64 bytes.
std::string encodeNpy(const NdArray& array);

/// Writes encodeNpy(array) atomically (see AtomicFileWriter). Throws core::FileError.
void writeNpy(const std::filesystem::path& path, const NdArray& array);

} // namespace hp::core
