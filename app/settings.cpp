// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/settings.h"

#include <QDir>

namespace hp::app {
namespace {
const QString kRecent = QStringLiteral("projects/recent");
const QString kGeometry = QStringLiteral("window/geometry");
const QString kState = QStringLiteral("window/state");
const QString kLastDir = QStringLiteral("files/lastDirectory");
const QString kAnnotator = QStringLiteral("annotation/annotator");
} // namespace

Settings::Settings()
    : m_settings(QStringLiteral("HandProbe"), QStringLiteral("HandProbe"))
{
}

Settings::Settings(const QString& iniFile)
    : m_settings(iniFile, QSettings::IniFormat)
{
}

QStringList Settings::recentProjects() const
{
    return m_settings.value(kRecent).toStringList();
}

void Settings::addRecentProject(const QString& file)
{
    const QString path = QDir::cleanPath(QDir(file).absolutePath());
    QStringList list = recentProjects();
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecent)
        list.removeLast();
    m_settings.setValue(kRecent, list);
}

void Settings::removeRecentProject(const QString& file)
{
    QStringList list = recentProjects();
    list.removeAll(file);
    m_settings.setValue(kRecent, list);
}

QByteArray Settings::windowGeometry() const
{
    return m_settings.value(kGeometry).toByteArray();
}
void Settings::setWindowGeometry(const QByteArray& geometry)
{
    m_settings.setValue(kGeometry, geometry);
}
QByteArray Settings::windowState() const
{
    return m_settings.value(kState).toByteArray();
}
void Settings::setWindowState(const QByteArray& state)
{
    m_settings.setValue(kState, state);
}

QString Settings::lastDirectory() const
{
    return m_settings.value(kLastDir, QDir::homePath()).toString();
}
void Settings::setLastDirectory(const QString& dir)
{
    m_settings.setValue(kLastDir, dir);
}

QString Settings::annotatorName() const
{
    return m_settings.value(kAnnotator, qEnvironmentVariable("USER")).toString();
}
void Settings::setAnnotatorName(const QString& name)
{
    m_settings.setValue(kAnnotator, name);
}

} // namespace hp::app
