// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/migrations.h"

#include "core/base/text.h"
#include "db/connection.h"

#include <sqlite3.h>

namespace hp::db {

int latestSchemaVersion()
{
    const auto& list = migrations();
    return list.empty() ? 0 : list.back().version;
}

int schemaVersion(Connection& connection)
{
    return int(connection.queryInt("PRAGMA user_version"));
}

void migrate(Connection& connection, int targetVersion)
{
    const int latest = latestSchemaVersion();
    if (targetVersion < 0)
        targetVersion = latest;
    const int current = schemaVersion(connection);
    if (current > latest)
        throw Error(SQLITE_ERROR, core::str(connection.path().string(), ": project schema version ",
                                            current, " is newer than this HandProbe (knows up to ",
                                            latest, "); open it with a newer version"));
    for (const Migration& m : migrations()) {
        if (m.version <= current || m.version > targetVersion)
            continue;
        try {
            Transaction tx(connection);
            connection.exec(m.sql);
            connection.prepare("INSERT INTO schema_migrations(version, name) VALUES (?, ?)")
                .bindAll(std::int64_t(m.version), m.name)
                .run();
            connection.exec(core::str("PRAGMA user_version = ", m.version));
            tx.commit();
        } catch (const Error& e) {
            throw Error(e.code(), core::str(connection.path().string(), ": migration ", m.version,
                                            " (", m.name, ") failed: ", e.what()));
        }
    }
}

} // namespace hp::db
