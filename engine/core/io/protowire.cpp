// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/protowire.h"

#include "core/base/error.h"
#include "core/base/text.h"

namespace hp::core {

void ProtoReader::fail(const std::string& reason) const
{
    throw Error(str(reason, " (at byte ", offset(), ")"));
}

bool ProtoReader::next(std::uint32_t& field, WireType& type)
{
    if (atEnd())
        return false;
    const std::uint64_t key = varint();
    if (key >> 32)
        fail("field key is wider than 32 bits");
    field = std::uint32_t(key >> 3);
    const std::uint32_t wire = std::uint32_t(key & 7);
    if (field == 0)
        fail("field number 0");
    if (wire > 5)
        fail(str("invalid wire type ", wire, " for field ", field));
    type = WireType(wire);
    return true;
}

std::uint64_t ProtoReader::varint()
{
    std::uint64_t value = 0;
    for (int k = 0; k < 10; ++k) {
        if (atEnd())
            fail("truncated varint");
        const auto b = std::to_integer<std::uint8_t>(m_data[m_pos++]);
        if (k == 9 && b > 1)
            fail("varint overflows 64 bits");
        value |= std::uint64_t(b & 0x7F) << (7 * k);
        if (!(b & 0x80))
            return value;
    }
    fail("varint longer than 10 bytes");
}

std::uint32_t ProtoReader::fixed32()
{
    if (m_data.size() - m_pos < 4)
        fail("truncated fixed32");
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
        v = (v << 8) | std::to_integer<std::uint32_t>(m_data[m_pos + std::size_t(k)]);
    m_pos += 4;
    return v;
}

std::uint64_t ProtoReader::fixed64()
{
    if (m_data.size() - m_pos < 8)
        fail("truncated fixed64");
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k)
        v = (v << 8) | std::to_integer<std::uint64_t>(m_data[m_pos + std::size_t(k)]);
    m_pos += 8;
    return v;
}

std::span<const std::byte> ProtoReader::bytes()
{
    const std::uint64_t length = varint();
    if (length > m_data.size() - m_pos)
        fail(str("length ", length, " runs past the end of the message (", m_data.size() - m_pos,
                 " bytes left)"));
    const auto payload = m_data.subspan(m_pos, std::size_t(length));
    m_pos += std::size_t(length);
    return payload;
}

void ProtoReader::skip(WireType type)
{
    switch (type) {
    case WireType::Varint:
        varint();
        return;
    case WireType::Fixed64:
        fixed64();
        return;
    case WireType::LengthDelimited:
        bytes();
        return;
    case WireType::Fixed32:
        fixed32();
        return;
    case WireType::StartGroup:
    case WireType::EndGroup:
        break;
    }
    fail("groups are not supported");
}

void ProtoReader::expect(WireType actual, WireType wanted, std::string_view name,
                         std::uint32_t field) const
{
    if (actual != wanted)
        fail(str("field ", name, " (", field, ") has wire type ", int(actual), ", expected ",
                 int(wanted)));
}

void ProtoWriter::key(std::uint32_t field, WireType type)
{
    varint((std::uint64_t(field) << 3) | std::uint64_t(type));
}

void ProtoWriter::varint(std::uint64_t value)
{
    while (value >= 0x80) {
        m_out += char((value & 0x7F) | 0x80);
        value >>= 7;
    }
    m_out += char(value);
}

void ProtoWriter::fixed32(std::uint32_t value)
{
    for (int k = 0; k < 4; ++k)
        m_out += char((value >> (8 * k)) & 0xFF);
}

void ProtoWriter::bytes(std::uint32_t field, std::string_view data)
{
    key(field, WireType::LengthDelimited);
    varint(data.size());
    m_out += data;
}

} // namespace hp::core
