// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLineEdit;
class QTabWidget;
class QTreeWidget;
class QUndoStack;
class QUndoView;

namespace hp::ui {

class AnnotationStore;
class ProjectSession;
class SchemaEditor;
class StateLabeller;

/// The EPIC-STATES view: the work-queue filters (category, participant, split, track,
/// labelled, review status), labelling or reviewer mode, list or grid, the labeller
/// (StateLabeller), and side panels with the progress per category and state, the undo
/// history (Ctrl+Z / Ctrl+Shift+Z) and the label schema editor. Every edit is written to the
/// project as it is made. GUI thread only.
class StatesView : public QWidget {
    Q_OBJECT
public:
    explicit StatesView(ProjectSession& session, QWidget* parent = nullptr);
    ~StatesView() override;

    /// Who new labels and reviews are recorded for (Settings::annotatorName()).
    void setAnnotator(const QString& name);

    /// The labeller of the open project, nullptr when none is open.
    StateLabeller* labeller() const noexcept { return m_labeller; }
    QUndoStack* undoStack() const noexcept { return m_stack; }
    QTreeWidget* progress() const noexcept { return m_progress; }
    AnnotationStore* store() const noexcept { return m_store; }

    /// Re-reads the queue with the filter controls' values.
    void applyFilter();

Q_SIGNALS:
    /// "Neighbours" was pressed: show the nearest neighbours of the current crop (its file
    /// name, as `handprobe embed --images` indexes it).
    void neighboursRequested(const QString& cropFile);

private:
    void onProjectOpened();
    void onProjectClosed();
    void refreshFilterChoices();
    void refreshProgress();

    ProjectSession& m_session;
    QString m_annotator;
    QUndoStack* m_stack;
    AnnotationStore* m_store = nullptr;
    StateLabeller* m_labeller = nullptr;
    QWidget* m_body;
    QComboBox* m_category;
    QComboBox* m_participant;
    QComboBox* m_split;
    QLineEdit* m_track;
    QComboBox* m_labelled;
    QComboBox* m_review;
    QCheckBox* m_reviewMode;
    QCheckBox* m_grid;
    QTabWidget* m_side;
    QTreeWidget* m_progress;
    QUndoView* m_history;
    SchemaEditor* m_schema = nullptr;
};

} // namespace hp::ui
