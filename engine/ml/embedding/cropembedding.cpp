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
/// `merge-shards` could not reproduce the unsharded file). Such a crop runs beside a copy,
/// whose row is not passed on.
void embedWithoutLoneCrop(Embedder& embedder, int batch, std::int64_t count,
                          const std::function<cv::Mat(std::int64_t)>& crop,
                          const EmbeddingRowSink& sink, core::Feedback& feedback)
{
    if (count == 0)
        return;
    const bool pad = batch > 1 && count % batch == 1;
    const std::size_t dim = std::size_t(embedder.dim());
    std::size_t left = std::size_t(count) * dim;
    embedder.embed(
        count + pad, [&](std::int64_t i) { return crop(std::min(i, count - 1)); },
        [&](std::span<const float> rows) {
            rows = rows.first(std::min(rows.size(), left));
            left -= rows.size();
            sink(rows);
        },
        feedback);
}

struct StripCropRef {
    const TrackStrip* strip;
    int k;
};

std::vector<StripCropRef> stripCrops(const std::vector<TrackStrip>& strips, bool hands,
                                     const core::Shard& shard)
{
    std::vector<StripCropRef> crops;
    for (const auto& s : strips)
        if (!(hands && s.handStrip.empty()) && shard.contains(s.video))
            for (int k = 0; k < s.length; ++k)
                crops.push_back({&s, k});
    return crops;
}

} // namespace

std::vector<EmbeddingIndexRow> stripCropIndex(const std::vector<TrackStrip>& strips, bool hands,
                                              const core::Shard& shard)
{
    std::vector<EmbeddingIndexRow> index;
    for (const StripCropRef& c : stripCrops(strips, hands, shard))
        index.push_back({core::str(c.strip->name, "/", c.k), c.strip->name, c.strip->video,
                         c.strip->participant, c.k});
    return index;
}

void embedStripCrops(Embedder& embedder, int batch, const std::vector<TrackStrip>& strips,
                     bool hands, const core::Shard& shard, const EmbeddingRowSink& sink,
                     core::Feedback& feedback)
{
    const std::vector<StripCropRef> crops = stripCrops(strips, hands, shard);
    StripCache cache(std::size_t(256) << 20);
    embedWithoutLoneCrop(
        embedder, batch, std::int64_t(crops.size()),
        [&](std::int64_t i) {
            const StripCropRef& c = crops[std::size_t(i)];
            const auto strip =
                cache.strip(hands ? c.strip->handStrip : c.strip->objectStrip, c.strip->length);
            return stripCrop(*strip, c.k).clone();
        },
        sink, feedback);
}

std::vector<EmbeddingIndexRow> imageFileIndex(const std::vector<fs::path>& files)
{
    std::vector<EmbeddingIndexRow> index;
    for (const auto& f : files)
        index.push_back({f.filename().string(), "", "", "", -1});
    return index;
}

void embedImageFiles(Embedder& embedder, int batch, const std::vector<fs::path>& files,
                     const EmbeddingRowSink& sink, core::Feedback& feedback)
{
    embedWithoutLoneCrop(
        embedder, batch, std::int64_t(files.size()),
        [&](std::int64_t i) { return readRgbImage(files[std::size_t(i)]); }, sink, feedback);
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
