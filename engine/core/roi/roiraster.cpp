// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/roi/roiraster.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

namespace hp::core {
namespace {

/// First and last pixel whose centre lies in [lo, hi] (closed), clipped to [0, n - 1].
bool pixelRange(double lo, double hi, int n, int& first, int& last)
{
    first = int(std::max(0.0, std::ceil(lo - 0.5)));
    last = int(std::min(double(n - 1), std::floor(hi - 0.5)));
    return first <= last;
}

/// The x interval where lo <= alpha * x + beta <= hi; false when empty.
bool linearInterval(double alpha, double beta, double lo, double hi, double& from, double& to)
{
    if (alpha == 0) {
        from = -INFINITY;
        to = INFINITY;
        return beta >= lo && beta <= hi;
    }
    from = (lo - beta) / alpha;
    to = (hi - beta) / alpha;
    if (from > to)
        std::swap(from, to);
    return true;
}

void orSpan(cv::Mat& raster, int row, int first, int last, std::uint8_t bits)
{
    std::uint8_t* p = raster.ptr<std::uint8_t>(row);
    for (int x = first; x <= last; ++x)
        p[x] |= bits;
}

void clearSpan(cv::Mat& raster, int row, int first, int last, std::uint8_t bits)
{
    std::uint8_t* p = raster.ptr<std::uint8_t>(row);
    const auto keep = std::uint8_t(~bits);
    for (int x = first; x <= last; ++x)
        p[x] &= keep;
}

/// Covers the line through `points` (closed when `closed`) with capsules of `radius`.
void forEachStrokeSpan(std::span<const Vec2> points, bool closed, double radius, cv::Size size,
                       const std::function<void(int, int, int)>& span)
{
    if (points.size() == 1) {
        forEachCapsuleSpan(points[0], points[0], radius, size, span);
        return;
    }
    for (std::size_t k = 0; k + 1 < points.size(); ++k)
        forEachCapsuleSpan(points[k], points[k + 1], radius, size, span);
    if (closed && points.size() > 2)
        forEachCapsuleSpan(points.back(), points.front(), radius, size, span);
}

std::uint8_t layerValue(std::uint8_t bits, std::uint8_t positive, int slack)
{
    if (bits & positive)
        return kGtPositive;
    if ((bits & (kRoiCategoryBits | kRoiUncertainBit)) != 0)
        return kGtIgnored;
    if (bits & kRoiHandBit)
        return kGtHand;
    if (slack > 0 && (bits & kRoiBandBit))
        return kGtIgnored;
    return kGtNegative;
}

} // namespace

std::string GtLayerId::folder() const
{
    return str("GT", slack, "_cat", category);
}

const std::vector<GtLayerId>& gtLayerIds()
{
    static const std::vector<GtLayerId> kIds = [] {
        std::vector<GtLayerId> ids;
        for (int slack : {0, 20})
            for (const char* category : {"1", "1234", "2", "3", "4"})
                ids.push_back({category, slack});
        return ids;
    }();
    return kIds;
}

void forEachPolygonSpan(std::span<const Vec2> points, cv::Size size,
                        const std::function<void(int, int, int)>& span)
{
    struct Edge {
        int firstRow, lastRow;
        double x0, y0, slope;
    };
    std::vector<Edge> edges;
    edges.reserve(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        Vec2 a = points[k], b = points[(k + 1) % points.size()];
        if (a.y == b.y)
            continue;
        if (a.y > b.y)
            std::swap(a, b);
        // Rows whose centre y satisfies a.y <= y < b.y (half-open: shared vertices count once).
        const int first = int(std::max(0.0, std::ceil(a.y - 0.5)));
        const int last = int(std::min(double(size.height - 1), std::ceil(b.y - 0.5) - 1));
        if (first <= last)
            edges.push_back({first, last, a.x, a.y, (b.x - a.x) / (b.y - a.y)});
    }
    if (edges.empty())
        return;
    std::sort(edges.begin(), edges.end(),
              [](const Edge& l, const Edge& r) { return l.firstRow < r.firstRow; });
    std::vector<const Edge*> active;
    std::vector<double> xs;
    std::size_t next = 0;
    int lastRow = 0;
    for (const Edge& e : edges)
        lastRow = std::max(lastRow, e.lastRow);
    for (int row = edges.front().firstRow; row <= lastRow; ++row) {
        while (next < edges.size() && edges[next].firstRow == row)
            active.push_back(&edges[next++]);
        std::erase_if(active, [row](const Edge* e) { return e->lastRow < row; });
        if (active.empty()) {
            if (next < edges.size())
                row = edges[next].firstRow - 1;
            continue;
        }
        const double yc = row + 0.5;
        xs.clear();
        for (const Edge* e : active)
            xs.push_back(e->x0 + (yc - e->y0) * e->slope);
        std::sort(xs.begin(), xs.end());
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
            // Centres in [xs[k], xs[k+1]): the right edge is open, like the row rule.
            const int first = int(std::max(0.0, std::ceil(xs[k] - 0.5)));
            const int last = int(std::min(double(size.width - 1), std::ceil(xs[k + 1] - 0.5) - 1));
            if (first <= last)
                span(row, first, last);
        }
    }
}

void forEachCapsuleSpan(Vec2 a, Vec2 b, double radius, cv::Size size,
                        const std::function<void(int, int, int)>& span)
{
    if (!(radius > 0))
        return;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double length2 = dx * dx + dy * dy;
    const double length = std::sqrt(length2);
    int firstRow = 0, lastRow = 0;
    if (!pixelRange(std::min(a.y, b.y) - radius, std::max(a.y, b.y) + radius, size.height, firstRow,
                    lastRow))
        return;
    const double r2 = radius * radius;
    for (int row = firstRow; row <= lastRow; ++row) {
        const double yc = row + 0.5;
        double lo = INFINITY, hi = -INFINITY;
        for (const Vec2& end : {a, b}) {
            const double ey = yc - end.y;
            if (ey * ey <= r2) {
                const double half = std::sqrt(r2 - ey * ey);
                lo = std::min(lo, end.x - half);
                hi = std::max(hi, end.x + half);
            }
        }
        if (length2 > 0) {
            // Along the segment: 0 <= d.(p - a) <= |d|^2; across it: |n.(p - a)| <= r |d|.
            double f1, t1, f2, t2;
            const bool along = linearInterval(dx, (yc - a.y) * dy - a.x * dx, 0, length2, f1, t1);
            const bool across = linearInterval(-dy, (yc - a.y) * dx + a.x * dy, -radius * length,
                                               radius * length, f2, t2);
            if (along && across && std::max(f1, f2) <= std::min(t1, t2)) {
                lo = std::min(lo, std::max(f1, f2));
                hi = std::max(hi, std::min(t1, t2));
            }
        }
        int first = 0, last = 0;
        if (lo <= hi && pixelRange(lo, hi, size.width, first, last))
            span(row, first, last);
    }
}

cv::Mat emptyRoiRaster(cv::Size size)
{
    return cv::Mat::zeros(size, CV_8UC1);
}

void paintRoiRegion(cv::Mat& raster, const RoiRegion& region)
{
    validateRoiRegion(region, "region");
    if (raster.type() != CV_8UC1 || raster.empty())
        throw InvalidArgument("raster", "expected a CV_8UC1 ROI raster");
    const cv::Size size = raster.size();
    const std::uint8_t bit = region.category == kRoiNoCategory ? std::uint8_t(kRoiUncertainBit)
                                                               : roiCategoryBit(region.category);
    const auto paint = [&](std::uint8_t bits) {
        return [&raster, bits](int row, int first, int last) {
            orSpan(raster, row, first, last, bits);
        };
    };
    switch (region.shape) {
    case RoiShape::Hand:
        forEachPolygonSpan(region.points, size, paint(kRoiHandBit));
        break;
    case RoiShape::Polygon:
        forEachStrokeSpan(region.points, true, kRoiSlackBand, size, paint(kRoiBandBit));
        forEachPolygonSpan(region.points, size, paint(bit));
        break;
    case RoiShape::Polyline:
    case RoiShape::Brush:
        if (region.erase) {
            const std::uint8_t cleared = region.category == kRoiNoCategory
                                             ? std::uint8_t(kRoiUncertainBit | kRoiHandBit)
                                             : bit;
            forEachStrokeSpan(region.points, false, region.width / 2, size,
                              [&](int row, int first, int last) {
                                  clearSpan(raster, row, first, last, cleared);
                              });
            break;
        }
        forEachStrokeSpan(region.points, false, region.width / 2 + kRoiSlackBand, size,
                          paint(kRoiBandBit));
        forEachStrokeSpan(region.points, false, region.width / 2, size, paint(bit));
        break;
    }
}

void paintRoiRegions(cv::Mat& raster, std::span<const RoiRegion> regions)
{
    for (const RoiRegion& r : regions)
        paintRoiRegion(raster, r);
}

cv::Mat gtLayer(const cv::Mat& raster, const GtLayerId& layer)
{
    if (raster.type() != CV_8UC1)
        throw InvalidArgument("raster", "expected a CV_8UC1 ROI raster");
    if (layer.slack != 0 && layer.slack != 20)
        throw InvalidArgument("slack", str(layer.slack, " is not 0 or 20"));
    std::uint8_t positive = 0;
    if (layer.category == "1234")
        positive = kRoiCategoryBits;
    else if (layer.category.size() == 1 && layer.category[0] >= '1' && layer.category[0] <= '4')
        positive = roiCategoryBit(layer.category[0] - '0');
    else
        throw InvalidArgument("category",
                              str("'", printable(layer.category), "' is not 1, 2, 3, 4 or 1234"));
    cv::Mat lut(1, 256, CV_8UC1);
    for (int v = 0; v < 256; ++v)
        lut.at<std::uint8_t>(v) = layerValue(std::uint8_t(v), positive, layer.slack);
    cv::Mat out;
    cv::LUT(raster, lut, out);
    return out;
}

cv::Mat roiRasterFromGtLayers(const std::map<GtLayerId, cv::Mat>& layers,
                              const std::filesystem::path& source)
{
    const auto base = layers.find(GtLayerId{"1234", 0});
    if (base == layers.end())
        throw FileError(source, "no GT0_cat1234 layer (needed to rebuild the regions)");
    const cv::Size size = base->second.size();
    cv::Mat invalid(1, 256, CV_8UC1, cv::Scalar(1)), flagged;
    for (std::uint8_t v : {kGtNegative, kGtIgnored, kGtHand, kGtPositive})
        invalid.at<std::uint8_t>(v) = 0;
    for (const auto& [id, mask] : layers) {
        if (mask.type() != CV_8UC1 || mask.size() != size)
            throw FileError(source, str(id.folder(), " is not an 8-bit mask of ", size.width, "x",
                                        size.height));
        cv::LUT(mask, invalid, flagged);
        if (cv::countNonZero(flagged) == 0)
            continue;
        std::vector<cv::Point> where;
        cv::findNonZero(flagged, where);
        const cv::Point p = *std::min_element(where.begin(), where.end(), [](auto a, auto b) {
            return std::pair(a.y, a.x) < std::pair(b.y, b.x);
        });
        throw FileError(source, str(id.folder(), ": pixel (", p.x, ", ", p.y, ") has value ",
                                    int(mask.at<std::uint8_t>(p)), "; masks hold 0, 64, 128, 255"));
    }
    // Each comparison is 0/255; AND with a bit gives 0/bit, OR collects the bits.
    const auto bitWhere = [](const cv::Mat& condition, std::uint8_t bit) {
        cv::Mat out;
        cv::bitwise_and(condition, cv::Scalar(bit), out);
        return out;
    };
    const cv::Mat& all = base->second;
    cv::Mat raster = bitWhere(all == kGtIgnored, kRoiUncertainBit);
    cv::bitwise_or(raster, bitWhere(all == kGtHand, kRoiHandBit), raster);
    if (const auto band = layers.find(GtLayerId{"1234", 20}); band != layers.end())
        cv::bitwise_or(raster,
                       bitWhere((all == kGtNegative) & (band->second == kGtIgnored), kRoiBandBit),
                       raster);
    for (int c = 1; c <= kRoiCategoryCount; ++c)
        if (const auto layer = layers.find(GtLayerId{std::to_string(c), 0}); layer != layers.end())
            cv::bitwise_or(raster, bitWhere(layer->second == kGtPositive, roiCategoryBit(c)),
                           raster);
    return raster;
}

std::array<std::int64_t, 4> gtLayerCounts(const cv::Mat& mask)
{
    std::array<std::int64_t, 4> counts{};
    for (int y = 0; y < mask.rows; ++y) {
        const std::uint8_t* p = mask.ptr<std::uint8_t>(y);
        for (int x = 0; x < mask.cols; ++x) {
            switch (p[x]) {
            case kGtNegative:
                ++counts[0];
                break;
            case kGtIgnored:
                ++counts[1];
                break;
            case kGtHand:
                ++counts[2];
                break;
            default:
                ++counts[3];
            }
        }
    }
    return counts;
}

} // namespace hp::core
