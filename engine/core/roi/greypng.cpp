// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/roi/greypng.h"

#include "core/base/error.h"

#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

namespace hp::core {
namespace {

void putU32(std::string& out, std::uint32_t v)
{
    out += char(v >> 24);
    out += char(v >> 16);
    out += char(v >> 8);
    out += char(v);
}

void putChunk(std::string& out, const char type[4], const std::uint8_t* data, std::size_t size)
{
    putU32(out, std::uint32_t(size));
    const std::size_t start = out.size();
    out.append(type, 4);
    if (size > 0)
        out.append(reinterpret_cast<const char*>(data), size);
    putU32(out, libdeflate_crc32(0, out.data() + start, size + 4));
}

std::uint64_t magnitude(const std::uint8_t* row, int n)
{
    std::uint64_t sum = 0;
    for (int x = 0; x < n; ++x)
        sum += std::uint64_t(std::abs(int(std::int8_t(row[x]))));
    return sum;
}

} // namespace

std::string encodeGreyPng(const cv::Mat& image, int level)
{
    if (image.type() != CV_8UC1 || image.empty())
        throw InvalidArgument("png", "expected a non-empty 8-bit single-channel image");
    const int w = image.cols, h = image.rows;
    const std::size_t stride = std::size_t(w) + 1;
    std::vector<std::uint8_t> filtered(stride * std::size_t(h));
    std::vector<std::uint8_t> up(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* row = image.ptr<std::uint8_t>(y);
        std::uint8_t* out = filtered.data() + stride * std::size_t(y);
        bool useUp = false;
        if (y > 0) {
            const std::uint8_t* above = image.ptr<std::uint8_t>(y - 1);
            for (int x = 0; x < w; ++x)
                up[std::size_t(x)] = std::uint8_t(row[x] - above[x]);
            useUp = magnitude(up.data(), w) < magnitude(row, w);
        }
        out[0] = useUp ? 2 : 0;
        std::copy(useUp ? up.data() : row, (useUp ? up.data() : row) + w, out + 1);
    }
    const std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor(
        libdeflate_alloc_compressor(std::clamp(level, 1, 12)), &libdeflate_free_compressor);
    if (!compressor)
        throw Error("png: cannot allocate a compressor");
    std::vector<std::uint8_t> zdata(
        libdeflate_zlib_compress_bound(compressor.get(), filtered.size()));
    const std::size_t zsize = libdeflate_zlib_compress(compressor.get(), filtered.data(),
                                                       filtered.size(), zdata.data(), zdata.size());
    if (zsize == 0)
        throw Error("png: compression failed");

    std::string out("\x89PNG\r\n\x1a\n", 8);
    std::uint8_t ihdr[13] = {};
    for (int k = 0; k < 4; ++k) {
        ihdr[k] = std::uint8_t(std::uint32_t(w) >> (24 - 8 * k));
        ihdr[4 + k] = std::uint8_t(std::uint32_t(h) >> (24 - 8 * k));
    }
    ihdr[8] = 8; // bit depth; colour type 0, deflate, adaptive filtering, no interlace
    putChunk(out, "IHDR", ihdr, sizeof ihdr);
    putChunk(out, "IDAT", zdata.data(), zsize);
    putChunk(out, "IEND", nullptr, 0);
    return out;
}

} // namespace hp::core
