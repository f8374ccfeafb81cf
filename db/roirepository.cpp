// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/roirepository.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/imaging/pngreader.h"
#include "core/roi/greypng.h"
#include "db/connection.h"

#include <nlohmann/json.hpp>

namespace hp::db {
namespace {

constexpr const char* kFrameColumns =
    "id, name, video_code, frame_number, width, height, coalesce(image_path, ''), split";
constexpr const char* kRegionColumns =
    "id, frame_id, uid, shape, category, action, width, erase, geometry";

RoiFrameRecord readFrame(const Statement& st)
{
    return {st.columnInt(0),      st.columnText(1),     st.columnText(2), st.columnInt(3),
            int(st.columnInt(4)), int(st.columnInt(5)), st.columnText(6), st.columnText(7)};
}

std::string geometryJson(const std::vector<core::Vec2>& points)
{
    nlohmann::json j = nlohmann::json::array();
    for (const core::Vec2& p : points)
        j.push_back({p.x, p.y});
    return j.dump();
}

RoiRegionRecord readRegion(const Statement& st)
{
    RoiRegionRecord r;
    r.id = st.columnInt(0);
    r.frameId = st.columnInt(1);
    r.uid = st.columnText(2);
    const std::string where = core::str("roi_regions row ", r.id);
    const auto shape = core::parseRoiShape(st.columnText(3));
    if (!shape)
        throw core::Error(core::str(where, ": unknown shape '", st.columnText(3), "'"));
    r.region.shape = *shape;
    r.region.category = int(st.columnInt(4));
    r.region.action = st.columnText(5);
    r.region.width = st.columnDouble(6);
    r.region.erase = st.columnInt(7) != 0;
    try {
        const nlohmann::json j = nlohmann::json::parse(st.columnText(8));
        for (const auto& p : j)
            r.region.points.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
    } catch (const nlohmann::json::exception& e) {
        throw core::Error(core::str(where, ": geometry is not a list of [x, y]: ", e.what()));
    }
    return r;
}

} // namespace

std::int64_t RoiRepository::ensureFrame(RoiFrameRecord& f)
{
    m_connection
        .prepare("INSERT INTO roi_frames(name, video_code, frame_number, width, height, "
                 "image_path, split) VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT(name) DO NOTHING")
        .bindAll(f.name, f.videoCode, f.frameNumber, std::int64_t(f.width), std::int64_t(f.height),
                 f.imagePath.empty() ? std::nullopt : std::optional(f.imagePath), f.split)
        .run();
    Statement id = m_connection.prepare("SELECT id FROM roi_frames WHERE name = ?");
    id.bind(1, f.name);
    id.step();
    f.id = id.columnInt(0);
    return f.id;
}

std::optional<RoiFrameRecord> RoiRepository::frame(std::int64_t id)
{
    Statement st =
        m_connection.prepare(core::str("SELECT ", kFrameColumns, " FROM roi_frames WHERE id = ?"));
    st.bind(1, id);
    return st.step() ? std::optional(readFrame(st)) : std::nullopt;
}

std::optional<RoiFrameRecord> RoiRepository::frameByName(std::string_view name)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kFrameColumns, " FROM roi_frames WHERE name = ?"));
    st.bind(1, name);
    return st.step() ? std::optional(readFrame(st)) : std::nullopt;
}

std::vector<RoiFrameRecord> RoiRepository::frames()
{
    Statement st =
        m_connection.prepare(core::str("SELECT ", kFrameColumns, " FROM roi_frames ORDER BY name"));
    std::vector<RoiFrameRecord> out;
    while (st.step())
        out.push_back(readFrame(st));
    return out;
}

std::map<std::int64_t, std::pair<int, int>> RoiRepository::annotationCounts()
{
    Statement st = m_connection.prepare(
        "SELECT f.id, (SELECT count(*) FROM roi_regions r WHERE r.frame_id = f.id), "
        "(SELECT count(*) FROM roi_rasters r WHERE r.frame_id = f.id) FROM roi_frames f");
    std::map<std::int64_t, std::pair<int, int>> out;
    while (st.step())
        out[st.columnInt(0)] = {int(st.columnInt(1)), int(st.columnInt(2))};
    return out;
}

std::vector<RoiRegionRecord> RoiRepository::regions(std::int64_t frameId)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kRegionColumns, " FROM roi_regions WHERE frame_id = ? ORDER BY id"));
    st.bind(1, frameId);
    std::vector<RoiRegionRecord> out;
    while (st.step())
        out.push_back(readRegion(st));
    return out;
}

std::optional<RoiRegionRecord> RoiRepository::region(std::int64_t id)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kRegionColumns, " FROM roi_regions WHERE id = ?"));
    st.bind(1, id);
    return st.step() ? std::optional(readRegion(st)) : std::nullopt;
}

std::optional<RoiRegionRecord> RoiRepository::regionByUid(std::string_view uid)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kRegionColumns, " FROM roi_regions WHERE uid = ?"));
    st.bind(1, uid);
    return st.step() ? std::optional(readRegion(st)) : std::nullopt;
}

std::int64_t RoiRepository::insertRegion(RoiRegionRecord& r)
{
    core::validateRoiRegion(r.region, "region");
    m_connection
        .prepare("INSERT INTO roi_regions(id, frame_id, uid, shape, category, action, width, "
                 "erase, geometry) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)")
        .bindAll(r.id ? std::optional(r.id) : std::nullopt, r.frameId,
                 r.uid.empty() ? std::nullopt : std::optional(r.uid),
                 core::roiShapeName(r.region.shape), std::int64_t(r.region.category),
                 r.region.action, r.region.width, std::int64_t(r.region.erase),
                 geometryJson(r.region.points))
        .run();
    r.id = m_connection.lastInsertId();
    r.uid = region(r.id)->uid;
    return r.id;
}

void RoiRepository::updateRegion(const RoiRegionRecord& r)
{
    core::validateRoiRegion(r.region, "region");
    m_connection
        .prepare("UPDATE roi_regions SET frame_id = ?, shape = ?, category = ?, action = ?, "
                 "width = ?, erase = ?, geometry = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', "
                 "'now') WHERE id = ?")
        .bindAll(r.frameId, core::roiShapeName(r.region.shape), std::int64_t(r.region.category),
                 r.region.action, r.region.width, std::int64_t(r.region.erase),
                 geometryJson(r.region.points), r.id)
        .run();
    if (m_connection.changes() == 0)
        throw core::InvalidArgument("region", core::str("no region ", r.id));
}

void RoiRepository::deleteRegion(std::int64_t id)
{
    m_connection.prepare("DELETE FROM roi_regions WHERE id = ?").bind(1, id).run();
}

std::string RoiRepository::regionContent(std::int64_t regionId)
{
    // The same expression as the history triggers of migration 0005.
    Statement st = m_connection.prepare("SELECT json_array(shape, category, action, width, erase, "
                                        "geometry) FROM roi_regions WHERE id = ?");
    st.bind(1, regionId);
    return st.step() ? st.columnText(0) : std::string();
}

void RoiRepository::addRasterLayer(std::int64_t frameId, const core::GtLayerId& layer,
                                   std::string_view png)
{
    m_connection
        .prepare("INSERT OR IGNORE INTO roi_rasters(frame_id, category, slack, png) "
                 "VALUES (?, ?, ?, ?)")
        .bindAll(frameId, layer.category, std::int64_t(layer.slack),
                 Blob{std::as_bytes(std::span(png.data(), png.size()))})
        .run();
}

void RoiRepository::setRaster(std::int64_t frameId, const cv::Mat& raster)
{
    m_connection.prepare("DELETE FROM roi_rasters WHERE frame_id = ?").bind(1, frameId).run();
    for (const core::GtLayerId& id : core::gtLayerIds())
        addRasterLayer(frameId, id, core::encodeGreyPng(core::gtLayer(raster, id)));
}

int RoiRepository::rasterLayerCount(std::int64_t frameId)
{
    Statement st = m_connection.prepare("SELECT count(*) FROM roi_rasters WHERE frame_id = ?");
    st.bind(1, frameId);
    st.step();
    return int(st.columnInt(0));
}

cv::Mat RoiRepository::importedRaster(std::int64_t frameId)
{
    Statement st =
        m_connection.prepare("SELECT category, slack, png FROM roi_rasters WHERE frame_id = ?");
    st.bind(1, frameId);
    std::map<core::GtLayerId, cv::Mat> layers;
    const std::string source = core::str("roi frame ", frameId);
    while (st.step()) {
        core::GtLayerId id{st.columnText(0), int(st.columnInt(1))};
        layers[id] = core::decodePng(st.columnBlob(2), source + " " + id.folder());
    }
    return layers.empty() ? cv::Mat() : core::roiRasterFromGtLayers(layers, source);
}

cv::Mat RoiRepository::composedRaster(const RoiFrameRecord& frame)
{
    cv::Mat raster = importedRaster(frame.id);
    if (raster.empty())
        raster = core::emptyRoiRaster({frame.width, frame.height});
    else if (raster.cols != frame.width || raster.rows != frame.height)
        throw core::Error(core::str("roi frame ", frame.name, ": masks are ", raster.cols, "x",
                                    raster.rows, ", the frame is ", frame.width, "x",
                                    frame.height));
    for (const RoiRegionRecord& r : regions(frame.id))
        core::paintRoiRegion(raster, r.region);
    return raster;
}

} // namespace hp::db
