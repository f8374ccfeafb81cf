// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/labelrepository.h"
#include "db/roirepository.h"

#include <QList>
#include <QObject>
#include <QString>

#include <optional>
#include <vector>

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// One label row before and after an edit; nullopt on a side means the row does not exist
/// there (an insertion or a deletion).
struct LabelChange {
    std::optional<db::StateLabelRecord> before;
    std::optional<db::StateLabelRecord> after;
};

/// One region before and after an edit (nullopt: absent on that side).
struct RegionChange {
    std::optional<db::RoiRegionRecord> before;
    std::optional<db::RoiRegionRecord> after;
};

/// The write side of annotation: applies label and region edits to the project, each call
/// in its own transaction (db::writeTransaction), and says what changed so every view
/// showing it reloads. The undo commands (labelcommands.h, regioncommands.h) and the headless
/// `annotate-script` go through it, so GUI edits, scripted edits and their undo/redo share one
/// code path and a process killed at any moment loses at most the edit being written.
///
/// Lives on the thread of `connection` (the GUI thread for the session's project); the
/// connection must outlive the store. Write failures are thrown (db::Error, core::Error)
/// and leave the project as it was.
class AnnotationStore : public QObject {
    Q_OBJECT
public:
    explicit AnnotationStore(db::Connection& connection, QObject* parent = nullptr);

    db::Connection& connection() const noexcept { return m_connection; }

    /// Applies `changes` (forward: before -> after; backward: after -> before, in reverse
    /// order) in one transaction. Inserted and updated rows are read back into the side
    /// applied (ids, uids and database timestamps), so redoing an undone insertion brings the
    /// row back with the same id and uid. Emits labelsChanged with the crops touched.
    void applyLabels(std::vector<LabelChange>& changes, bool forward);
    /// The same for regions; emits regionsChanged once per frame touched.
    void applyRegions(std::vector<RegionChange>& changes, bool forward);

    /// Called by an undo command whose write failed (it is then dropped from its stack):
    /// remembers `message` for takeFailure() and emits editFailed.
    void noteFailure(const QString& message);
    /// The message of the last failed write since the previous call, or empty.
    QString takeFailure();

Q_SIGNALS:
    /// A write failed and the edit was not made; `message` names the problem.
    void editFailed(const QString& message);
    void labelsChanged(const QList<qint64>& cropIds);
    void regionsChanged(qint64 frameId);

private:
    db::Connection& m_connection;
    QString m_failure;
};

} // namespace hp::ui
