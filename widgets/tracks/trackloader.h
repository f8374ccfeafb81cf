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
/// tracks' summary columns; entries and samples stay in the database). Use the connection's
/// thread; throws db::Error, CanceledError when `feedback` is cancelled.
TrackTable loadTrackTable(db::Connection& connection, core::Feedback& feedback);

} // namespace hp::ui
