// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace hp::core {

/// Protocol-buffers wire types (the low 3 bits of a field key).
enum class WireType : std::uint8_t {
    Varint = 0,
    Fixed64 = 1,
    LengthDelimited = 2,
    StartGroup = 3,
    EndGroup = 4,
    Fixed32 = 5,
};

/// Reads the protobuf wire format from a byte span, field by field. Every read checks the
/// bounds; malformed input (a varint longer than 10 bytes, a length past the end, a group, a
/// field number 0) throws core::Error with the reason and the byte offset. Not thread-safe.
class ProtoReader {
public:
    /// `base`: the offset of `data` in the outermost message, so errors give absolute offsets.
    explicit ProtoReader(std::span<const std::byte> data, std::size_t base = 0)
        : m_data(data)
        , m_base(base)
    {
    }
    /// A reader of `payload`, a span returned by bytes() of this reader (an embedded message).
    ProtoReader nested(std::span<const std::byte> payload) const
    {
        return ProtoReader(payload, m_base + std::size_t(payload.data() - m_data.data()));
    }

    bool atEnd() const noexcept { return m_pos >= m_data.size(); }
    /// Reads the next key; returns false at the end of the message.
    bool next(std::uint32_t& field, WireType& type);
    std::uint64_t varint();
    std::uint32_t fixed32();
    std::uint64_t fixed64();
    /// The payload of a length-delimited field (a view into the input).
    std::span<const std::byte> bytes();
    /// Skips a field of `type` (unknown fields are skipped, as protobuf does).
    void skip(WireType type);
    /// Throws "field <name> (<number>) has wire type <t>, expected <t>" unless they agree.
    void expect(WireType actual, WireType wanted, std::string_view name, std::uint32_t field) const;
    std::size_t offset() const noexcept { return m_base + m_pos; }

private:
    [[noreturn]] void fail(const std::string& reason) const;

    std::span<const std::byte> m_data;
    std::size_t m_base = 0;
    std::size_t m_pos = 0;
};

/// Appends protobuf wire format to a string (proto3 encoding: the caller omits defaults).
class ProtoWriter {
public:
    void key(std::uint32_t field, WireType type);
    void varint(std::uint64_t value);
    void fixed32(std::uint32_t value);
    void bytes(std::uint32_t field, std::string_view data);
    std::string& out() noexcept { return m_out; }

private:
    std::string m_out;
};

} // namespace hp::core
