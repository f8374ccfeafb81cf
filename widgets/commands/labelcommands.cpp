// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/commands/labelcommands.h"

#include "core/labels/statelabel.h"

#include <algorithm>
#include <exception>

namespace hp::ui {

LabelEditCommand::LabelEditCommand(AnnotationStore& store, std::vector<LabelChange> changes,
                                   const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent)
    , m_store(store)
    , m_changes(std::move(changes))
{
}

void LabelEditCommand::redo()
{
    apply(true);
}

void LabelEditCommand::undo()
{
    apply(false);
}

void LabelEditCommand::apply(bool forward)
{
    try {
        m_store.applyLabels(m_changes, forward);
    } catch (const std::exception& e) {
        setObsolete(true);
        m_store.noteFailure(QString::fromUtf8(e.what()));
    }
}

LabelEditor::LabelEditor(db::Connection& connection, std::string annotator)
    : m_connection(connection)
    , m_annotator(std::move(annotator))
{
}

std::vector<std::string> LabelEditor::applicableStates(std::string_view category)
{
    std::vector<std::string> out;
    for (const db::StateSchemaEntry& e : db::LabelRepository(m_connection).schemaFor(category))
        out.push_back(e.state);
    return out;
}

LabelChange LabelEditor::write(const db::StateCropRecord& crop, std::vector<std::string> states)
{
    const auto labels = db::LabelRepository(m_connection).labelsOf(crop.id);
    LabelChange change;
    db::StateLabelRecord after;
    if (!labels.empty()) {
        change.before = labels.back();
        after = labels.back();
    } else {
        after.cropId = crop.id;
    }
    after.states = core::formatStateList(states);
    after.annotator = m_annotator;
    after.labelledAt = db::LabelRepository(m_connection).now();
    // A changed label needs a fresh review.
    after.review = db::ReviewStatus::Pending;
    after.reviewComment.clear();
    after.reviewer.clear();
    after.reviewedAt.clear();
    change.after = after;
    return change;
}

std::optional<LabelChange> LabelEditor::pressState(std::int64_t cropId, std::string_view state)
{
    const auto crop = db::LabelRepository(m_connection).crop(cropId);
    if (!crop)
        return std::nullopt;
    const std::vector<std::string> order = applicableStates(crop->category);
    if (std::find(order.begin(), order.end(), state) == order.end())
        return std::nullopt;
    const auto labels = db::LabelRepository(m_connection).labelsOf(cropId);
    const std::vector<std::string> current =
        labels.empty() ? std::vector<std::string>() : core::parseStateList(labels.back().states);
    return write(*crop, core::toggleState(current, state, order));
}

std::optional<LabelChange> LabelEditor::setStates(std::int64_t cropId,
                                                  const std::vector<std::string>& states)
{
    const auto crop = db::LabelRepository(m_connection).crop(cropId);
    if (!crop)
        return std::nullopt;
    const std::vector<std::string> order = applicableStates(crop->category);
    for (const std::string& s : states)
        if (std::find(order.begin(), order.end(), s) == order.end())
            return std::nullopt;
    return write(*crop, core::normalizeStates(states, order));
}

std::optional<LabelChange> LabelEditor::review(std::int64_t labelId, db::ReviewStatus status,
                                               const std::string& comment)
{
    const auto label = db::LabelRepository(m_connection).label(labelId);
    if (!label)
        return std::nullopt;
    LabelChange change{label, label};
    change.after->review = status;
    change.after->reviewComment = comment;
    change.after->reviewer = status == db::ReviewStatus::Pending ? std::string() : m_annotator;
    change.after->reviewedAt = status == db::ReviewStatus::Pending
                                   ? std::string()
                                   : db::LabelRepository(m_connection).now();
    return change;
}

} // namespace hp::ui
