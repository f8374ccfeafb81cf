// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// How a region was drawn, which decides how it covers pixels (docs/annotation.md):
/// Polygon and Hand fill their closed outline; Polyline and Brush cover every pixel whose
/// centre lies within width/2 of the line (round joins and ends).
enum class RoiShape { Polygon, Polyline, Brush, Hand };

/// "polygon", "polyline", "brush", "hand" (the names the project and COCO attributes use).
std::string_view roiShapeName(RoiShape shape) noexcept;
std::optional<RoiShape> parseRoiShape(std::string_view name) noexcept;

/// Region categories: the four EPIC-ROI categories 1..4 (COCO/non-COCO x object/part, the
/// GT{d}_cat{c} folders) and 0 for regions outside them: hand regions, and "uncertain"
/// regions drawn with the other tools, which are ignored (64) in every layer.
inline constexpr int kRoiNoCategory = 0;
inline constexpr int kRoiCategoryCount = 4;

/// The EPIC-ROI category of the attributes COCO (an object class of MS-COCO) and part
/// (a part of an object rather than the whole): 1 COCO object, 2 non-COCO object, 3 COCO
/// part, 4 non-COCO part.
constexpr int roiCategory(bool coco, bool part) noexcept
{
    return 1 + (coco ? 0 : 1) + (part ? 2 : 0);
}
constexpr bool roiCategoryIsCoco(int category) noexcept
{
    return category == 1 || category == 3;
}
constexpr bool roiCategoryIsPart(int category) noexcept
{
    return category == 3 || category == 4;
}
/// "COCO Objects", "Non-COCO Objects", "COCO Parts", "Non-COCO Parts" (annotated_frames.json
/// names); "Uncertain" for 0.
std::string_view roiCategoryName(int category) noexcept;

/// The paper's display colour of a category as 0xRRGGBB: red, green, blue, magenta for 1..4
/// (Fig. 6 of the paper), yellow for hands and grey for uncertain regions.
std::uint32_t roiCategoryColor(int category, bool hand = false) noexcept;

/// The interaction verbs the EPIC-ROI frames were annotated for, one layer each.
inline constexpr std::array<std::string_view, 7> kRoiActions = {"take", "open", "close", "press",
                                                                "dry",  "turn", "peel"};

/// Width of the dataset's polyline strips, in full-resolution pixels.
inline constexpr double kRoiDefaultStripWidth = 25;
/// The slack of the GT20 masks: pixels within this distance of a region's geometry.
inline constexpr double kRoiSlackBand = 20;
/// Largest accepted stroke width and coordinate magnitude (hostile-file guards).
inline constexpr double kRoiMaxWidth = 1000;
inline constexpr double kRoiMaxCoordinate = 1e6;
inline constexpr std::size_t kRoiMaxPoints = 1'000'000;

/// One annotated region of a frame, in full-resolution pixel coordinates (continuous: pixel
/// (i, j) spans [i, i+1) x [j, j+1), its centre is (i + 0.5, j + 0.5)).
struct RoiRegion {
    RoiShape shape = RoiShape::Polygon;
    int category = 1;                     ///< 1..4, or kRoiNoCategory (hand, uncertain)
    std::string action;                   ///< one of kRoiActions, or empty
    double width = kRoiDefaultStripWidth; ///< Polyline and Brush: stroke width in pixels
    bool erase = false;                   ///< Brush only: removes its category's pixels
    std::vector<Vec2> points;             ///< outline (Polygon, Hand) or line vertices
    friend bool operator==(const RoiRegion&, const RoiRegion&) = default;
};

/// Fewest points a shape needs: 3 for outlines, 1 for lines (a single click is a dot).
std::size_t minimumPoints(RoiShape shape) noexcept;

/// The video and frame of an EPIC-ROI frame name ("P01_11_frame_0000003280", an optional
/// ".png" ignored); nullopt when the name is not of that form.
struct RoiFrameName {
    std::string video;
    std::int64_t frame = 0;
};
std::optional<RoiFrameName> parseRoiFrameName(std::string_view name);
/// The EPIC-ROI name of 0-based frame `index` of `video`: `<video>_frame_<index + 1, 10
/// digits>` (EPIC numbers frames from 1; the HOA lists and the player from 0).
std::string roiFrameName(std::string_view video, std::int64_t index);

/// Checks a region before it is stored or rasterised; throws InvalidArgument("<what>",
/// reason) for non-finite or huge coordinates, too few or too many points, a width outside
/// (0, kRoiMaxWidth], a category outside 0..4, a hand region with a category, an eraser that is
/// not a brush, or an unknown action.
void validateRoiRegion(const RoiRegion& region, std::string_view what);

/// The smallest box holding what the region covers (stroke half-width included), in pixels.
Box roiRegionBounds(const RoiRegion& region);

} // namespace hp::core
