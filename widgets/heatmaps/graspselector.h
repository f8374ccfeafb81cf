// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QComboBox>
#include <QIcon>

namespace hp::ui {

/// "Large Diameter" for 1 ... "Inferior Pincer" for 33 (reference.md §5.6); empty outside.
QString graspName(int grasp);

/// Coarse family of a GAO grasp, read from the words of its name (power: wraps, hooks,
/// spheres, ...; precision: pinches, tripods, ...; the rest intermediate). It only picks the
/// pictogram.
enum class GraspFamily { Power, Intermediate, Precision };
GraspFamily graspFamily(int grasp);

/// A 24 px pictogram of grasp `grasp` (1..33): an object disc sized by the family with the
/// fingertips that hold it (a wrapping arc for power grasps, a bar for intermediate ones,
/// two to four tip dots for precision grasps) and the id. Drawn, not loaded.
QIcon graspPictogram(int grasp);

/// Which heatmap channel to show: the interaction region (ROI, id 0) or one of the 33 GAO
/// grasps (ids 1..33), listed with their names and pictograms.
class GraspSelector : public QComboBox {
    Q_OBJECT
public:
    explicit GraspSelector(QWidget* parent = nullptr);

    /// 0 for ROI, else the 1-based grasp id.
    int grasp() const;
    void setGrasp(int grasp);

Q_SIGNALS:
    void graspChanged(int grasp);
};

} // namespace hp::ui
