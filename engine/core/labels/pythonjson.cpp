// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/labels/pythonjson.h"

#include "core/base/error.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace hp::core {
namespace {

void appendEscaped(std::string& out, unsigned code)
{
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\u%04x", code);
    out += buffer;
}

/// One UTF-8 sequence starting at s[i]; advances i. Throws on malformed input.
unsigned decodeUtf8(const std::string& s, std::size_t& i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned lead = byte(i);
    int extra = 0;
    unsigned code = 0;
    if (lead < 0x80) {
        ++i;
        return lead;
    } else if ((lead & 0xE0) == 0xC0) {
        extra = 1;
        code = lead & 0x1F;
    } else if ((lead & 0xF0) == 0xE0) {
        extra = 2;
        code = lead & 0x0F;
    } else if ((lead & 0xF8) == 0xF0) {
        extra = 3;
        code = lead & 0x07;
    } else {
        throw InvalidArgument("json string", "not valid UTF-8");
    }
    if (i + std::size_t(extra) >= s.size())
        throw InvalidArgument("json string", "truncated UTF-8 sequence");
    for (int k = 1; k <= extra; ++k) {
        const unsigned c = byte(i + std::size_t(k));
        if ((c & 0xC0) != 0x80)
            throw InvalidArgument("json string", "not valid UTF-8");
        code = (code << 6) | (c & 0x3F);
    }
    i += std::size_t(extra) + 1;
    return code;
}

void appendString(std::string& out, const std::string& s)
{
    out += '"';
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c >= 0x80) {
            const unsigned code = decodeUtf8(s, i);
            if (code >= 0x10000) {
                const unsigned v = code - 0x10000;
                appendEscaped(out, 0xD800 + (v >> 10));
                appendEscaped(out, 0xDC00 + (v & 0x3FF));
            } else {
                appendEscaped(out, code);
            }
            continue;
        }
        ++i;
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\r':
            out += "\\r";
            break;
        case '\t':
            out += "\\t";
            break;
        case '\b':
            out += "\\b";
            break;
        case '\f':
            out += "\\f";
            break;
        default:
            if (c < 0x20)
                appendEscaped(out, c);
            else
                out += char(c);
        }
    }
    out += '"';
}

/// Python's float repr: the shortest round-trip digits, positional when the decimal exponent
/// is in [-4, 16), otherwise scientific with at least two exponent digits.
void appendFloat(std::string& out, double v)
{
    if (std::isnan(v)) {
        out += "NaN";
        return;
    }
    if (std::isinf(v)) {
        out += v < 0 ? "-Infinity" : "Infinity";
        return;
    }
    char buffer[64];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::scientific);
    std::string sci(buffer, r.ptr);
    const std::size_t e = sci.find('e');
    const int exponent = std::stoi(sci.substr(e + 1));
    std::string mantissa = sci.substr(0, e);
    const bool negative = mantissa[0] == '-';
    if (negative)
        mantissa.erase(0, 1);
    std::string digits;
    for (char c : mantissa)
        if (c != '.')
            digits += c;
    if (negative)
        out += '-';
    if (exponent >= -4 && exponent < 16) {
        if (exponent < 0) {
            out += "0." + std::string(std::size_t(-exponent - 1), '0') + digits;
        } else if (std::size_t(exponent) + 1 >= digits.size()) {
            out += digits + std::string(std::size_t(exponent) + 1 - digits.size(), '0') + ".0";
        } else {
            out += digits.substr(0, std::size_t(exponent) + 1) + "." +
                   digits.substr(std::size_t(exponent) + 1);
        }
        return;
    }
    out += digits.substr(0, 1);
    if (digits.size() > 1)
        out += "." + digits.substr(1);
    char exp[16];
    std::snprintf(exp, sizeof exp, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
    out += exp;
}

void append(std::string& out, const nlohmann::ordered_json& v)
{
    using Type = nlohmann::ordered_json::value_t;
    switch (v.type()) {
    case Type::null:
        out += "null";
        break;
    case Type::boolean:
        out += v.get<bool>() ? "true" : "false";
        break;
    case Type::number_integer:
        out += std::to_string(v.get<std::int64_t>());
        break;
    case Type::number_unsigned:
        out += std::to_string(v.get<std::uint64_t>());
        break;
    case Type::number_float:
        appendFloat(out, v.get<double>());
        break;
    case Type::string:
        appendString(out, v.get_ref<const std::string&>());
        break;
    case Type::array: {
        out += '[';
        bool first = true;
        for (const auto& item : v) {
            if (!first)
                out += ", ";
            first = false;
            append(out, item);
        }
        out += ']';
        break;
    }
    case Type::object: {
        out += '{';
        bool first = true;
        for (const auto& [key, item] : v.items()) {
            if (!first)
                out += ", ";
            first = false;
            appendString(out, key);
            out += ": ";
            append(out, item);
        }
        out += '}';
        break;
    }
    default:
        throw InvalidArgument("json value", "binary values have no Python JSON form");
    }
}

} // namespace

std::string pythonJsonDumps(const nlohmann::ordered_json& value)
{
    std::string out;
    append(out, value);
    return out;
}

} // namespace hp::core
