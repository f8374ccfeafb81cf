// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/launcher/presetstore.h"

#include "db/connection.h"

#include <QJsonDocument>

namespace hp::ui {

QStringList PresetStore::names(const QString& kind)
{
    auto st = m_connection.prepare("SELECT name FROM presets WHERE kind = ? ORDER BY name");
    st.bind(1, kind.toStdString());
    QStringList out;
    while (st.step())
        out << QString::fromStdString(st.columnText(0));
    return out;
}

QJsonObject PresetStore::load(const QString& kind, const QString& name)
{
    auto st = m_connection.prepare("SELECT config FROM presets WHERE kind = ? AND name = ?");
    st.bind(1, kind.toStdString());
    st.bind(2, name.toStdString());
    if (!st.step())
        return {};
    return QJsonDocument::fromJson(QByteArray::fromStdString(st.columnText(0))).object();
}

void PresetStore::save(const QString& kind, const QString& name, const QJsonObject& config)
{
    const std::string json = QJsonDocument(config).toJson(QJsonDocument::Compact).toStdString();
    db::writeTransaction(m_connection, [&] {
        auto st =
            m_connection.prepare("INSERT INTO presets(kind, name, config) VALUES(?, ?, ?) "
                                 "ON CONFLICT(kind, name) DO UPDATE SET config = excluded.config");
        st.bind(1, kind.toStdString());
        st.bind(2, name.toStdString());
        st.bind(3, json);
        st.run();
    });
}

void PresetStore::remove(const QString& kind, const QString& name)
{
    db::writeTransaction(m_connection, [&] {
        auto st = m_connection.prepare("DELETE FROM presets WHERE kind = ? AND name = ?");
        st.bind(1, kind.toStdString());
        st.bind(2, name.toStdString());
        st.run();
    });
}

} // namespace hp::ui
