// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

/// One forward schema step, compiled in from db/migrations/NNNN_name.sql.
struct Migration {
    int version;
    std::string_view name;
    std::string_view sql;
};

/// All migrations, in ascending version order (generated at build time).
const std::vector<Migration>& migrations();

/// The newest schema version this build knows.
int latestSchemaVersion();

/// The schema version recorded in the file (PRAGMA user_version).
int schemaVersion(Connection& connection);

/// Applies every migration newer than the file's version, each in its own transaction, and
/// records it in `schema_migrations`. Applies only up to `targetVersion` when given (tests use
/// it to build files of every older version). Throws Error when the file is newer than this
/// build, naming both versions.
void migrate(Connection& connection, int targetVersion = -1);

} // namespace hp::db
