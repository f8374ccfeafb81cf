// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/strips.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <csetjmp>
#include <cstdio> // before jpeglib.h, which uses FILE
#include <cstring>

#include <jpeglib.h>

namespace hp::ml {

namespace {

/// libjpeg's error manager, reporting through longjmp instead of exit(); warnings (corrupt
/// or truncated data, which libjpeg would paper over with grey) are failures too.
struct JpegErrors {
    jpeg_error_mgr manager; // first member: libjpeg hands back &manager as info->err
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
    bool warned;
};

[[noreturn]] void jpegFail(j_common_ptr info)
{
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    info->err->format_message(info, errors->message);
    std::longjmp(errors->jump, 1);
}

void jpegMessage(j_common_ptr info, int level)
{
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    if (level < 0 && !errors->warned) {
        errors->warned = true;
        info->err->format_message(info, errors->message);
    }
}

/// Creates `info` reporting to `errors` (failures longjmp to errors.jump, which the caller
/// sets right after).
void createDecompress(jpeg_decompress_struct& info, JpegErrors& errors)
{
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = jpegFail;
    errors.manager.emit_message = jpegMessage;
    errors.warned = false;
    jpeg_create_decompress(&info);
}

/// Points `info` at `data` and reads the header (after the caller's setjmp).
void readHeader(jpeg_decompress_struct& info, const std::string& data)
{
    jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(data.data()),
                 static_cast<unsigned long>(data.size()));
    jpeg_read_header(&info, TRUE);
}

/// The size and colour space of a JPEG; false with errors.message when it is not readable.
/// No C++ object lives across the setjmp.
bool readJpegHeader(const std::string& data, int& width, int& height, J_COLOR_SPACE& space,
                    JpegErrors& errors)
{
    jpeg_decompress_struct info;
    createDecompress(info, errors);
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    readHeader(info, data);
    width = int(info.image_width);
    height = int(info.image_height);
    space = info.jpeg_color_space;
    jpeg_destroy_decompress(&info);
    return !errors.warned;
}

/// Decodes columns [x0, x0 + width) of every row of a JPEG as RGB into `out` (height rows of
/// width * 3 bytes), through `scanline` (image width * 3 bytes). libjpeg-turbo's
/// jpeg_crop_scanline widens the range to whole iMCUs; only the asked-for columns are copied.
bool decodeJpegColumns(const std::string& data, int x0, int width, std::uint8_t* out,
                       std::uint8_t* scanline, JpegErrors& errors)
{
    jpeg_decompress_struct info;
    createDecompress(info, errors);
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    readHeader(info, data);
    info.out_color_space = JCS_EXT_RGB;
    jpeg_start_decompress(&info);
    JDIMENSION left = JDIMENSION(x0), columns = JDIMENSION(width);
    jpeg_crop_scanline(&info, &left, &columns);
    const std::size_t skip = std::size_t(x0) - left;
    while (info.output_scanline < info.output_height) {
        const std::size_t y = info.output_scanline;
        JSAMPROW row = scanline;
        jpeg_read_scanlines(&info, &row, 1);
        std::memcpy(out + y * std::size_t(width) * 3, scanline + skip * 3, std::size_t(width) * 3);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return !errors.warned;
}

std::string readStripFile(const std::filesystem::path& path)
{
    // The project's bounded reader: clear errors, no surprises.
    return core::readFile(path, std::uint64_t(256) << 20);
}

void checkStripSize(const std::filesystem::path& path, int width, int height, int length)
{
    if (width != height * length)
        throw core::FileError(path, core::str("strip is ", width, "x", height, ", expected ",
                                              length, " crops of ", height, " px"));
}

/// The whole strip, RGB, through OpenCV (any format it reads).
cv::Mat decodeWhole(const std::filesystem::path& path, const std::string& data, int length)
{
    const cv::Mat bgr =
        cv::imdecode(cv::Mat(1, int(data.size()), CV_8UC1, (void*)data.data()), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::FileError(path, "not a decodable image");
    checkStripSize(path, bgr.cols, bgr.rows, length);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

/// Crops first..last of a strip side by side (RGB): JPEG decoded over those columns only,
/// anything else (or a CMYK JPEG, which libjpeg does not turn into RGB) decoded whole.
cv::Mat decodeCropRange(const std::filesystem::path& path, const std::string& data, int length,
                        int first, int last)
{
    const bool jpeg =
        data.size() > 2 && std::uint8_t(data[0]) == 0xFF && std::uint8_t(data[1]) == 0xD8;
    JpegErrors errors;
    int width = 0, height = 0;
    J_COLOR_SPACE space = JCS_UNKNOWN;
    if (jpeg && !readJpegHeader(data, width, height, space, errors))
        throw core::FileError(path, core::str("corrupt JPEG: ", errors.message));
    if (!jpeg || space == JCS_CMYK || space == JCS_YCCK) {
        const cv::Mat whole = decodeWhole(path, data, length);
        const int side = whole.rows;
        return whole(cv::Rect(side * first, 0, side * (last - first + 1), side));
    }
    checkStripSize(path, width, height, length);
    // One MCU (at most 4 x 8 = 32 px wide) of context on each side that is not the image edge.
    constexpr int kMargin = 32;
    const int side = height;
    const int x0 = std::max(0, side * first - kMargin);
    const int x1 = std::min(width, side * (last + 1) + kMargin);
    cv::Mat range(height, x1 - x0, CV_8UC3);
    std::vector<std::uint8_t> scanline(std::size_t(width) * 3);
    if (!decodeJpegColumns(data, x0, x1 - x0, range.data, scanline.data(), errors))
        throw core::FileError(path, core::str("corrupt JPEG: ", errors.message));
    return range(cv::Rect(side * first - x0, 0, side * (last - first + 1), side));
}

} // namespace

void validateStrips(const std::vector<TrackStrip>& strips)
{
    for (const TrackStrip& s : strips) {
        auto fail = [&](const std::string& reason) {
            throw core::InvalidArgument("segment " + s.name, reason);
        };
        if (s.length < 1)
            fail("has no crops");
        if (s.objects.size() != std::size_t(s.length) || s.hands.size() != std::size_t(s.length))
            fail(core::str("metadata for ", s.objects.size(), " samples, strip length ", s.length));
        int previous = -1;
        for (int k : s.handValid) {
            if (k <= previous || k >= s.length || !s.hands[std::size_t(k)])
                fail("hand_valid_indices disagree with its hands");
            previous = k;
        }
    }
}

StripCache::StripCache(std::size_t maxBytes)
    : m_maxBytes(maxBytes)
{
}

std::size_t StripCache::bytes() const
{
    std::lock_guard lock(m_mutex);
    return m_bytes;
}

std::shared_ptr<const cv::Mat> StripCache::findLocked(const std::string& key)
{
    const auto it = m_entries.find(key);
    if (it == m_entries.end())
        return nullptr;
    m_recent.splice(m_recent.begin(), m_recent, it->second.position);
    return it->second.image;
}

std::shared_ptr<const cv::Mat> StripCache::insertLocked(const std::string& key,
                                                        std::shared_ptr<const cv::Mat> image)
{
    if (auto it = m_entries.find(key); it != m_entries.end())
        return it->second.image; // another thread decoded it meanwhile
    const std::size_t size = image->total() * image->elemSize();
    if (size > m_maxBytes)
        return image;
    m_recent.push_front(key);
    m_entries.emplace(key, Entry{image, m_recent.begin()});
    m_bytes += size;
    while (m_bytes > m_maxBytes && !m_recent.empty()) {
        auto victim = m_entries.find(m_recent.back());
        m_bytes -= victim->second.image->total() * victim->second.image->elemSize();
        m_entries.erase(victim);
        m_recent.pop_back();
    }
    return image;
}

std::shared_ptr<const cv::Mat> StripCache::strip(const std::filesystem::path& path, int length)
{
    const std::string key = path.string();
    {
        std::lock_guard lock(m_mutex);
        if (auto image = findLocked(key))
            return image;
    }
    const std::string data = readStripFile(path);
    auto rgb = std::make_shared<const cv::Mat>(decodeWhole(path, data, length));
    std::lock_guard lock(m_mutex);
    return insertLocked(key, std::move(rgb));
}

std::vector<cv::Mat> StripCache::crops(const std::filesystem::path& path, int length,
                                       const std::vector<int>& ks)
{
    for (int k : ks)
        if (k < 0 || k >= length)
            throw core::InvalidArgument(path.string(),
                                        core::str("crop ", k, " of a strip of ", length));
    const std::string prefix = path.string() + '#';
    std::vector<cv::Mat> out(ks.size());
    int first = length, last = -1; // the range of crops not cached
    {
        std::lock_guard lock(m_mutex);
        for (std::size_t i = 0; i < ks.size(); ++i) {
            if (auto image = findLocked(prefix + std::to_string(ks[i]))) {
                out[i] = *image;
            } else {
                first = std::min(first, ks[i]);
                last = std::max(last, ks[i]);
            }
        }
    }
    if (last < 0)
        return out;
    const std::string data = readStripFile(path);
    const cv::Mat decoded = decodeCropRange(path, data, length, first, last);
    const int side = decoded.rows;
    std::lock_guard lock(m_mutex);
    for (std::size_t i = 0; i < ks.size(); ++i) {
        if (!out[i].empty())
            continue;
        auto crop = std::make_shared<const cv::Mat>(
            decoded(cv::Rect(side * (ks[i] - first), 0, side, side)).clone());
        out[i] = *insertLocked(prefix + std::to_string(ks[i]), std::move(crop));
    }
    return out;
}

cv::Mat stripCrop(const cv::Mat& strip, int k)
{
    const int side = strip.rows;
    return strip(cv::Rect(side * k, 0, side, side));
}

void writeStrip(const std::filesystem::path& path, const std::vector<cv::Mat>& rgbCrops)
{
    if (rgbCrops.empty())
        throw core::FileError(path, "a strip needs at least one crop");
    cv::Mat strip;
    cv::hconcat(rgbCrops, strip);
    cv::Mat bgr;
    cv::cvtColor(strip, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> bytes;
    const std::string ext = core::toLower(path.extension().string());
    const std::vector<int> params =
        ext == ".png" ? std::vector<int>{} : std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95};
    if (!cv::imencode(ext == ".png" ? ".png" : ".jpg", bgr, bytes, params))
        throw core::FileError(path, "cannot encode the strip");
    core::writeFileAtomic(
        path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

} // namespace hp::ml
