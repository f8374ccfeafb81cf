// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/tracks/tracktablemodel.h"

namespace hp::core {
class Feedback;
}
namespace hp::db {
class Connection;
}

namespace hp::ui {

/// Every object track of the project for the track table: two queries (videos, then the
/// tracks' summary columns, read from the covering index tracks_summary: the rows' entries
/// and samples BLOBs are never read), then sorted by `sortColumn` and `order`
/// (sortTrackRows; -1 keeps the load order), so the GUI thread only installs the result.
/// Reports progress in "tracks". Use the connection's thread; throws db::Error, CanceledError
/// when `feedback` is cancelled.
TrackTable loadTrackTable(db::Connection& connection, core::Feedback& feedback, int sortColumn = -1,
                          Qt::SortOrder order = Qt::AscendingOrder);

/// The tracks query loadTrackTable runs (for a test that checks SQLite answers it from a
/// covering index).
const char* trackTableQuery();

} // namespace hp::ui
