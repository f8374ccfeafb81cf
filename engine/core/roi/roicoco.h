// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/roi/roiregion.h"

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// COCO category ids of an EPIC-ROI export: 1..4 the EPIC-ROI categories, then the ignored
/// kinds (hands, uncertain regions) and the slack band of imported masks.
inline constexpr int kCocoHandCategory = 5;
inline constexpr int kCocoUncertainCategory = 6;
inline constexpr int kCocoBandCategory = 7;

/// One frame ("image" in COCO).
struct CocoImage {
    std::int64_t id = 0;
    std::string fileName; ///< "P01_11_frame_0000003280.png"
    int width = 0;
    int height = 0;
    std::string split; ///< "validation", "test" or empty (extra key "split")
};

/// One drawn region of an image, with its project-wide identity.
struct CocoRegion {
    std::int64_t imageId = 0;
    std::string uid; ///< stable id (attributes.uid); empty when the file had none
    RoiRegion region;
};

/// The pixel layers of an image that came from masks rather than geometry (an imported
/// ground truth): an ROI raster (core/roi/roiraster.h) of the image's size.
struct CocoRaster {
    std::int64_t imageId = 0;
    cv::Mat raster;
};

struct CocoDocument {
    std::vector<CocoImage> images;
    std::vector<CocoRegion> regions;
    std::vector<CocoRaster> rasters;
};

/// Writes the COCO JSON of an EPIC-ROI export piece by piece, so a document of any size
/// costs memory for one image's annotations (docs/annotation.md, "COCO"):
///  - categories 1..7 as above, with supercategory object/part/ignore;
///  - a region becomes an annotation with category_id, iscrowd 0, `segmentation` polygons
///    (its outline; for a stroke the union of one rectangle per segment and a 16-gon per
///    vertex; none for an eraser), `bbox` [x, y, w, h] and `area` (polygon area; stroke length
///    x width plus one end disc), and `attributes` holding what COCO cannot say: shape,
///    action, width, erase, coco, part, the exact points and uid;
///  - each set bit-plane of a raster becomes an iscrowd 1 annotation with an uncompressed RLE
///    (column-major counts) and attributes {"shape": "raster"}.
/// Annotation ids are 1.. in the order of the add calls. The text is byte for byte what
/// nlohmann::json's dump(1) writes for the whole document (keys sorted), plus a newline.
/// Not thread-safe.
class CocoWriter {
public:
    /// Receives the text in order; an exception it throws propagates out of the call.
    using Sink = std::function<void(std::string_view)>;
    explicit CocoWriter(Sink sink);

    /// Adds the annotation of one drawn region of `image`. Throws InvalidArgument after
    /// finish().
    void addRegion(const CocoImage& image, const CocoRegion& region);
    /// Adds one annotation per set bit-plane of `raster`. Throws InvalidArgument when it is
    /// not an 8-bit raster of the image's size.
    void addRaster(const CocoImage& image, const cv::Mat& raster);
    /// Writes the categories and `images` and ends the document. Throws InvalidArgument when
    /// an added annotation names an image that is not in `images` (nothing more is written).
    void finish(std::span<const CocoImage> images);

private:
    void addAnnotation(const nlohmann::json& annotation);

    Sink m_sink;
    std::int64_t m_nextId = 1;
    std::set<std::int64_t> m_imageIds; ///< images named by annotations
    bool m_finished = false;
};

/// The COCO JSON of `doc` (CocoWriter over its regions, then its rasters, then its images).
/// readCoco(writeCoco(doc)) gives `doc` back exactly. Throws InvalidArgument when a region or
/// raster names an unknown image or a raster has another size than its image.
std::string writeCoco(const CocoDocument& doc);

/// Reads COCO JSON written by writeCoco() or by another tool. Annotations with attributes
/// from writeCoco() come back exactly; others are read from their segmentation: each polygon
/// becomes a polygon region (a hand region for the hand category), an RLE (uncompressed or
/// pycocotools' compressed string) a raster bit-plane. Categories are matched by the name in
/// `categories` when present (COCO Objects, Non-COCO Objects, COCO Parts, Non-COCO Parts,
/// hand, uncertain, slack band), else by id 1..7.
///
/// Throws FileError naming `source` and the item ("annotations[12]: ...") for malformed JSON,
/// a missing or mistyped key, an unknown image or category, an RLE whose counts do not sum
/// to its size, images larger than 16384 x 16384, or a region that fails validateRoiRegion().
CocoDocument readCoco(std::string_view text, const std::filesystem::path& source);

} // namespace hp::core
