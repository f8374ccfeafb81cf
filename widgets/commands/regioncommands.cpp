// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/commands/regioncommands.h"

#include <exception>

namespace hp::ui {

RegionEditCommand::RegionEditCommand(AnnotationStore& store, std::vector<RegionChange> changes,
                                     const QString& text, int mergeKey, QUndoCommand* parent)
    : QUndoCommand(text, parent)
    , m_store(store)
    , m_changes(std::move(changes))
    , m_mergeKey(mergeKey)
{
}

void RegionEditCommand::redo()
{
    apply(true);
}

void RegionEditCommand::undo()
{
    apply(false);
}

bool RegionEditCommand::mergeWith(const QUndoCommand* other)
{
    const auto* next = dynamic_cast<const RegionEditCommand*>(other);
    if (!next || next->m_mergeKey != m_mergeKey || m_changes.size() != 1 ||
        next->m_changes.size() != 1)
        return false;
    const RegionChange& mine = m_changes.front();
    const RegionChange& theirs = next->m_changes.front();
    if (!mine.after || !theirs.before || !theirs.after || mine.after->id != theirs.before->id)
        return false;
    m_changes.front().after = theirs.after;
    return true;
}

void RegionEditCommand::apply(bool forward)
{
    try {
        m_store.applyRegions(m_changes, forward);
    } catch (const std::exception& e) {
        setObsolete(true);
        m_store.noteFailure(QString::fromUtf8(e.what()));
    }
}

namespace regionedits {

RegionChange add(std::int64_t frameId, core::RoiRegion region)
{
    return {std::nullopt, db::RoiRegionRecord{0, frameId, {}, std::move(region)}};
}

RegionChange replace(const db::RoiRegionRecord& before, core::RoiRegion region)
{
    db::RoiRegionRecord after = before;
    after.region = std::move(region);
    return {before, after};
}

RegionChange remove(const db::RoiRegionRecord& before)
{
    return {before, std::nullopt};
}

} // namespace regionedits
} // namespace hp::ui
