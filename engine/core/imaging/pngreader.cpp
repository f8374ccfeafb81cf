// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/imaging/pngreader.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <libdeflate.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace hp::core {
namespace {

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t bigEndian32(const unsigned char* p)
{
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 |
           std::uint32_t(p[3]);
}

struct Header {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    int channels = 0;
};

Header parseHeader(const unsigned char* data, std::uint32_t length,
                   const std::filesystem::path& path)
{
    if (length != 13)
        throw FileError(path, str("IHDR chunk has ", length, " bytes, expected 13"));
    Header h;
    h.width = bigEndian32(data);
    h.height = bigEndian32(data + 4);
    const int depth = data[8];
    const int colourType = data[9];
    if (h.width == 0 || h.height == 0 || h.width > 0x7fffffffu || h.height > 0x7fffffffu)
        throw FileError(path, str("invalid image size ", h.width, "x", h.height));
    if (data[10] != 0 || data[11] != 0)
        throw FileError(path, "unknown compression or filter method in IHDR");
    if (data[12] != 0)
        throw FileError(path, "interlaced PNGs are not supported; save it without interlacing");
    switch (colourType) {
    case 0:
        h.channels = 1;
        break;
    case 2:
        h.channels = 3;
        break;
    case 4:
        h.channels = 2;
        break;
    case 6:
        h.channels = 4;
        break;
    case 3:
        throw FileError(path, "palette PNGs are not supported; save it as greyscale or RGB");
    default:
        throw FileError(path, str("invalid PNG colour type ", colourType));
    }
    if (depth != 8)
        throw FileError(path,
                        str("bit depth ", depth, " is not supported; expected 8-bit samples"));
    return h;
}

#if defined(__SSE2__)
/// out[i] = in[i] + out[i-1] (mod 256) over 16 bytes with `carry` holding out[-1] in every
/// byte: a log-step prefix sum, so a Sub row (or a Paeth row under a flat row) costs a few
/// instructions per 16 bytes instead of a one-byte-per-cycle dependency chain. Returns the
/// next carry (out[15] in every byte), kept in a register.
__m128i prefixSum16(const unsigned char* in, unsigned char* out, __m128i carry)
{
    __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 1));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 2));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 4));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 8));
    x = _mm_add_epi8(x, carry);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), x);
    const __m128i high = _mm_shufflehi_epi16(_mm_unpackhi_epi8(x, x), 0xff);
    return _mm_shuffle_epi32(high, 0xff);
}

unsigned char lastByte(__m128i carry)
{
    return static_cast<unsigned char>(_mm_cvtsi128_si32(carry));
}

/// Whether prev[i] == prev[i-1] for the 16 positions from `prev`.
bool flat16(const unsigned char* prev)
{
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev - 1));
    return _mm_movemask_epi8(_mm_cmpeq_epi8(b, c)) == 0xffff;
}
#endif

int paeth(int a, int b, int c)
{
    const int p = a + b - c;
    const int pa = std::abs(p - a);
    const int pb = std::abs(p - b);
    const int pc = std::abs(p - c);
    if (pa <= pb && pa <= pc)
        return a;
    return pb <= pc ? b : c;
}

/// Reverses the PNG filter of one row into `out`; `prev` is the previous decoded row (zeros
/// above the first). Returns false for an unknown filter type. The first `bpp` bytes have no
/// left neighbour and are done apart, so the main loops carry no per-byte branch.
bool unfilterRow(int type, const unsigned char* in, const unsigned char* prev, unsigned char* out,
                 std::size_t rowBytes, std::size_t bpp)
{
    const std::size_t head = std::min(bpp, rowBytes);
    switch (type) {
    case 0:
        std::memcpy(out, in, rowBytes);
        return true;
    case 1:
        std::memcpy(out, in, head);
        if (bpp == 1) { // keep the running value in a register, not a store-load chain
            unsigned char left = out[0];
            std::size_t i = 1;
#if defined(__SSE2__)
            __m128i carry = _mm_set1_epi8(static_cast<char>(left));
            for (; i + 16 <= rowBytes; i += 16)
                carry = prefixSum16(in + i, out + i, carry);
            left = lastByte(carry);
#endif
            for (; i < rowBytes; ++i)
                out[i] = left = static_cast<unsigned char>(in[i] + left);
            return true;
        }
        for (std::size_t i = bpp; i < rowBytes; ++i)
            out[i] = static_cast<unsigned char>(in[i] + out[i - bpp]);
        return true;
    case 2:
        for (std::size_t i = 0; i < rowBytes; ++i)
            out[i] = static_cast<unsigned char>(in[i] + prev[i]);
        return true;
    case 3:
        for (std::size_t i = 0; i < head; ++i)
            out[i] = static_cast<unsigned char>(in[i] + (prev[i] >> 1));
        for (std::size_t i = bpp; i < rowBytes; ++i)
            out[i] = static_cast<unsigned char>(in[i] + ((out[i - bpp] + prev[i]) >> 1));
        return true;
    case 4:
        for (std::size_t i = 0; i < head; ++i) // paeth(0, up, 0) is up
            out[i] = static_cast<unsigned char>(in[i] + prev[i]);
        // Where the row above is flat (b == c) the predictor is the left pixel: the common
        // case in masks and heatmaps, and a well-predicted branch.
        if (bpp == 1) {
            int left = out[0];
            std::size_t i = 1;
            while (i < rowBytes) {
#if defined(__SSE2__)
                // Under 16 flat pixels the predictor is always the left one: a prefix sum.
                if (i + 16 <= rowBytes && flat16(prev + i)) {
                    __m128i carry = _mm_set1_epi8(static_cast<char>(left));
                    do {
                        carry = prefixSum16(in + i, out + i, carry);
                        i += 16;
                    } while (i + 16 <= rowBytes && flat16(prev + i));
                    left = lastByte(carry);
                    continue;
                }
#endif
                for (const std::size_t end = std::min(i + 16, rowBytes); i < end; ++i) {
                    const int predictor =
                        prev[i] == prev[i - 1] ? left : paeth(left, prev[i], prev[i - 1]);
                    left = (in[i] + predictor) & 0xff;
                    out[i] = static_cast<unsigned char>(left);
                }
            }
            return true;
        }
        for (std::size_t i = bpp; i < rowBytes; ++i) {
            const int left = out[i - bpp];
            const int predictor =
                prev[i] == prev[i - bpp] ? left : paeth(left, prev[i], prev[i - bpp]);
            out[i] = static_cast<unsigned char>(in[i] + predictor);
        }
        return true;
    default:
        return false;
    }
}

struct DecompressorDeleter {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

/// Scratch space for the inflated rows, kept per thread: allocating (and faulting in) a fresh
/// multi-MB buffer per file cost more than the decoding itself. Buffers above 64 MiB are not
/// kept.
unsigned char* inflateBuffer(std::size_t bytes)
{
    constexpr std::size_t kKeep = std::size_t(64) << 20;
    thread_local std::unique_ptr<unsigned char[]> kept;
    thread_local std::size_t keptSize = 0;
    thread_local std::unique_ptr<unsigned char[]> large;
    if (bytes > kKeep) {
        large.reset(new unsigned char[bytes]);
        return large.get();
    }
    large.reset();
    if (keptSize < bytes) {
        kept.reset(new unsigned char[bytes]);
        keptSize = bytes;
    }
    return kept.get();
}

} // namespace

cv::Mat readPng(const std::filesystem::path& path, std::uint64_t maxBytes)
{
    cv::Mat image;
    readPng(path, image, maxBytes);
    return image;
}

void readPng(const std::filesystem::path& path, cv::Mat& image, std::uint64_t maxBytes)
{
    // A PNG never holds more than the decoded bytes plus a little (deflate cannot expand much);
    // the file-size guard keeps a mistaken multi-GB input from being read at all.
    const std::string data = readFile(path, maxBytes + (std::uint64_t(1) << 20));
    decodePng(std::as_bytes(std::span(data)), path, image, maxBytes);
}

cv::Mat decodePng(std::span<const std::byte> bytes, const std::filesystem::path& path,
                  std::uint64_t maxBytes)
{
    cv::Mat image;
    decodePng(bytes, path, image, maxBytes);
    return image;
}

void decodePng(std::span<const std::byte> bytes, const std::filesystem::path& path, cv::Mat& image,
               std::uint64_t maxBytes)
{
    const auto* file = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::size_t size = bytes.size();
    if (size < 8 || std::memcmp(file, kSignature, 8) != 0)
        throw FileError(path, "not a PNG file");

    Header header;
    bool seenHeader = false;
    bool seenEnd = false;
    std::vector<unsigned char> compressed;
    std::size_t pos = 8;
    while (pos < size) {
        if (size - pos < 12)
            throw FileError(path, str("truncated: chunk header at byte ", pos, " is cut off"));
        const std::uint32_t length = bigEndian32(file + pos);
        const unsigned char* type = file + pos + 4;
        const std::string typeName =
            printable(std::string_view(reinterpret_cast<const char*>(type), 4), 16);
        if (length > 0x7fffffffu || length > size - pos - 12)
            throw FileError(path, str("truncated: chunk ", typeName, " at byte ", pos, " claims ",
                                      length, " bytes, the file ends after ", size - pos - 12));
        const unsigned char* payload = file + pos + 8;
        if (libdeflate_crc32(0, type, std::size_t(length) + 4) != bigEndian32(payload + length))
            throw FileError(
                path, str("CRC error in chunk ", typeName, " at byte ", pos, " (damaged file)"));
        if (!seenHeader) {
            if (std::memcmp(type, "IHDR", 4) != 0)
                throw FileError(path, "first chunk is " + typeName + ", expected IHDR");
            header = parseHeader(payload, length, path);
            const std::uint64_t decoded =
                std::uint64_t(header.width) * header.height * std::uint64_t(header.channels);
            if (decoded > maxBytes)
                throw FileError(path, str("image of ", header.width, "x", header.height,
                                          " is over the limit of ", formatBytes(double(maxBytes))));
            seenHeader = true;
        } else if (std::memcmp(type, "IDAT", 4) == 0) {
            compressed.insert(compressed.end(), payload, payload + length);
        } else if (std::memcmp(type, "IEND", 4) == 0) {
            seenEnd = true;
            break;
        } else if (std::memcmp(type, "IHDR", 4) == 0) {
            throw FileError(path, str("second IHDR chunk at byte ", pos));
        } else if ((type[0] & 0x20) == 0 && std::memcmp(type, "PLTE", 4) != 0) {
            throw FileError(path, "unknown critical chunk " + typeName);
        }
        pos += std::size_t(length) + 12;
    }
    if (!seenHeader)
        throw FileError(path, "truncated: no IHDR chunk");
    if (!seenEnd)
        throw FileError(path, str("truncated: the file ends at byte ", size, " before IEND"));
    if (compressed.empty())
        throw FileError(path, "no image data (IDAT chunk)");

    const std::size_t rowBytes = std::size_t(header.width) * std::size_t(header.channels);
    const std::size_t expected = (rowBytes + 1) * header.height;
    unsigned char* filtered = inflateBuffer(expected);
    std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> inflater(
        libdeflate_alloc_decompressor());
    if (!inflater)
        throw FileError(path, "out of memory for the decompressor");
    std::size_t produced = 0;
    const libdeflate_result result = libdeflate_zlib_decompress(
        inflater.get(), compressed.data(), compressed.size(), filtered, expected, &produced);
    if (result == LIBDEFLATE_SHORT_OUTPUT)
        throw FileError(path, str("image data ends early: ", produced, " of ", expected,
                                  " bytes (truncated or damaged file)"));
    if (result == LIBDEFLATE_INSUFFICIENT_SPACE)
        throw FileError(path, str("image data is longer than ", header.width, "x", header.height,
                                  " needs (damaged file)"));
    if (result != LIBDEFLATE_SUCCESS)
        throw FileError(path, "corrupt image data (bad deflate stream)");

    image.create(int(header.height), int(header.width), CV_8UC(header.channels));
    const std::vector<unsigned char> zeros(rowBytes, 0);
    for (int y = 0; y < image.rows; ++y) {
        const unsigned char* in = filtered + std::size_t(y) * (rowBytes + 1);
        const unsigned char* prev = y > 0 ? image.ptr<unsigned char>(y - 1) : zeros.data();
        if (!unfilterRow(in[0], in + 1, prev, image.ptr<unsigned char>(y), rowBytes,
                         std::size_t(header.channels)))
            throw FileError(path, str("row ", y, ": unknown filter type ", int(in[0])));
    }
}

} // namespace hp::core
