// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/strips.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hp::ml {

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

std::shared_ptr<const cv::Mat> StripCache::strip(const std::filesystem::path& path, int length)
{
    const std::string key = path.string();
    {
        std::lock_guard lock(m_mutex);
        if (auto it = m_entries.find(key); it != m_entries.end()) {
            m_recent.splice(m_recent.begin(), m_recent, it->second.position);
            return it->second.image;
        }
    }
    // Decode from bytes read with the project's bounded reader (clear errors, no surprises).
    const std::string data = core::readFile(path, std::uint64_t(256) << 20);
    cv::Mat bgr =
        cv::imdecode(cv::Mat(1, int(data.size()), CV_8UC1, (void*)data.data()), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::FileError(path, "not a decodable image");
    if (bgr.cols != bgr.rows * length)
        throw core::FileError(path, core::str("strip is ", bgr.cols, "x", bgr.rows, ", expected ",
                                              length, " crops of ", bgr.rows, " px"));
    auto rgb = std::make_shared<cv::Mat>();
    cv::cvtColor(bgr, *rgb, cv::COLOR_BGR2RGB);
    const std::size_t size = rgb->total() * rgb->elemSize();
    std::lock_guard lock(m_mutex);
    if (auto it = m_entries.find(key); it != m_entries.end())
        return it->second.image; // another thread decoded it meanwhile
    if (size <= m_maxBytes) {
        m_recent.push_front(key);
        m_entries.emplace(key, Entry{rgb, m_recent.begin()});
        m_bytes += size;
        while (m_bytes > m_maxBytes && !m_recent.empty()) {
            auto victim = m_entries.find(m_recent.back());
            m_bytes -= victim->second.image->total() * victim->second.image->elemSize();
            m_entries.erase(victim);
            m_recent.pop_back();
        }
    }
    return rgb;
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
