// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/roirepository.h"

#include <QWidget>

#include <vector>

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QSlider;
class QUndoStack;
class QUndoView;

namespace hp::ui {

class AnnotationStore;
class ProjectSession;
class RegionList;
class RoiCanvas;

/// The EPIC-ROI view: the project's frames, the drawing canvas (RoiCanvas) with its tools
/// (V select, P polygon, L polyline, B brush, E eraser, H hand; keys 1-4 on the toolbar pick
/// the category: COCO object, non-COCO object, COCO part, non-COCO part), the action layer,
/// stroke width and opacity, the region list and the undo history. Every drawn or edited
/// region is a RegionEditCommand written to the project in its own transaction. GUI thread
/// only.
class RoiView : public QWidget {
    Q_OBJECT
public:
    explicit RoiView(ProjectSession& session, QWidget* parent = nullptr);
    ~RoiView() override;

    RoiCanvas* canvas() const noexcept { return m_canvas; }
    RegionList* regionList() const noexcept { return m_regions; }
    QUndoStack* undoStack() const noexcept { return m_stack; }
    AnnotationStore* store() const noexcept { return m_store; }
    QListWidget* frameList() const noexcept { return m_frames; }

    /// Shows frame `frameId` of the open project; false when there is no such frame.
    bool openFrame(qint64 frameId);
    qint64 currentFrame() const noexcept { return m_frame.id; }
    /// The stored regions of the current frame, in drawing order.
    const std::vector<db::RoiRegionRecord>& storedRegions() const noexcept { return m_stored; }

private:
    /// "1 region", "N regions" (the frame list).
    static QString regionCount(int n);
    void onProjectOpened();
    void onProjectClosed();
    void reloadFrames();
    void reloadRegions();
    void onDrawn(const core::RoiRegion& region);
    void onEdited(int index, const core::RoiRegion& region);
    void onDeleted(int index);
    /// Sets the attribute controls from the selected region (without editing it).
    void showSelected();
    /// Applies the attribute controls to the selected region (one merged undo step per run).
    void onRegionProperty();

    ProjectSession& m_session;
    QUndoStack* m_stack;
    AnnotationStore* m_store = nullptr;
    RoiCanvas* m_canvas;
    RegionList* m_regions;
    QListWidget* m_frames;
    QUndoView* m_history;
    QButtonGroup* m_tools;
    QComboBox* m_categoryBox;
    QComboBox* m_action;
    QComboBox* m_layer;
    QDoubleSpinBox* m_width;
    QSlider* m_opacity;
    QLabel* m_status;
    db::RoiFrameRecord m_frame;
    std::vector<db::RoiRegionRecord> m_stored;
    bool m_syncing = false;
};

} // namespace hp::ui
