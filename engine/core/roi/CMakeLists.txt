# SPDX-License-Identifier: GPL-3.0-or-later
# EPIC-ROI annotation geometry (reference §6.1): regions (polygons, polylines with a width,
# brush strokes, hand/arm ignore regions), their rasterisation to the ground-truth masks with
# the 20 px slack band, the greyscale PNG writer, COCO JSON, and the editing geometry.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
hp_add_core_module(roi
    SOURCES roiregion.cpp roiraster.cpp greypng.cpp roicoco.cpp roiediting.cpp
    PUBLIC_LIBS hp_core_geom hp_core_base opencv_core
    PRIVATE_LIBS hp_core_io PkgConfig::LIBDEFLATE nlohmann_json::nlohmann_json)
