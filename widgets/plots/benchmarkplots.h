// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>

namespace hp::core {
struct RoiReport;
struct GaoReport;
struct StatesReport;
} // namespace hp::core

namespace hp::ui {

class EvalPlot;

/// Fills `plot` (cleared first) with an EPIC-ROI result: the precision-recall curves of every
/// category (one colour each; solid 0 % slack, dashed 1 %), as the trapezoid AP integrates
/// them, and the AP per category for both slacks. `method` names the predictions.
void showRoiReport(EvalPlot& plot, const core::RoiReport& report, const QString& method);
/// GAO: AP per grasp next to the chance AP (just the chance AP for a chance run).
void showGaoReport(EvalPlot& plot, const core::GaoReport& report, const QString& method);
/// EPIC-STATES: AP per state (skipped states have no bar).
void showStatesReport(EvalPlot& plot, const core::StatesReport& report, const QString& method);

} // namespace hp::ui
