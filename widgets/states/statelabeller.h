// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/commands/labelcommands.h"

#include <QImage>
#include <QTimer>
#include <QWidget>

#include <cstdint>
#include <map>
#include <memory>

class QLabel;
class QLineEdit;
class QListView;
class QPushButton;
class QHBoxLayout;
class QUndoStack;

namespace hp::db {
class Project;
struct StateCropRecord;
} // namespace hp::db

namespace hp::ui {

class CropImageSource;
class CropQueueModel;
class VideoContextLoader;

/// The EPIC-STATES labelling view: the work queue (a list, or a grid of thumbnails with
/// multi-select), the selected crop large, its full frame with the box and frames before and
/// after, one button per applicable state with its key, and in reviewer mode the review bar.
///
/// Keyboard (docs/annotation.md "Keys"): the key on a state button toggles that state on the
/// selected crops (schema rules: one of a pair clears its opposite, ambiguous clears the
/// rest); Return accepts and goes on (labelling: next crop; review: accept and next pending
/// label); Delete rejects in review (with the comment typed in the bar); Backspace goes back;
/// U jumps to the next unlabelled crop; G switches list/grid; L propagates the crop's label
/// along its track, one crop a tick, until Esc (or the track ends). Every edit is a
/// LabelEditCommand on `stack`, written in its own transaction. GUI thread only.
class StateLabeller : public QWidget {
    Q_OBJECT
public:
    StateLabeller(db::Project& project, AnnotationStore& store, QUndoStack& stack,
                  const QString& annotator, QWidget* parent = nullptr);
    ~StateLabeller() override;

    CropQueueModel* model() const noexcept { return m_model; }
    QListView* queueView() const noexcept { return m_list; }
    LabelEditor& editor() noexcept { return m_editor; }

    /// The crop shown (the queue's current row), 0 when none.
    qint64 currentCrop() const;
    /// Makes row `row` of the queue current (and the only selected one).
    void selectRow(int row);

    void setGridMode(bool grid);
    bool gridMode() const noexcept { return m_grid; }
    void setReviewMode(bool review);
    bool reviewMode() const noexcept { return m_review; }
    bool isPropagating() const noexcept { return m_propagation.isActive(); }

    /// Toggles `state` on the selected crops (one undo step); false when it applies to none.
    bool pressState(const QString& state);
    /// Return: labelling moves to the next crop; review accepts the label and moves on.
    void acceptAndNext();
    /// Review: rejects the current label with the comment typed in the review bar.
    void rejectCurrent();
    void next();
    void previous();
    /// Selects the next crop without a label; false when every crop has one.
    bool nextUnlabelled();
    /// Starts propagating the current crop's label to the following crops of its track.
    void startPropagation();
    void stopPropagation();

    /// What the image panels show for the current crop (null while missing or decoding):
    /// the crop, and context frame `k` (the offsets -30, -15, +15, +30 frames).
    const QImage& cropImage() const noexcept { return m_cropImage; }
    QImage contextImage(int k) const;

    /// Handles a key of the keyboard scheme above; true when it was one.
    bool handleKey(int key, Qt::KeyboardModifiers modifiers, const QString& text);

Q_SIGNALS:
    /// The current crop or its label changed (the view updates its progress panel).
    void currentChanged(qint64 cropId);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    void showCurrent();
    /// The crop, its frame with the box and the context frames of `crop`: from image files
    /// at once, or from its video file as VideoContextLoader delivers them.
    void showImages(const db::StateCropRecord& crop);
    void rebuildButtons(const std::string& category);
    void propagateStep();
    std::vector<qint64> selectedCrops() const;
    void push(std::vector<LabelChange> changes, const QString& text);

    db::Project& m_project;
    AnnotationStore& m_store;
    QUndoStack& m_stack;
    LabelEditor m_editor;
    std::unique_ptr<CropImageSource> m_images;
    CropQueueModel* m_model;
    QListView* m_list;
    QLabel* m_crop;
    QLabel* m_frame;
    std::vector<QLabel*> m_context;
    QLabel* m_info;
    QWidget* m_buttonBox;
    QHBoxLayout* m_buttonLayout;
    std::vector<QPushButton*> m_buttons;
    std::string m_buttonCategory;
    QWidget* m_reviewBar;
    QLineEdit* m_comment;
    QLabel* m_reviewInfo;
    QImage m_cropImage;
    QImage m_frameImage;
    std::vector<QImage> m_contextImages;
    VideoContextLoader* m_loader;
    std::int64_t m_videoCrop = 0;                 ///< the crop whose frames are decoded
    std::map<std::int64_t, QImage> m_videoFrames; ///< its frames so far, by frame number
    bool m_grid = false;
    bool m_review = false;
    QTimer m_propagation;
    std::string m_propagatedStates;
    std::string m_propagatedTrack;
};

} // namespace hp::ui
