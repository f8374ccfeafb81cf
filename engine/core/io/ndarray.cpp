// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/ndarray.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace hp::core {
namespace {

struct DTypeInfo {
    DType type;
    std::string_view code;
    std::size_t size;
};

constexpr DTypeInfo kTypes[] = {
    {DType::Bool, "b1", 1},    {DType::UInt8, "u1", 1},   {DType::Int8, "i1", 1},
    {DType::UInt16, "u2", 2},  {DType::Int16, "i2", 2},   {DType::UInt32, "u4", 4},
    {DType::Int32, "i4", 4},   {DType::UInt64, "u8", 8},  {DType::Int64, "i8", 8},
    {DType::Float32, "f4", 4}, {DType::Float64, "f8", 8},
};

const DTypeInfo& info(DType type) noexcept
{
    return kTypes[static_cast<std::size_t>(type)];
}

} // namespace

std::size_t dtypeSize(DType type) noexcept
{
    return info(type).size;
}

std::string_view dtypeCode(DType type) noexcept
{
    return info(type).code;
}

bool parseDTypeCode(std::string_view code, DType& type) noexcept
{
    // NumPy's one-letter aliases for the types above.
    static constexpr std::pair<std::string_view, DType> kAliases[] = {
        {"?", DType::Bool},    {"B", DType::UInt8},  {"b", DType::Int8},  {"H", DType::UInt16},
        {"h", DType::Int16},   {"I", DType::UInt32}, {"i", DType::Int32}, {"L", DType::UInt64},
        {"l", DType::Int64},   {"Q", DType::UInt64}, {"q", DType::Int64}, {"f", DType::Float32},
        {"d", DType::Float64},
    };
    for (const DTypeInfo& t : kTypes)
        if (t.code == code) {
            type = t.type;
            return true;
        }
    for (const auto& [alias, t] : kAliases)
        if (alias == code) {
            type = t;
            return true;
        }
    return false;
}

std::int64_t NdArray::elementCount() const noexcept
{
    return checkedElementCount(shape, std::numeric_limits<std::int64_t>::max());
}

std::string NdArray::shapeText() const
{
    std::string text = "(";
    for (std::size_t i = 0; i < shape.size(); ++i)
        text += (i ? ", " : "") + std::to_string(shape[i]);
    return text + (shape.size() == 1 ? ",)" : ")");
}

void NdArray::checkType(DType wanted) const
{
    if (wanted != dtype)
        throw Error(str("array of ", dtypeCode(dtype), " read as ", dtypeCode(wanted)));
}

void NdArray::assign(const void* bytes, std::size_t size)
{
    const std::int64_t count = elementCount();
    if (count < 0 || std::uint64_t(count) * dtypeSize(dtype) != size)
        throw InvalidArgument(
            "array", str(size / dtypeSize(dtype), " values do not fill shape ", shapeText()));
    data.resize(size);
    if (size)
        std::memcpy(data.data(), bytes, size);
}

std::int64_t checkedElementCount(std::span<const std::int64_t> shape, std::int64_t limit) noexcept
{
    if (std::any_of(shape.begin(), shape.end(), [](std::int64_t d) { return d < 0; }))
        return -1;
    if (std::find(shape.begin(), shape.end(), 0) != shape.end())
        return 0;
    std::int64_t count = 1;
    for (const std::int64_t d : shape) {
        if (count > limit / d)
            return -1;
        count *= d;
    }
    return count;
}

std::vector<std::byte> fortranToC(std::span<const std::byte> data,
                                  std::span<const std::int64_t> shape, std::size_t itemSize)
{
    std::vector<std::byte> out(data.size());
    const std::size_t dims = shape.size();
    if (dims < 2 || data.empty()) {
        std::copy(data.begin(), data.end(), out.begin());
        return out;
    }
    // Walk the C-order index; keep the matching Fortran offset incrementally.
    std::vector<std::int64_t> index(dims, 0);
    std::vector<std::size_t> fortranStride(dims);
    std::size_t stride = itemSize;
    for (std::size_t d = 0; d < dims; ++d) {
        fortranStride[d] = stride;
        stride *= std::size_t(shape[d]);
    }
    std::size_t source = 0;
    for (std::size_t target = 0; target < out.size(); target += itemSize) {
        std::memcpy(out.data() + target, data.data() + source, itemSize);
        for (std::size_t d = dims; d-- > 0;) {
            if (++index[d] < shape[d]) {
                source += fortranStride[d];
                break;
            }
            source -= fortranStride[d] * std::size_t(shape[d] - 1);
            index[d] = 0;
        }
    }
    return out;
}

void byteSwap(std::span<std::byte> data, std::size_t itemSize) noexcept
{
    if (itemSize < 2)
        return;
    for (std::size_t i = 0; i + itemSize <= data.size(); i += itemSize)
        std::reverse(data.begin() + std::ptrdiff_t(i), data.begin() + std::ptrdiff_t(i + itemSize));
}

} // namespace hp::core
