// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// Element types of the NumPy arrays HandProbe reads and writes (NumPy kind + size).
enum class DType : std::uint8_t {
    Bool,
    UInt8,
    Int8,
    UInt16,
    Int16,
    UInt32,
    Int32,
    UInt64,
    Int64,
    Float32,
    Float64,
};

/// Bytes per element.
std::size_t dtypeSize(DType type) noexcept;
/// The NumPy type code without byte order: "b1", "u1", "i8", "f4", ...
std::string_view dtypeCode(DType type) noexcept;
/// Parses a NumPy type code without byte order ("u1", "f4", "?" ...); false when unsupported.
bool parseDTypeCode(std::string_view code, DType& type) noexcept;

template <typename T>
constexpr DType dtypeOf() noexcept;
template <>
constexpr DType dtypeOf<bool>() noexcept
{
    return DType::Bool;
}
template <>
constexpr DType dtypeOf<std::uint8_t>() noexcept
{
    return DType::UInt8;
}
template <>
constexpr DType dtypeOf<std::int8_t>() noexcept
{
    return DType::Int8;
}
template <>
constexpr DType dtypeOf<std::uint16_t>() noexcept
{
    return DType::UInt16;
}
template <>
constexpr DType dtypeOf<std::int16_t>() noexcept
{
    return DType::Int16;
}
template <>
constexpr DType dtypeOf<std::uint32_t>() noexcept
{
    return DType::UInt32;
}
template <>
constexpr DType dtypeOf<std::int32_t>() noexcept
{
    return DType::Int32;
}
template <>
constexpr DType dtypeOf<std::uint64_t>() noexcept
{
    return DType::UInt64;
}
template <>
constexpr DType dtypeOf<std::int64_t>() noexcept
{
    return DType::Int64;
}
template <>
constexpr DType dtypeOf<float>() noexcept
{
    return DType::Float32;
}
template <>
constexpr DType dtypeOf<double>() noexcept
{
    return DType::Float64;
}

/// An n-dimensional array as NumPy stores it, normalised on load: elements in C (row-major)
/// order and little-endian byte order, whatever the file had. `data.size()` is always
/// `elementCount() * dtypeSize(dtype)` for arrays built by the readers and by `from()`.
struct NdArray {
    DType dtype = DType::Float32;
    std::vector<std::int64_t> shape; ///< empty for a 0-d (scalar) array
    std::vector<std::byte> data;

    /// Product of the dimensions (1 for a 0-d array).
    std::int64_t elementCount() const noexcept;
    /// "(480, 640)" as NumPy prints shapes.
    std::string shapeText() const;

    /// The elements as T. Throws core::Error when T does not match `dtype`.
    template <typename T>
    std::span<const T> values() const
    {
        checkType(dtypeOf<T>());
        return {reinterpret_cast<const T*>(data.data()), data.size() / sizeof(T)};
    }

    /// Copies `values` (C order) into a new array of `shape`. Throws core::InvalidArgument when
    /// the counts disagree.
    template <typename T>
    static NdArray from(std::vector<std::int64_t> shape, std::span<const T> values)
    {
        NdArray array{dtypeOf<T>(), std::move(shape), {}};
        array.assign(values.data(), values.size() * sizeof(T));
        return array;
    }

    friend bool operator==(const NdArray&, const NdArray&) = default;

private:
    void checkType(DType wanted) const;
    void assign(const void* bytes, std::size_t size);
};

/// Number of elements of `shape`, or -1 when a dimension is negative or the product overflows
/// `limit` (used to refuse absurd claimed sizes before allocating).
std::int64_t checkedElementCount(std::span<const std::int64_t> shape, std::int64_t limit) noexcept;

/// Reorders `data` (elements of `itemSize` bytes laid out in Fortran order for `shape`) into C
/// order.
std::vector<std::byte> fortranToC(std::span<const std::byte> data,
                                  std::span<const std::int64_t> shape, std::size_t itemSize);

/// Reverses the bytes of every `itemSize`-byte element in place (big- to little-endian).
void byteSwap(std::span<std::byte> data, std::size_t itemSize) noexcept;

} // namespace hp::core
