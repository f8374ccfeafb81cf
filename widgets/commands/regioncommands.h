// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/commands/annotationstore.h"

#include <QString>
#include <QUndoCommand>

#include <vector>

namespace hp::ui {

/// An undoable edit of ROI regions (draw, move a vertex, insert or delete one, change the
/// category, action or width, delete a region): redo writes every `after`, undo every
/// `before`, each in one transaction (AnnotationStore::applyRegions). A failed write marks
/// the command obsolete and reports the reason to the store (AnnotationStore::noteFailure).
///
/// With `mergeKey` non-zero, a command merges into the previous one with the same key when
/// both change the same single region (a run of width or property changes becomes one undo
/// step; every change is still written as it happens).
class RegionEditCommand : public QUndoCommand {
public:
    RegionEditCommand(AnnotationStore& store, std::vector<RegionChange> changes,
                      const QString& text, int mergeKey = 0, QUndoCommand* parent = nullptr);

    void redo() override;
    void undo() override;
    int id() const override { return m_mergeKey ? m_mergeKey : -1; }
    bool mergeWith(const QUndoCommand* other) override;

    const std::vector<RegionChange>& changes() const noexcept { return m_changes; }

private:
    void apply(bool forward);

    AnnotationStore& m_store;
    std::vector<RegionChange> m_changes;
    int m_mergeKey;
};

/// The changes of the common region edits (nothing is written until they go through a
/// RegionEditCommand). Geometry is validated when written (core::validateRoiRegion).
namespace regionedits {
/// A new region on frame `frameId`.
RegionChange add(std::int64_t frameId, core::RoiRegion region);
/// `before` becoming `region` (same id, frame and uid).
RegionChange replace(const db::RoiRegionRecord& before, core::RoiRegion region);
RegionChange remove(const db::RoiRegionRecord& before);
} // namespace regionedits

} // namespace hp::ui
