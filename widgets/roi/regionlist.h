// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/roi/roiregion.h"

#include <QListWidget>

#include <vector>

namespace hp::ui {

/// The region list of a frame: one row per region in drawing order with its category colour,
/// category name, action layer, shape and size ("#3 COCO object · open · polygon, 7 points").
/// Selecting a row selects the region on the canvas (regionSelected). GUI thread only.
class RegionList : public QListWidget {
    Q_OBJECT
public:
    explicit RegionList(QWidget* parent = nullptr);

    /// Replaces the rows; keeps the selected index when it still exists.
    void setRegions(const std::vector<core::RoiRegion>& regions);
    /// Selects row `index` without emitting regionSelected (-1 clears).
    void selectRegion(int index);

    /// One row's text (also used by tests).
    static QString describe(int index, const core::RoiRegion& region);

Q_SIGNALS:
    void regionSelected(int index);
};

} // namespace hp::ui
