// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/embedding/cropembedding.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <functional>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

/// Embeds `count` crops in batches of `batch` but never a crop alone when batch > 1: LibTorch's
/// CPU convolution of a single image takes another path whose results differ in the last bits,
/// so a lone last crop would embed differently in a sharded run than in the whole one (and
/// `merge-shards` could not reproduce the unsharded file). Such a crop runs beside a copy.
std::vector<float> embedWithoutLoneCrop(Embedder& embedder, int batch, std::int64_t count,
                                        const std::function<cv::Mat(std::int64_t)>& crop,
                                        core::Feedback& feedback)
{
    if (count == 0)
        return {};
    const bool pad = batch > 1 && count % batch == 1;
    std::vector<float> values = embedder.embed(
        count + pad, [&](std::int64_t i) { return crop(std::min(i, count - 1)); }, feedback);
    values.resize(std::size_t(count) * std::size_t(embedder.dim()));
    return values;
}

} // namespace

CropEmbeddings embedStripCrops(Embedder& embedder, int batch, const std::vector<TrackStrip>& strips,
                               bool hands, const core::Shard& shard, core::Feedback& feedback)
{
    struct Crop {
        const TrackStrip* strip;
        int k;
    };
    std::vector<Crop> crops;
    CropEmbeddings out;
    out.dim = embedder.dim();
    for (const auto& s : strips) {
        if ((hands && s.handStrip.empty()) || !shard.contains(s.video))
            continue;
        for (int k = 0; k < s.length; ++k) {
            crops.push_back({&s, k});
            out.index.push_back({core::str(s.name, "/", k), s.name, s.video, s.participant, k});
        }
    }
    StripCache cache(std::size_t(256) << 20);
    out.values = embedWithoutLoneCrop(
        embedder, batch, std::int64_t(crops.size()),
        [&](std::int64_t i) {
            const Crop& c = crops[std::size_t(i)];
            const auto strip =
                cache.strip(hands ? c.strip->handStrip : c.strip->objectStrip, c.strip->length);
            return stripCrop(*strip, c.k).clone();
        },
        feedback);
    return out;
}

CropEmbeddings embedImageFiles(Embedder& embedder, int batch, const std::vector<fs::path>& files,
                               core::Feedback& feedback)
{
    CropEmbeddings out;
    out.dim = embedder.dim();
    for (const auto& f : files)
        out.index.push_back({f.filename().string(), "", "", "", -1});
    out.values = embedWithoutLoneCrop(
        embedder, batch, std::int64_t(files.size()),
        [&](std::int64_t i) { return readRgbImage(files[std::size_t(i)]); }, feedback);
    return out;
}

std::vector<fs::path> listImageFiles(const fs::path& dir)
{
    if (!fs::is_directory(dir))
        throw core::FileError(dir, "is not a folder");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string ext = core::toLower(entry.path().extension().string());
        if (entry.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png"))
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
        throw core::FileError(dir, "holds no .jpg or .png images");
    return files;
}

cv::Mat readRgbImage(const fs::path& file)
{
    const std::string bytes = core::readFile(file, std::uint64_t(256) << 20);
    const cv::Mat bgr =
        cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, (void*)bytes.data()), cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::FileError(file, "not a decodable image");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

} // namespace hp::ml
