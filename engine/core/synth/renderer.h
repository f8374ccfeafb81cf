// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/synth/scene.h"

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace hp::core {

/// Draws a Scene's frames at a video size with OpenCV (anti-aliased polygons and lines over
/// a textured background built once). The view's 456x256 world units are scaled to the output
/// size, so every size shows the same picture.
///
/// Thread-safety: render() and roiMask() are const and may run concurrently.
class Renderer {
public:
    /// Builds the kitchen background for `scene` at `width` x `height` output pixels.
    /// Throws InvalidArgument for sizes outside 16..8192.
    Renderer(const Scene& scene, int width, int height);

    /// Renders `frame` into `out` (CV_8UC3 BGR, width x height; reallocated when needed).
    void render(const SceneFrame& frame, cv::Mat& out) const;

    /// The ROI mask of `frame` in the EPIC-ROI value convention (reference 6.1): 255 on the
    /// visible interaction regions under `extent` (handles, knobs, lids, rims, vegetables;
    /// with Objects also the whole of every portable object) of object `objectId`, or with -1
    /// of every object and of the closed decor fronts; 128 on hands and arms; 0 elsewhere.
    /// Later objects and hands hide earlier ones. `out` becomes CV_8UC1, width x height.
    void roiMask(const SceneFrame& frame, int objectId, RoiExtent extent, cv::Mat& out) const;

    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }

private:
    /// Top-left corner of the view in background pixels (the camera rounded to pixels).
    cv::Point pixelShift(const SceneFrame& frame) const;

    int m_width;
    int m_height;
    double m_sx;
    double m_sy;
    cv::Mat m_background;         ///< the whole world at output scale
    Shape m_decor;                ///< the kitchen's decor (world units), for its ROI regions
    std::vector<bool> m_portable; ///< by object id: carried rather than a fixture
};

} // namespace hp::core
