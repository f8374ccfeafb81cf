// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/roi/roicoco.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/roi/roiraster.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

using nlohmann::json;

namespace hp::core {
namespace {

constexpr int kMaxSide = 16384;
constexpr int kDiscSides = 16;

struct CategoryInfo {
    int id;
    const char* name;
    const char* supercategory;
};
constexpr CategoryInfo kCategories[] = {
    {1, "COCO Objects", "object"},
    {2, "Non-COCO Objects", "object"},
    {3, "COCO Parts", "part"},
    {4, "Non-COCO Parts", "part"},
    {kCocoHandCategory, "hand", "ignore"},
    {kCocoUncertainCategory, "uncertain", "ignore"},
    {kCocoBandCategory, "slack band", "ignore"},
};

/// The raster bit of a COCO category id.
std::uint8_t bitOfCategory(int id)
{
    if (id >= 1 && id <= kRoiCategoryCount)
        return roiCategoryBit(id);
    if (id == kCocoHandCategory)
        return kRoiHandBit;
    if (id == kCocoUncertainCategory)
        return kRoiUncertainBit;
    return kRoiBandBit;
}

int categoryOfRegion(const RoiRegion& r)
{
    if (r.shape == RoiShape::Hand)
        return kCocoHandCategory;
    return r.category == kRoiNoCategory ? kCocoUncertainCategory : r.category;
}

json flat(std::span<const Vec2> points)
{
    json out = json::array();
    for (const Vec2& p : points) {
        out.push_back(p.x);
        out.push_back(p.y);
    }
    return out;
}

/// The union-of-polygons form of a stroke: a rectangle per segment, a 16-gon per vertex.
json strokePolygons(const RoiRegion& r)
{
    json out = json::array();
    const double radius = r.width / 2;
    for (std::size_t k = 0; k + 1 < r.points.size(); ++k) {
        const Vec2 a = r.points[k], b = r.points[k + 1];
        const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
        if (len == 0)
            continue;
        const double nx = -dy / len * radius, ny = dx / len * radius;
        const Vec2 quad[4] = {
            {a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}};
        out.push_back(flat(quad));
    }
    for (const Vec2& c : r.points) {
        std::vector<Vec2> disc;
        for (int k = 0; k < kDiscSides; ++k) {
            const double t = 2 * std::numbers::pi * k / kDiscSides;
            disc.push_back({c.x + radius * std::cos(t), c.y + radius * std::sin(t)});
        }
        out.push_back(flat(disc));
    }
    return out;
}

double polygonArea(std::span<const Vec2> p)
{
    double twice = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const Vec2 a = p[k], b = p[(k + 1) % p.size()];
        twice += a.x * b.y - b.x * a.y;
    }
    return std::abs(twice) / 2;
}

double regionArea(const RoiRegion& r)
{
    if (r.shape == RoiShape::Polygon || r.shape == RoiShape::Hand)
        return polygonArea(r.points);
    double length = 0;
    for (std::size_t k = 0; k + 1 < r.points.size(); ++k)
        length += std::hypot(r.points[k + 1].x - r.points[k].x, r.points[k + 1].y - r.points[k].y);
    return length * r.width + std::numbers::pi * r.width * r.width / 4;
}

json bboxJson(Box b, int width, int height)
{
    b.left = std::clamp(b.left, 0.0, double(width));
    b.right = std::clamp(b.right, 0.0, double(width));
    b.top = std::clamp(b.top, 0.0, double(height));
    b.bottom = std::clamp(b.bottom, 0.0, double(height));
    return {b.left, b.top, b.width(), b.height()};
}

/// Uncompressed COCO RLE of the pixels of `raster` with `bit` set (column-major runs,
/// starting with a run of unset pixels).
json encodeRle(const cv::Mat& raster, std::uint8_t bit, std::int64_t& area, Box& bounds)
{
    json counts = json::array();
    bool current = false;
    std::int64_t run = 0;
    area = 0;
    int minX = raster.cols, minY = raster.rows, maxX = -1, maxY = -1;
    for (int x = 0; x < raster.cols; ++x)
        for (int y = 0; y < raster.rows; ++y) {
            const bool set = (raster.at<std::uint8_t>(y, x) & bit) != 0;
            if (set) {
                ++area;
                minX = std::min(minX, x);
                maxX = std::max(maxX, x);
                minY = std::min(minY, y);
                maxY = std::max(maxY, y);
            }
            if (set != current) {
                counts.push_back(run);
                run = 0;
                current = set;
            }
            ++run;
        }
    counts.push_back(run);
    bounds = maxX < 0 ? Box{} : Box{double(minX), double(minY), double(maxX + 1), double(maxY + 1)};
    return {{"size", {raster.rows, raster.cols}}, {"counts", counts}};
}

/// A reader with the location of the current item for error messages.
class Reader {
public:
    Reader(std::filesystem::path source)
        : m_source(std::move(source))
    {
    }

    [[noreturn]] void fail(const std::string& where, const std::string& reason) const
    {
        throw FileError(m_source, where.empty() ? reason : where + ": " + reason);
    }

    const json& member(const json& object, const char* key, const std::string& where) const
    {
        if (!object.is_object())
            fail(where, "expected a JSON object");
        const auto it = object.find(key);
        if (it == object.end())
            fail(where, str("no \"", key, "\""));
        return *it;
    }

    std::int64_t integer(const json& object, const char* key, const std::string& where) const
    {
        const json& v = member(object, key, where);
        if (!v.is_number_integer())
            fail(where, str("\"", key, "\" is not an integer"));
        return v.get<std::int64_t>();
    }

    double number(const json& v, const std::string& where, const char* what) const
    {
        if (!v.is_number())
            fail(where, str(what, " is not a number"));
        const double d = v.get<double>();
        if (!std::isfinite(d))
            fail(where, str(what, " is not finite"));
        return d;
    }

    std::vector<Vec2> points(const json& list, const std::string& where, bool pairs) const
    {
        if (!list.is_array())
            fail(where, "points are not a list");
        if (list.size() > 2 * kRoiMaxPoints)
            fail(where, str(list.size(), " coordinates (too many)"));
        std::vector<Vec2> out;
        if (pairs) {
            for (const json& p : list) {
                if (!p.is_array() || p.size() != 2)
                    fail(where, "a point is not [x, y]");
                out.push_back({number(p[0], where, "x"), number(p[1], where, "y")});
            }
        } else {
            if (list.size() % 2)
                fail(where, "a polygon has an odd number of coordinates");
            for (std::size_t k = 0; k < list.size(); k += 2)
                out.push_back({number(list[k], where, "x"), number(list[k + 1], where, "y")});
        }
        return out;
    }

    /// Decodes an RLE (uncompressed list or pycocotools string) into `raster` as `bit`.
    void decodeRle(const json& rle, std::uint8_t bit, cv::Mat& raster, const std::string& where)
    {
        const json& size = member(rle, "size", where);
        if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() ||
            !size[1].is_number_integer() || size[0].get<std::int64_t>() != raster.rows ||
            size[1].get<std::int64_t>() != raster.cols)
            fail(where, str("RLE size is not [", raster.rows, ", ", raster.cols,
                            "] (the image's height and width)"));
        const json& counts = member(rle, "counts", where);
        std::vector<std::int64_t> runs;
        const std::int64_t total = std::int64_t(raster.rows) * raster.cols;
        if (counts.is_string()) {
            const std::string& s = counts.get_ref<const std::string&>();
            std::size_t p = 0;
            while (p < s.size()) {
                std::int64_t x = 0;
                int k = 0;
                bool more = true;
                while (more) {
                    if (p >= s.size() || k > 12)
                        fail(where, "truncated compressed RLE");
                    const int c = s[p] - 48;
                    if (c < 0 || c > 63)
                        fail(where, "compressed RLE has a character out of range");
                    x |= std::int64_t(c & 0x1f) << (5 * k);
                    more = (c & 0x20) != 0;
                    ++p;
                    ++k;
                    if (!more && (c & 0x10))
                        x |= -(std::int64_t(1) << (5 * k));
                }
                if (runs.size() > 2)
                    x += runs[runs.size() - 2];
                runs.push_back(x);
            }
        } else if (counts.is_array()) {
            for (const json& c : counts) {
                if (!c.is_number_integer())
                    fail(where, "RLE counts are not integers");
                runs.push_back(c.get<std::int64_t>());
            }
        } else {
            fail(where, "RLE counts are neither a list nor a string");
        }
        std::int64_t sum = 0;
        for (std::int64_t r : runs) {
            if (r < 0 || r > total)
                fail(where, str("RLE run ", r, " is out of range"));
            sum += r;
            if (sum > total)
                break;
        }
        if (sum != total)
            fail(where, str("RLE counts sum to ", sum, ", the image has ", total, " pixels"));
        std::int64_t pos = 0;
        for (std::size_t k = 0; k < runs.size(); ++k) {
            if (k % 2)
                for (std::int64_t i = pos; i < pos + runs[k]; ++i)
                    raster.at<std::uint8_t>(int(i % raster.rows), int(i / raster.rows)) |= bit;
            pos += runs[k];
        }
    }

private:
    std::filesystem::path m_source;
};

} // namespace

namespace {

/// `j` as dump(1) writes it nested `depth` levels deep: a raw newline in dump's output is
/// always structure (newlines inside strings are escaped), so indenting after each is exact.
std::string nested(const json& j, int depth)
{
    const std::string text = j.dump(1);
    std::string out;
    out.reserve(text.size() + text.size() / 8);
    for (const char c : text) {
        out += c;
        if (c == '\n')
            out.append(std::size_t(depth), ' ');
    }
    return out;
}

/// One list item of a top-level key: the separator, the indent and the item.
std::string listItem(const json& item, bool first)
{
    return (first ? "\n  " : ",\n  ") + nested(item, 2);
}

} // namespace

CocoWriter::CocoWriter(Sink sink)
    : m_sink(std::move(sink))
{
    m_sink("{\n \"annotations\": [");
}

void CocoWriter::addAnnotation(const json& annotation)
{
    if (m_finished)
        throw InvalidArgument("coco", "an annotation was added after the document ended");
    m_sink(listItem(annotation, m_nextId == 1));
    ++m_nextId;
}

void CocoWriter::addRegion(const CocoImage& im, const CocoRegion& cr)
{
    const RoiRegion& r = cr.region;
    json segmentation = json::array();
    if (r.shape == RoiShape::Polygon || r.shape == RoiShape::Hand)
        segmentation.push_back(flat(r.points));
    else if (!r.erase)
        segmentation = strokePolygons(r);
    json attributes = {{"shape", roiShapeName(r.shape)},
                       {"action", r.action},
                       {"width", r.width},
                       {"erase", r.erase},
                       {"points", json::array()},
                       {"uid", cr.uid}};
    for (const Vec2& p : r.points)
        attributes["points"].push_back({p.x, p.y});
    if (r.category != kRoiNoCategory) {
        attributes["coco"] = roiCategoryIsCoco(r.category);
        attributes["part"] = roiCategoryIsPart(r.category);
    }
    m_imageIds.insert(cr.imageId);
    addAnnotation({{"id", m_nextId},
                   {"image_id", cr.imageId},
                   {"category_id", categoryOfRegion(r)},
                   {"segmentation", segmentation},
                   {"area", r.erase ? 0.0 : regionArea(r)},
                   {"bbox", bboxJson(roiRegionBounds(r), im.width, im.height)},
                   {"iscrowd", 0},
                   {"attributes", attributes}});
}

void CocoWriter::addRaster(const CocoImage& im, const cv::Mat& raster)
{
    if (raster.type() != CV_8UC1 || raster.cols != im.width || raster.rows != im.height)
        throw InvalidArgument("coco", str("the raster of image ", im.id, " is not ", im.width, "x",
                                          im.height, " 8-bit"));
    m_imageIds.insert(im.id);
    for (const CategoryInfo& c : kCategories) {
        std::int64_t area = 0;
        Box bounds;
        json rle = encodeRle(raster, bitOfCategory(c.id), area, bounds);
        if (area == 0)
            continue;
        addAnnotation({{"id", m_nextId},
                       {"image_id", im.id},
                       {"category_id", c.id},
                       {"segmentation", rle},
                       {"area", area},
                       {"bbox", bboxJson(bounds, im.width, im.height)},
                       {"iscrowd", 1},
                       {"attributes", {{"shape", "raster"}}}});
    }
}

void CocoWriter::finish(std::span<const CocoImage> images)
{
    if (m_finished)
        throw InvalidArgument("coco", "the document was ended twice");
    m_finished = true;
    std::set<std::int64_t> listed;
    for (const CocoImage& im : images)
        listed.insert(im.id);
    for (const std::int64_t id : m_imageIds)
        if (!listed.count(id))
            throw InvalidArgument(
                "coco", str("an annotation names image ", id, ", which is not in the document"));
    json categories = json::array();
    for (const CategoryInfo& c : kCategories)
        categories.push_back({{"id", c.id}, {"name", c.name}, {"supercategory", c.supercategory}});
    m_sink(m_nextId == 1 ? "],\n \"categories\": " : "\n ],\n \"categories\": ");
    m_sink(nested(categories, 1));
    m_sink(",\n \"images\": [");
    for (std::size_t k = 0; k < images.size(); ++k) {
        const CocoImage& im = images[k];
        json j = {
            {"id", im.id}, {"file_name", im.fileName}, {"width", im.width}, {"height", im.height}};
        if (!im.split.empty())
            j["split"] = im.split;
        m_sink(listItem(j, k == 0));
    }
    m_sink(images.empty() ? "],\n \"info\": " : "\n ],\n \"info\": ");
    m_sink(nested({{"description", "EPIC-ROI regions (HandProbe)"}, {"version", "1"}}, 1));
    m_sink("\n}\n");
}

std::string writeCoco(const CocoDocument& doc)
{
    std::map<std::int64_t, const CocoImage*> images;
    for (const CocoImage& im : doc.images)
        images[im.id] = &im;
    const auto imageOf = [&](std::int64_t id) -> const CocoImage& {
        const auto it = images.find(id);
        if (it == images.end())
            throw InvalidArgument(
                "coco", str("an annotation names image ", id, ", which is not in the document"));
        return *it->second;
    };
    std::string out;
    CocoWriter writer([&](std::string_view piece) { out += piece; });
    for (const CocoRegion& cr : doc.regions)
        writer.addRegion(imageOf(cr.imageId), cr);
    for (const CocoRaster& cr : doc.rasters)
        writer.addRaster(imageOf(cr.imageId), cr.raster);
    writer.finish(doc.images);
    return out;
}

CocoDocument readCoco(std::string_view text, const std::filesystem::path& source)
{
    Reader rd(source);
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& e) {
        rd.fail("", str("not valid JSON: ", e.what()));
    }
    if (!root.is_object())
        rd.fail("", "expected a COCO object with images and annotations");
    // Category id -> our category (by name when the file lists them).
    std::map<std::int64_t, int> categoryMap;
    if (const auto it = root.find("categories"); it != root.end() && it->is_array()) {
        for (std::size_t k = 0; k < it->size(); ++k) {
            const std::string where = str("categories[", k, "]");
            const json& c = (*it)[k];
            const std::int64_t id = rd.integer(c, "id", where);
            const json& name = rd.member(c, "name", where);
            int ours = 0;
            for (const CategoryInfo& info : kCategories)
                if (name.is_string() && name.get<std::string>() == info.name)
                    ours = info.id;
            if (!ours)
                rd.fail(where, str("category '", printable(name.dump()),
                                   "' is not an EPIC-ROI category (COCO Objects, Non-COCO "
                                   "Objects, COCO Parts, Non-COCO Parts, hand, uncertain)"));
            categoryMap[id] = ours;
        }
    } else {
        for (const CategoryInfo& info : kCategories)
            categoryMap[info.id] = info.id;
    }

    CocoDocument doc;
    std::map<std::int64_t, std::size_t> imageIndex;
    const json& images = rd.member(root, "images", "");
    if (!images.is_array())
        rd.fail("images", "is not a list");
    for (std::size_t k = 0; k < images.size(); ++k) {
        const std::string where = str("images[", k, "]");
        const json& j = images[k];
        CocoImage im;
        im.id = rd.integer(j, "id", where);
        const json& name = rd.member(j, "file_name", where);
        if (!name.is_string() || name.get<std::string>().empty())
            rd.fail(where, "file_name is not a name");
        im.fileName = name.get<std::string>();
        const std::int64_t w = rd.integer(j, "width", where), h = rd.integer(j, "height", where);
        if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
            rd.fail(where, str("size ", w, "x", h, " is not within 1..", kMaxSide));
        im.width = int(w);
        im.height = int(h);
        if (const auto s = j.find("split"); s != j.end() && s->is_string())
            im.split = s->get<std::string>();
        if (!imageIndex.emplace(im.id, doc.images.size()).second)
            rd.fail(where, str("image id ", im.id, " is used twice"));
        doc.images.push_back(std::move(im));
    }
    std::map<std::int64_t, cv::Mat> rasters;
    const auto readAnnotation = [&](const json& a, const std::string& where) {
        const std::int64_t imageId = rd.integer(a, "image_id", where);
        const auto image = imageIndex.find(imageId);
        if (image == imageIndex.end())
            rd.fail(where, str("image_id ", imageId, " is not in images"));
        const CocoImage& im = doc.images[image->second];
        const std::int64_t fileCategory = rd.integer(a, "category_id", where);
        const auto mapped = categoryMap.find(fileCategory);
        if (mapped == categoryMap.end())
            rd.fail(where, str("category_id ", fileCategory, " is not an EPIC-ROI category"));
        const int category = mapped->second;
        const json empty = json::object();
        const auto attrIt = a.find("attributes");
        const json& attrs = attrIt != a.end() && attrIt->is_object() ? *attrIt : empty;
        const json& segmentation = rd.member(a, "segmentation", where);
        const std::string shapeName = attrs.value("shape", std::string());
        if (shapeName == "raster" || segmentation.is_object()) {
            cv::Mat& raster = rasters[imageId];
            if (raster.empty())
                raster = emptyRoiRaster({im.width, im.height});
            rd.decodeRle(segmentation, bitOfCategory(category), raster, where);
            return;
        }
        if (category == kCocoBandCategory)
            rd.fail(where, "a slack band must be an RLE mask");
        const auto add = [&](CocoRegion cr) {
            if (category == kCocoHandCategory)
                cr.region.shape = RoiShape::Hand;
            cr.region.category = category <= kRoiCategoryCount ? category : kRoiNoCategory;
            try {
                validateRoiRegion(cr.region, where);
            } catch (const InvalidArgument& e) {
                rd.fail("", e.what());
            }
            doc.regions.push_back(std::move(cr));
        };
        if (!shapeName.empty()) {
            // Written by writeCoco(): the exact geometry is in the attributes.
            const auto shape = parseRoiShape(shapeName);
            if (!shape)
                rd.fail(where, str("unknown shape '", printable(shapeName), "'"));
            CocoRegion cr{imageId, attrs.value("uid", std::string()), {}};
            cr.region.shape = *shape;
            cr.region.points = rd.points(rd.member(attrs, "points", where), where, true);
            cr.region.action = attrs.value("action", std::string());
            if (const auto wIt = attrs.find("width"); wIt != attrs.end())
                cr.region.width = rd.number(*wIt, where, "width");
            cr.region.erase = attrs.value("erase", false);
            add(std::move(cr));
            return;
        }
        if (!segmentation.is_array())
            rd.fail(where, "segmentation is neither polygons nor an RLE");
        for (const json& polygon : segmentation) {
            CocoRegion cr{imageId, {}, {}};
            cr.region.points = rd.points(polygon, where, false);
            add(std::move(cr));
        }
    };
    const json& annotations = rd.member(root, "annotations", "");
    if (!annotations.is_array())
        rd.fail("annotations", "is not a list");
    for (std::size_t k = 0; k < annotations.size(); ++k) {
        const std::string where = str("annotations[", k, "]");
        try {
            readAnnotation(annotations[k], where);
        } catch (const json::exception& e) {
            rd.fail(where, e.what());
        }
    }
    for (auto& [imageId, raster] : rasters)
        doc.rasters.push_back({imageId, std::move(raster)});
    return doc;
}

} // namespace hp::core
