// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/xz.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <lzma.h>

#include <algorithm>

namespace hp::core {
namespace {

/// Owns an lzma_stream.
struct Stream {
    lzma_stream s = LZMA_STREAM_INIT;
    ~Stream() { lzma_end(&s); }
};

std::string describe(lzma_ret ret)
{
    switch (ret) {
    case LZMA_FORMAT_ERROR:
        return "not xz or lzma data";
    case LZMA_DATA_ERROR:
        return "corrupt xz data";
    case LZMA_BUF_ERROR:
        return "truncated xz stream";
    case LZMA_MEM_ERROR:
        return "out of memory";
    case LZMA_MEMLIMIT_ERROR:
        return "xz stream needs more than 1 GiB of decoder memory";
    case LZMA_OPTIONS_ERROR:
        return "unsupported xz options";
    case LZMA_UNSUPPORTED_CHECK:
        return "unsupported xz integrity check";
    default:
        return str("liblzma error ", int(ret));
    }
}

} // namespace

std::string decompressXz(std::span<const std::byte> data, std::uint64_t maxOutput)
{
    Stream stream;
    lzma_ret ret = lzma_auto_decoder(&stream.s, std::uint64_t(1) << 30, LZMA_CONCATENATED);
    if (ret != LZMA_OK)
        throw Error(describe(ret));
    stream.s.next_in = reinterpret_cast<const std::uint8_t*>(data.data());
    stream.s.avail_in = data.size();
    std::string out;
    std::size_t chunk = std::size_t(std::min<std::uint64_t>(maxOutput + 1, 1 << 20));
    for (;;) {
        if (stream.s.avail_out == 0) {
            if (out.size() > maxOutput)
                throw Error(
                    str("xz data decompresses to more than ", formatBytes(double(maxOutput))));
            const std::size_t used = out.size();
            const std::size_t grow =
                std::size_t(std::min<std::uint64_t>(std::max(chunk, used), maxOutput + 1 - used));
            out.resize(used + std::max<std::size_t>(grow, 1));
            stream.s.next_out = reinterpret_cast<std::uint8_t*>(out.data() + used);
            stream.s.avail_out = out.size() - used;
        }
        // All input is available at once, so LZMA_FINISH from the start.
        ret = lzma_code(&stream.s, LZMA_FINISH);
        if (ret == LZMA_STREAM_END)
            break;
        if (ret != LZMA_OK)
            throw Error(describe(ret));
    }
    out.resize(out.size() - stream.s.avail_out);
    if (out.size() > maxOutput)
        throw Error(str("xz data decompresses to more than ", formatBytes(double(maxOutput))));
    return out;
}

std::string compressXz(std::string_view data, int preset)
{
    std::string out(lzma_stream_buffer_bound(data.size()), '\0');
    std::size_t written = 0;
    const lzma_ret ret =
        lzma_easy_buffer_encode(std::uint32_t(preset), LZMA_CHECK_CRC64, nullptr,
                                reinterpret_cast<const std::uint8_t*>(data.data()), data.size(),
                                reinterpret_cast<std::uint8_t*>(out.data()), &written, out.size());
    if (ret != LZMA_OK)
        throw Error("xz compression failed: " + describe(ret));
    out.resize(written);
    return out;
}

} // namespace hp::core
