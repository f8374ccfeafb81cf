// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/roi/roiraster.h"
#include "core/roi/roiregion.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

/// A full-resolution frame with EPIC-ROI annotations (table roi_frames).
struct RoiFrameRecord {
    std::int64_t id = 0;
    std::string name; ///< "P01_11_frame_0000003280"
    std::string videoCode;
    std::int64_t frameNumber = 0;
    int width = 0;
    int height = 0;
    std::string imagePath; ///< as stored (relative to the project folder when inside); or ""
    std::string split;     ///< "validation", "test" or ""
    friend bool operator==(const RoiFrameRecord&, const RoiFrameRecord&) = default;
};

/// A drawn region of a frame (table roi_regions).
struct RoiRegionRecord {
    std::int64_t id = 0;
    std::int64_t frameId = 0;
    std::string uid; ///< stable across copies of the project; assigned on insert when empty
    core::RoiRegion region;
    friend bool operator==(const RoiRegionRecord&, const RoiRegionRecord&) = default;
};

/// EPIC-ROI frames, drawn regions and imported raster layers (migrations 0004, 0005): the one
/// code path for `import epic-roi`, `import coco`, GUI and scripted edits, merges and exports.
/// Writes run in the caller's transaction; one Connection per thread. Geometry is stored as
/// a JSON list of [x, y] pairs (doubles, printed so they read back exactly).
class RoiRepository {
public:
    explicit RoiRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    /// The id of the frame called `frame.name`, inserting the frame when new (an existing
    /// frame is left as it is). Sets `frame.id`.
    std::int64_t ensureFrame(RoiFrameRecord& frame);
    std::optional<RoiFrameRecord> frame(std::int64_t id);
    std::optional<RoiFrameRecord> frameByName(std::string_view name);
    /// Every frame ordered by name.
    std::vector<RoiFrameRecord> frames();
    /// Drawn regions and raster layers per frame id (for the frame list).
    std::map<std::int64_t, std::pair<int, int>> annotationCounts();

    /// The frame's regions in drawing order (id order: later regions paint over earlier).
    std::vector<RoiRegionRecord> regions(std::int64_t frameId);
    std::optional<RoiRegionRecord> region(std::int64_t id);
    std::optional<RoiRegionRecord> regionByUid(std::string_view uid);
    /// Inserts `r` (with its id when non-zero, so an undone deletion returns in its place);
    /// validates the geometry (core::validateRoiRegion, throws InvalidArgument); fills id and
    /// uid. Returns the id.
    std::int64_t insertRegion(RoiRegionRecord& r);
    /// Rewrites the region with `r.id` (validated); throws InvalidArgument when missing.
    void updateRegion(const RoiRegionRecord& r);
    void deleteRegion(std::int64_t id);
    /// The merge fingerprint of a region's current version (as annotation_history keeps it).
    std::string regionContent(std::int64_t regionId);

    /// Stores an imported GT mask (PNG bytes) unless the frame has that layer already.
    void addRasterLayer(std::int64_t frameId, const core::GtLayerId& layer, std::string_view png);
    /// Replaces all ten layers of a frame with the GT masks of `raster` (core/roi flags).
    void setRaster(std::int64_t frameId, const cv::Mat& raster);
    int rasterLayerCount(std::int64_t frameId);
    /// The frame's imported masks as an ROI raster (core::roiRasterFromGtLayers), or an empty
    /// Mat when it has none. Throws FileError naming the frame for a damaged layer.
    cv::Mat importedRaster(std::int64_t frameId);
    /// Everything the frame says, as one raster: its imported masks (or nothing) with its
    /// regions painted on top in order. Throws like importedRaster().
    cv::Mat composedRaster(const RoiFrameRecord& frame);

private:
    Connection& m_connection;
};

} // namespace hp::db
