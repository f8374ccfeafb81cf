// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"
#include "core/roi/roiregion.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace hp::core {

/// What a frame's annotation says about each pixel, as bit flags in one CV_8UC1 image (the
/// "ROI raster"): the four category positives, uncertain (ignored), hand (ignored) and the
/// slack band. Every GT layer is a lookup of these bits (gtLayer()).
enum RoiBit : std::uint8_t {
    kRoiCategoryBits = 0x0f, ///< bit (c - 1): a positive of category c
    kRoiUncertainBit = 0x10,
    kRoiHandBit = 0x20,
    kRoiBandBit = 0x40, ///< within kRoiSlackBand of a region's geometry
};
constexpr std::uint8_t roiCategoryBit(int category) noexcept
{
    return std::uint8_t(1u << unsigned(category - 1));
}

/// The GT mask values (reference §6.1).
inline constexpr std::uint8_t kGtNegative = 0;
inline constexpr std::uint8_t kGtIgnored = 64;
inline constexpr std::uint8_t kGtHand = 128;
inline constexpr std::uint8_t kGtPositive = 255;

/// A GT layer: category "1".."4" or "1234" (all) and slack 0 or 20 (GT{slack}_cat{category}).
struct GtLayerId {
    std::string category;
    int slack = 0;
    friend auto operator<=>(const GtLayerId&, const GtLayerId&) = default;
    /// "GT20_cat1234", the layer's folder name.
    std::string folder() const;
};
/// The ten layers in the order of the dataset's folder list (GT0 then GT20, 1, 2, 3, 4, 1234).
const std::vector<GtLayerId>& gtLayerIds();

/// Calls `span(row, first, last)` for each run of pixels [first, last] of row `row` whose
/// centre lies inside the polygon `points` (closed, even-odd rule), clipped to `size`.
/// Rows are visited in increasing order. Any number of vertices (3 or more to cover anything).
void forEachPolygonSpan(std::span<const Vec2> points, cv::Size size,
                        const std::function<void(int, int, int)>& span);

/// Calls `span(row, first, last)` for the pixels whose centre lies within `radius` of the
/// segment a-b (a capsule: round ends), clipped to `size`. a == b gives a disc.
void forEachCapsuleSpan(Vec2 a, Vec2 b, double radius, cv::Size size,
                        const std::function<void(int, int, int)>& span);

/// A zeroed raster of `size` (CV_8UC1).
cv::Mat emptyRoiRaster(cv::Size size);

/// Paints one region into `raster` (CV_8UC1 flags, modified in place):
///  - Polygon: fills the outline with its category bit (uncertain when category 0), and
///    marks the band within kRoiSlackBand of the outline;
///  - Polyline, Brush: covers the stroke of `width` with its category bit (uncertain for 0)
///    and marks the band within width/2 + kRoiSlackBand of the line;
///  - Brush with erase: clears its category bit (uncertain and hand bits for category 0)
///    under the stroke; the band stays;
///  - Hand: fills the outline with the hand bit (no band).
/// Validates the region first (validateRoiRegion); throws InvalidArgument.
void paintRoiRegion(cv::Mat& raster, const RoiRegion& region);

/// Paints `regions` in order onto `raster` (later strokes erase or paint over earlier ones).
void paintRoiRegions(cv::Mat& raster, std::span<const RoiRegion> regions);

/// The GT mask of `layer` from a raster (CV_8UC1 0/64/128/255, same size), with the
/// precedence 255 > 64 > 128 > 0:
///  - 255 where the pixel is a positive of the layer's category (any category for "1234");
///  - 64 where it is a positive of another category, or uncertain;
///  - 128 where it is a hand;
///  - for slack 20, 64 where it would be 0 but lies in the band.
/// These rules keep the invariants of the released masks (identical 0, 128 and 255 ∪ 64 sets
/// across categories; GT20 = GT0 plus band pixels). Throws InvalidArgument for a bad layer.
cv::Mat gtLayer(const cv::Mat& raster, const GtLayerId& layer);

/// The raster that reproduces given GT masks (e.g. the released ones): category bits from the
/// 255 pixels of GT0_cat1..4, uncertain from the 64 pixels of GT0_cat1234, hands from its 128
/// pixels, the band from the pixels that are 0 in GT0_cat1234 and 64 in GT20_cat1234. With all
/// of GT0_cat1..4 and GT0_cat1234 given, gtLayer() of the result is pixel-identical to each
/// GT0 input, and with GT20_cat1234 to each GT20 input (the masks are consistent, §6.1).
///
/// `layers` must hold GT0_cat1234 and masks of one size, 8-bit, values 0/64/128/255; a missing
/// GT0_catN takes the category from nothing (its positives are lost). Throws FileError naming
/// `source` and the layer for a missing GT0_cat1234, size mismatch or other pixel value.
cv::Mat roiRasterFromGtLayers(const std::map<GtLayerId, cv::Mat>& layers,
                              const std::filesystem::path& source);

/// Pixel counts of one layer: {negatives, ignored, hands, positives}.
std::array<std::int64_t, 4> gtLayerCounts(const cv::Mat& mask);

} // namespace hp::core
