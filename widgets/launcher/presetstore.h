// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QJsonObject>
#include <QString>
#include <QStringList>

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// Named job configurations of a project (the `presets` table): the launcher's "Save as
/// preset" and preset list. Each call is one short statement on the borrowed connection (the
/// GUI thread's); throws db::Error on a storage failure.
class PresetStore {
public:
    explicit PresetStore(db::Connection& connection)
        : m_connection(connection)
    {
    }

    /// Names of the presets of `kind`, sorted.
    QStringList names(const QString& kind);
    /// The preset's config; an empty object when there is none (or it is not a JSON object).
    QJsonObject load(const QString& kind, const QString& name);
    /// Creates or replaces the preset.
    void save(const QString& kind, const QString& name, const QJsonObject& config);
    void remove(const QString& kind, const QString& name);

private:
    db::Connection& m_connection;
};

} // namespace hp::ui
