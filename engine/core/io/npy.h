// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/files.h"
#include "core/io/ndarray.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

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

/// The bytes encodeNpy() writes before the data of an array of `dtype` and `shape`.
std::string npyHeader(DType dtype, std::span<const std::int64_t> shape);

/// Writes a .npy whose shape is known before its data, a slice at a time, so a large array
/// never has to be in memory whole (the same bytes as writeNpy). Atomic: the file appears at
/// commit() with all its data; destroyed without commit() it leaves nothing. Not thread-safe.
class NpyStreamWriter {
public:
    /// Creates the temporary file and writes the header. Throws core::FileError, or
    /// core::InvalidArgument for a negative dimension.
    NpyStreamWriter(std::filesystem::path path, DType dtype, std::vector<std::int64_t> shape);

    /// Appends `values` (C order, continuing where the last call stopped). Throws
    /// core::InvalidArgument for another dtype or more data than the shape holds,
    /// core::FileError when writing fails.
    template <typename T>
    void append(std::span<const T> values)
    {
        appendBytes(std::as_bytes(values), dtypeOf<T>());
    }

    /// Renames the file into place. Throws core::InvalidArgument (nothing is written) when
    /// the data does not fill the shape, core::FileError when the rename fails.
    void commit();

private:
    void appendBytes(std::span<const std::byte> bytes, DType dtype);

    AtomicFileWriter m_file;
    DType m_dtype;
    std::uint64_t m_expected = 0;
    std::uint64_t m_written = 0;
};

} // namespace hp::core
