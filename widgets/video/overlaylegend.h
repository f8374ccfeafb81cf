// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/collapsingrow.h"
#include "widgets/video/overlaypainter.h"

class QCheckBox;
class QLabel;
class QSlider;

namespace hp::ui {

/// The legend of the video overlay, which is also its switchboard: one checkable entry per
/// layer (hands by side, objects, links, track ids) drawn in the layer's colours, the score
/// threshold slider, and the contact-state colours the hand tags and timeline lanes use.
/// In a narrow player the state key, then the threshold's caption and value, then the slider
/// are hidden (the layer switches always stay). GUI thread only.
class OverlayLegend : public CollapsingRow {
    Q_OBJECT
public:
    explicit OverlayLegend(QWidget* parent = nullptr);

    OverlayOptions options() const;
    void setOptions(const OverlayOptions& options);

    /// The check box of a layer ("hands", "objects", "links", "tracks"), for tests and shortcuts.
    QCheckBox* toggle(const QString& layer) const;
    QSlider* thresholdSlider() const noexcept { return m_threshold; }

Q_SIGNALS:
    void optionsChanged(const hp::ui::OverlayOptions& options);

private:
    void emitChanged();

    QCheckBox* m_hands;
    QCheckBox* m_objects;
    QCheckBox* m_links;
    QCheckBox* m_tracks;
    QSlider* m_threshold;
    QLabel* m_thresholdValue;
};

/// A small square icon filled with `colour`, for legends.
QIcon swatch(const QColor& colour, int size = 12);

} // namespace hp::ui
