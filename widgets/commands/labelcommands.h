// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/commands/annotationstore.h"

#include <QString>
#include <QUndoCommand>

#include <string>
#include <string_view>
#include <vector>

namespace hp::ui {

/// An undoable edit of crop labels: redo writes every `after`, undo every `before` (see
/// AnnotationStore::applyLabels), each in one transaction. A write that fails marks the
/// command obsolete (QUndoStack then drops it) and reports the reason to the store
/// (AnnotationStore::noteFailure), so the stack never claims an edit the project does not hold.
class LabelEditCommand : public QUndoCommand {
public:
    LabelEditCommand(AnnotationStore& store, std::vector<LabelChange> changes, const QString& text,
                     QUndoCommand* parent = nullptr);

    void redo() override;
    void undo() override;

    const std::vector<LabelChange>& changes() const noexcept { return m_changes; }

private:
    void apply(bool forward);

    AnnotationStore& m_store;
    std::vector<LabelChange> m_changes;
};

/// Builders of label edits with the schema rules (core/labels/statelabel.h). They read the
/// current state from the project and return the change; nothing is written until the
/// change goes through a LabelEditCommand.
class LabelEditor {
public:
    LabelEditor(db::Connection& connection, std::string annotator);

    const std::string& annotator() const noexcept { return m_annotator; }
    void setAnnotator(std::string annotator) { m_annotator = std::move(annotator); }

    /// The states of `category` in schema order (what the buttons offer).
    std::vector<std::string> applicableStates(std::string_view category);

    /// Pressing the key of `state` on crop `cropId`: toggles it with the exclusive-pair and
    /// ambiguous rules in the schema order, writing the crop's current label (a new label by
    /// this annotator when the crop has none). nullopt when `state` does not apply to the
    /// crop's category (the UI offers only applicable states) or the crop is unknown.
    std::optional<LabelChange> pressState(std::int64_t cropId, std::string_view state);
    /// Sets crop `cropId`'s current label to `states` (normalised by the rules; empty
    /// clears it). Non-applicable states are refused: nullopt.
    std::optional<LabelChange> setStates(std::int64_t cropId,
                                         const std::vector<std::string>& states);
    /// The review of label `labelId`: status, comment and this annotator as reviewer.
    std::optional<LabelChange> review(std::int64_t labelId, db::ReviewStatus status,
                                      const std::string& comment);

private:
    /// The change that writes `states` as the current label of `crop`.
    LabelChange write(const db::StateCropRecord& crop, std::vector<std::string> states);

    db::Connection& m_connection;
    std::string m_annotator;
};

} // namespace hp::ui
