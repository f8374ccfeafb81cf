// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QByteArray>
#include <QSettings>
#include <QString>
#include <QStringList>

namespace hp::app {

/// GUI preferences with one typed accessor per entry (no string-keyed lookups elsewhere).
class Settings {
public:
    Settings();
    /// For tests: settings in an INI file of their own.
    explicit Settings(const QString& iniFile);

    QStringList recentProjects() const;
    /// Moves `file` to the front of the recent list (at most kMaxRecent entries).
    void addRecentProject(const QString& file);
    void removeRecentProject(const QString& file);

    QByteArray windowGeometry() const;
    void setWindowGeometry(const QByteArray& geometry);
    QByteArray windowState() const;
    void setWindowState(const QByteArray& state);

    QString lastDirectory() const;
    void setLastDirectory(const QString& dir);

    QString annotatorName() const;
    void setAnnotatorName(const QString& name);

    static constexpr int kMaxRecent = 10;

private:
    QSettings m_settings;
};

} // namespace hp::app
