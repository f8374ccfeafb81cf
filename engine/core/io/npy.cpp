// SPDX-License-Identifier: GPL-3.0-or-later
// The .npy format as NumPy documents it (numpy/lib/format.py): "\x93NUMPY", major and minor
// version bytes, a little-endian header length (2 bytes in 1.0, 4 in 2.0/3.0), then an ASCII
// (3.0: UTF-8) Python dict literal with 'descr', 'fortran_order' and 'shape', then the data.
#include "core/io/npy.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <cstring>
#include <fstream>
#include <limits>
#include <optional>

namespace hp::core {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
constexpr std::size_t kMaxHeader = std::size_t(1) << 20;

struct Header {
    DType dtype = DType::UInt8;
    char byteOrder = '<';
    bool fortran = false;
    std::vector<std::int64_t> shape;
    std::size_t dataOffset = 0; ///< bytes before the data
    std::uint64_t dataBytes = 0;
};

/// A parser of the header's dict literal: str keys; str, bool and int-tuple values.
class HeaderParser {
public:
    explicit HeaderParser(std::string_view text)
        : m_text(text)
    {
    }

    Header parse()
    {
        Header h;
        bool haveDescr = false, haveOrder = false, haveShape = false;
        expect('{');
        while (!peekIs('}')) {
            const std::string key = quoted();
            expect(':');
            if (key == "descr") {
                if (peekIs('['))
                    fail("structured arrays (a list descr) are not supported");
                parseDescr(quoted(), h);
                haveDescr = true;
            } else if (key == "fortran_order") {
                h.fortran = boolean();
                haveOrder = true;
            } else if (key == "shape") {
                h.shape = tuple();
                haveShape = true;
            } else {
                fail(str("unknown header key '", printable(key), "'"));
            }
            if (!peekIs('}'))
                expect(',');
        }
        expect('}');
        skipSpace();
        if (m_pos != m_text.size())
            fail("text after the header dict");
        if (!haveDescr || !haveOrder || !haveShape)
            fail("header lacks 'descr', 'fortran_order' or 'shape'");
        return h;
    }

private:
    [[noreturn]] void fail(const std::string& reason) const
    {
        throw Error(str("malformed .npy header: ", reason));
    }
    void skipSpace()
    {
        while (m_pos < m_text.size() && (m_text[m_pos] == ' ' || m_text[m_pos] == '\n' ||
                                         m_text[m_pos] == '\t' || m_text[m_pos] == '\r'))
            ++m_pos;
    }
    bool peekIs(char c)
    {
        skipSpace();
        return m_pos < m_text.size() && m_text[m_pos] == c;
    }
    void expect(char c)
    {
        if (!peekIs(c))
            fail(str("expected '", c, "' at offset ", m_pos));
        ++m_pos;
    }
    std::string quoted()
    {
        skipSpace();
        if (m_pos >= m_text.size() || (m_text[m_pos] != '\'' && m_text[m_pos] != '"'))
            fail(str("expected a quoted string at offset ", m_pos));
        const char quote = m_text[m_pos++];
        const std::size_t end = m_text.find(quote, m_pos);
        if (end == std::string_view::npos)
            fail("unterminated string");
        std::string s(m_text.substr(m_pos, end - m_pos));
        m_pos = end + 1;
        return s;
    }
    bool boolean()
    {
        skipSpace();
        for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}})
            if (m_text.substr(m_pos, std::strlen(word)) == word) {
                m_pos += std::strlen(word);
                return value;
            }
        fail("fortran_order is not True or False");
    }
    std::vector<std::int64_t> tuple()
    {
        std::vector<std::int64_t> dims;
        expect('(');
        while (!peekIs(')')) {
            std::size_t start = m_pos;
            while (m_pos < m_text.size() && m_text[m_pos] >= '0' && m_text[m_pos] <= '9')
                ++m_pos;
            if (m_pos == start || m_pos - start > 18)
                fail("a shape dimension is not a non-negative integer");
            dims.push_back(std::stoll(std::string(m_text.substr(start, m_pos - start))));
            if (dims.size() > 32)
                fail("more than 32 dimensions");
            if (!peekIs(')'))
                expect(',');
        }
        expect(')');
        return dims;
    }
    void parseDescr(std::string_view descr, Header& h)
    {
        if (descr.empty())
            fail("empty descr");
        h.byteOrder = '=';
        if (std::string_view("<>|=").find(descr.front()) != std::string_view::npos) {
            h.byteOrder = descr.front();
            descr.remove_prefix(1);
        }
        if (!parseDTypeCode(descr, h.dtype))
            throw Error(str("unsupported .npy dtype '", printable(descr),
                            "' (supported: b1, u1-u8, i1-i8, f4, f8)"));
    }

    std::string_view m_text;
    std::size_t m_pos = 0;
};

/// Parses the preamble and header in `head` (which may extend into the data).
Header parseHeader(std::span<const std::byte> head, std::uint64_t maxBytes)
{
    const auto* p = reinterpret_cast<const unsigned char*>(head.data());
    if (head.size() < 10 || std::memcmp(p, kMagic, kMagicSize) != 0)
        throw Error("not a .npy file (bad magic)");
    const int major = p[6];
    std::size_t lengthBytes = 0;
    if (major == 1)
        lengthBytes = 2;
    else if (major == 2 || major == 3)
        lengthBytes = 4;
    else
        throw Error(str("unsupported .npy format version ", major, ".", int(p[7])));
    if (head.size() < 8 + lengthBytes)
        throw Error("truncated .npy header");
    std::size_t length = 0;
    for (std::size_t k = lengthBytes; k-- > 0;)
        length = (length << 8) | p[8 + k];
    if (length > kMaxHeader)
        throw Error(str(".npy header claims ", length, " bytes"));
    const std::size_t offset = 8 + lengthBytes + length;
    if (head.size() < offset)
        throw Error("truncated .npy header");
    Header h =
        HeaderParser(std::string_view(reinterpret_cast<const char*>(p) + 8 + lengthBytes, length))
            .parse();
    h.dataOffset = offset;
    const std::int64_t count =
        checkedElementCount(h.shape, std::numeric_limits<std::int64_t>::max() / 8);
    const std::uint64_t itemSize = dtypeSize(h.dtype);
    if (count < 0 || std::uint64_t(count) > maxBytes / itemSize)
        throw Error(str(".npy claims ", NdArray{h.dtype, h.shape, {}}.shapeText(), " of ",
                        dtypeCode(h.dtype), ", more than the limit of ",
                        formatBytes(double(maxBytes))));
    h.dataBytes = std::uint64_t(count) * itemSize;
    return h;
}

NdArray finish(const Header& h, std::vector<std::byte> data)
{
    NdArray array{h.dtype, h.shape, std::move(data)};
    if (h.byteOrder == '>')
        byteSwap(array.data, dtypeSize(h.dtype));
    if (h.fortran)
        array.data = fortranToC(array.data, array.shape, dtypeSize(h.dtype));
    return array;
}

std::string headerText(DType dtype, std::span<const std::int64_t> shape)
{
    std::string dims = "(";
    for (std::size_t k = 0; k < shape.size(); ++k)
        dims += (k ? ", " : "") + std::to_string(shape[k]);
    if (shape.size() == 1)
        dims += ',';
    dims += ')';
    const char order = dtypeSize(dtype) == 1 ? '|' : '<';
    return str("{'descr': '", order, dtypeCode(dtype), "', 'fortran_order': False, 'shape': ", dims,
               ", }");
}

std::uint64_t dataBytesOf(DType dtype, std::span<const std::int64_t> shape)
{
    std::uint64_t bytes = dtypeSize(dtype);
    for (const std::int64_t d : shape) {
        if (d < 0)
            throw InvalidArgument("shape", str("negative dimension ", d));
        bytes *= std::uint64_t(d);
    }
    return bytes;
}

} // namespace

NdArray parseNpy(std::span<const std::byte> data, std::uint64_t maxBytes)
{
    const Header h = parseHeader(data, maxBytes);
    if (data.size() - h.dataOffset != h.dataBytes)
        throw Error(str(".npy header claims ", h.dataBytes, " bytes of data, the file has ",
                        data.size() - h.dataOffset));
    const auto payload = data.subspan(h.dataOffset);
    return finish(h, std::vector<std::byte>(payload.begin(), payload.end()));
}

NdArray readNpy(const std::filesystem::path& path, std::uint64_t maxBytes)
{
    std::error_code ec;
    const std::uint64_t fileSize = std::filesystem::file_size(path, ec);
    if (ec)
        throw FileError(path, std::filesystem::exists(path) ? "cannot read size" : "no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw FileError(path, "cannot open");
    std::vector<std::byte> head(std::size_t(std::min<std::uint64_t>(fileSize, kMaxHeader + 12)));
    in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
    if (std::uint64_t(in.gcount()) != head.size())
        throw FileError(path, "read failed");
    try {
        const Header h = parseHeader(head, maxBytes);
        if (fileSize - h.dataOffset != h.dataBytes)
            throw Error(str("header claims ", h.dataBytes, " bytes of data, the file has ",
                            fileSize - h.dataOffset));
        std::vector<std::byte> data(h.dataBytes);
        in.seekg(std::streamoff(h.dataOffset));
        in.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size()));
        if (std::uint64_t(in.gcount()) != data.size())
            throw Error("read failed");
        return finish(h, std::move(data));
    } catch (const FileError&) {
        throw;
    } catch (const Error& e) {
        throw FileError(path, e.what());
    }
}

std::string encodeNpy(const NdArray& array)
{
    if (array.elementCount() < 0 ||
        std::uint64_t(array.elementCount()) * dtypeSize(array.dtype) != array.data.size())
        throw InvalidArgument(
            "array", str(array.data.size(), " data bytes do not fill shape ", array.shapeText()));
    std::string out = npyHeader(array.dtype, array.shape);
    out.append(reinterpret_cast<const char*>(array.data.data()), array.data.size());
    return out;
}

std::string npyHeader(DType dtype, std::span<const std::int64_t> shape)
{
    std::string header = headerText(dtype, shape);
    // Pad with spaces and end with '\n' so the data starts at a multiple of 64.
    const bool v2 = header.size() + 1 + 10 > 65535;
    const std::size_t preamble = v2 ? 12 : 10;
    header.append(63 - (preamble + header.size()) % 64, ' ');
    header += '\n';
    std::string out(kMagic, kMagicSize);
    out += char(v2 ? 2 : 1);
    out += char(0);
    for (std::size_t k = 0; k < (v2 ? 4u : 2u); ++k)
        out += char((header.size() >> (8 * k)) & 0xFF);
    out += header;
    return out;
}

void writeNpy(const std::filesystem::path& path, const NdArray& array)
{
    writeFileAtomic(path, encodeNpy(array));
}

NpyStreamWriter::NpyStreamWriter(std::filesystem::path path, DType dtype,
                                 std::vector<std::int64_t> shape)
    : m_file(std::move(path))
    , m_dtype(dtype)
    , m_expected(dataBytesOf(dtype, shape))
{
    m_file.write(npyHeader(dtype, shape));
}

void NpyStreamWriter::appendBytes(std::span<const std::byte> bytes, DType dtype)
{
    if (dtype != m_dtype)
        throw InvalidArgument("values", str("appending ", dtypeCode(dtype), " data to a ",
                                            dtypeCode(m_dtype), " .npy"));
    if (m_written + bytes.size() > m_expected)
        throw InvalidArgument("values",
                              str(m_file.target().string(), ": ", m_written + bytes.size(),
                                  " data bytes for a shape of ", m_expected));
    m_file.write({reinterpret_cast<const char*>(bytes.data()), bytes.size()});
    m_written += bytes.size();
}

void NpyStreamWriter::commit()
{
    if (m_written != m_expected)
        throw InvalidArgument("values", str(m_file.target().string(), ": ", m_written,
                                            " data bytes written, the shape needs ", m_expected));
    m_file.commit();
}

} // namespace hp::core
