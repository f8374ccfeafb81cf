// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QComboBox;
class QTableWidget;

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// The label schema editor: for one object category, which states apply and the key of each
/// (table state_schema, seeded from EPIC-STATES by migration 0005). Checking a state adds it
/// to the category, unchecking removes it, editing the key cell changes its shortcut; each
/// change is written at once in its own transaction and announced with schemaChanged().
/// The exclusive pairs and `ambiguous` are rules of the states themselves
/// (core/labels/statelabel.h), not of the schema. GUI thread only.
class SchemaEditor : public QWidget {
    Q_OBJECT
public:
    explicit SchemaEditor(db::Connection& connection, QWidget* parent = nullptr);

    /// Shows the schema of `category` ("*": the default schema).
    void setCategory(const QString& category);
    QString category() const;
    /// Re-reads the categories and the shown schema.
    void reload();

    QTableWidget* table() const noexcept { return m_table; }

Q_SIGNALS:
    void schemaChanged(const QString& category);
    void failed(const QString& message);

private:
    void fill();
    void onItemChanged(int row, int column);

    db::Connection& m_connection;
    QComboBox* m_categories;
    QTableWidget* m_table;
    bool m_filling = false;
};

} // namespace hp::ui
