// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/heatmaps/heatmapimage.h"

#include <QWidget>

#include <array>
#include <vector>

class QComboBox;
class QLabel;
class QSlider;

namespace hp::ui {

class GraspSelector;
class HeatmapCanvas;
class ProjectSession;

/// Heatmaps over a frame: ROI, per-grasp and affordance maps (`handprobe infer ...` writes
/// them as final_<name>.npy, H x W or H x W x 33) on any image, with colour map, opacity and
/// threshold sliders, the grasp selector, and a swipe or side-by-side comparison of two maps
/// (two checkpoints, or a prediction against the EPIC-ROI ground truth PNG). Hovering shows
/// the value. GUI thread only.
class HeatmapView : public QWidget {
    Q_OBJECT
public:
    /// The session is not needed yet: maps come from files (the ACP facade is not wired in).
    explicit HeatmapView(ProjectSession& session, QWidget* parent = nullptr);

    /// Shows `image` underneath (an image file or a video frame).
    bool openImage(const QString& path, QString* error = nullptr);
    /// Loads map `layer` (0: A, 1: B) from a .npy (H x W, or H x W x C channels) or an 8-bit
    /// PNG (values / 255, e.g. EPIC-ROI ground truth).
    bool openMap(int layer, const QString& path, QString* error = nullptr);
    /// Sets map `layer` to `channels` planes of the same size (1 for ROI, 33 for grasps).
    void setMap(int layer, std::vector<HeatmapImage> channels, const QString& caption);

    HeatmapCanvas* canvas() const noexcept { return m_canvas; }
    GraspSelector* graspSelector() const noexcept { return m_grasp; }
    /// A only / swipe / side by side (index = HeatmapCanvas::Compare).
    QComboBox* compareBox() const noexcept { return m_compare; }

private:
    void showChannel();
    void applyStyle();

    HeatmapCanvas* m_canvas;
    GraspSelector* m_grasp;
    QComboBox* m_colormap;
    QComboBox* m_compare;
    QSlider* m_opacity;
    QSlider* m_threshold;
    QLabel* m_value;
    std::array<std::vector<HeatmapImage>, 2> m_maps;
    std::array<QString, 2> m_captions;
};

} // namespace hp::ui
