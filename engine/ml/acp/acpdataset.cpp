// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/acpdataset.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/video/videoreader.h"
#include "ml/acp/detail/framesequence.h"
#include "ml/states/samplerng.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace hp::ml {
namespace {

std::vector<std::uint8_t> encode(const cv::Mat& rgb, const char* ext, std::vector<int> params)
{
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> bytes;
    if (!cv::imencode(ext, bgr, bytes, params))
        throw core::Error(core::str("could not encode a frame as ", ext));
    return bytes;
}

/// Index of `name` in `names`, appending it when new.
std::size_t intern(std::vector<std::string>& names, const std::string& name)
{
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end())
        return std::size_t(it - names.begin());
    names.push_back(name);
    return names.size() - 1;
}

} // namespace

AcpDataset AcpDataset::build(const std::vector<AcpVideoSource>& videos,
                             const AcpDatasetOptions& options, core::Feedback& feedback)
{
    struct Pending {
        std::size_t video;
        core::AcpFrame record;
    };
    std::vector<Pending> pending;
    for (std::size_t v = 0; v < videos.size(); ++v)
        for (core::AcpFrame& f : core::acpFrames(videos[v].detections, options.contactOnly))
            if (f.leftHand || f.rightHand)
                pending.push_back({v, std::move(f)});
    // Keep at most maxItems, evenly spread.
    if (options.maxItems > 0 && std::int64_t(pending.size()) > options.maxItems) {
        std::vector<Pending> kept;
        kept.reserve(std::size_t(options.maxItems));
        const double stride = double(pending.size()) / double(options.maxItems);
        for (std::int64_t i = 0; i < options.maxItems; ++i)
            kept.push_back(std::move(pending[std::size_t(double(i) * stride)]));
        pending = std::move(kept);
    }

    AcpDataset out;
    const double total = double(pending.size());
    std::size_t next = 0;
    for (std::size_t v = 0; v < videos.size(); ++v) {
        const AcpVideoSource& source = videos[v];
        std::vector<std::int64_t> indices;
        for (std::size_t i = next; i < pending.size() && pending[i].video == v; ++i)
            indices.push_back(pending[i].record.frame);
        if (indices.empty())
            continue;
        const std::size_t owner = intern(out.m_participants, source.participantId);
        const std::size_t video = intern(out.m_videos, source.videoId);
        detail::readFrames(source.media, indices, {options.width, options.height}, feedback,
                           [&](std::int64_t, const cv::Mat& rgb) {
                               out.m_encoded.push_back(encode(
                                   rgb, ".jpg", {cv::IMWRITE_JPEG_QUALITY, options.jpegQuality}));
                               out.m_records.push_back(std::move(pending[next].record));
                               out.m_owner.push_back(owner);
                               out.m_video.push_back(video);
                               ++next;
                               feedback.setProgress(double(next), total, "frames");
                           });
    }
    return out;
}

AcpDataset AcpDataset::fromImages(const std::vector<cv::Mat>& rgbImages,
                                  const std::vector<core::AcpFrame>& records,
                                  const std::vector<std::string>& participants)
{
    if (rgbImages.size() != records.size() || records.size() != participants.size())
        throw core::InvalidArgument("images", "images, records and participants differ in length");
    AcpDataset out;
    for (std::size_t i = 0; i < records.size(); ++i) {
        if (rgbImages[i].type() != CV_8UC3)
            throw core::InvalidArgument("images", core::str("image ", i, " is not 8-bit RGB"));
        out.m_encoded.push_back(encode(rgbImages[i], ".png", {cv::IMWRITE_PNG_COMPRESSION, 1}));
        out.m_records.push_back(records[i]);
        out.m_owner.push_back(intern(out.m_participants, participants[i]));
        out.m_video.push_back(intern(out.m_videos, participants[i]));
    }
    return out;
}

std::vector<std::string> AcpDataset::participants() const
{
    std::vector<std::string> out = m_participants;
    std::sort(out.begin(), out.end());
    return out;
}

cv::Mat AcpDataset::image(std::size_t i) const
{
    const cv::Mat bgr = cv::imdecode(m_encoded.at(i), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::Error(core::str("ACP item ", i, " (", videoId(i), " frame ", m_records[i].frame,
                                    "): stored image does not decode"));
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

std::size_t AcpDataset::memoryBytes() const noexcept
{
    std::size_t bytes = 0;
    for (const auto& e : m_encoded)
        bytes += e.size();
    return bytes;
}

std::vector<std::int64_t> AcpDataset::balancedOrder(std::int64_t count, SampleRng& rng) const
{
    std::vector<std::int64_t> out;
    if (empty() || count <= 0)
        return out;
    std::vector<double> perParticipant(m_participants.size(), 0);
    for (const std::size_t p : m_owner)
        perParticipant[p] += 1;
    std::vector<std::pair<double, std::int64_t>> keys(size());
    out.reserve(std::size_t(count));
    while (std::int64_t(out.size()) < count) {
        for (std::size_t i = 0; i < size(); ++i) {
            // log(u) / w with w = 1 / n_p: larger keys come first.
            const double u = std::max(rng.uniform(), 1e-300);
            keys[i] = {std::log(u) * perParticipant[m_owner[i]], std::int64_t(i)};
        }
        const std::size_t take = std::min<std::size_t>(size(), std::size_t(count) - out.size());
        std::partial_sort(keys.begin(), keys.begin() + std::ptrdiff_t(take), keys.end(),
                          [](const auto& a, const auto& b) { return a.first > b.first; });
        for (std::size_t i = 0; i < take; ++i)
            out.push_back(keys[i].second);
    }
    return out;
}

std::vector<std::int64_t> AcpDataset::uniformDraw(std::int64_t count, SampleRng& rng) const
{
    std::vector<std::int64_t> out;
    if (empty())
        return out;
    for (std::int64_t i = 0; i < count; ++i)
        out.push_back(rng.index(std::int64_t(size())));
    return out;
}

} // namespace hp::ml
