// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/states/schemaeditor.h"

#include "core/labels/statelabel.h"
#include "db/connection.h"
#include "db/labelrepository.h"

#include <QComboBox>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <map>
#include <set>

namespace hp::ui {
namespace {

/// Every state a category may use, in button order (EPIC-STATES, reference §4.1).
const std::vector<std::string>& allStates()
{
    static const std::vector<std::string> states = {"open",
                                                    "close",
                                                    "inhand",
                                                    "outofhand",
                                                    "raw",
                                                    "cooked",
                                                    "whole",
                                                    "cut",
                                                    "peeled",
                                                    "unpeeled",
                                                    std::string(core::kAmbiguousState)};
    return states;
}

} // namespace

SchemaEditor::SchemaEditor(db::Connection& connection, QWidget* parent)
    : QWidget(parent)
    , m_connection(connection)
    , m_categories(new QComboBox(this))
    , m_table(new QTableWidget(0, 2, this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(new QLabel(tr("States that apply to the category, and their keys:"), this));
    layout->addWidget(m_categories);
    layout->addWidget(m_table, 1);
    m_table->setHorizontalHeaderLabels({tr("State"), tr("Key")});
    m_table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    connect(m_categories, &QComboBox::currentTextChanged, this, [this] { fill(); });
    connect(m_table, &QTableWidget::cellChanged, this, &SchemaEditor::onItemChanged);
    reload();
}

void SchemaEditor::reload()
{
    const QString current = category();
    std::set<std::string> categories;
    for (const db::StateSchemaEntry& e : db::LabelRepository(m_connection).schema())
        categories.insert(e.category);
    for (const std::string& c : db::LabelRepository(m_connection).distinctValues("category"))
        categories.insert(c);
    const QSignalBlocker block(m_categories);
    m_categories->clear();
    for (const std::string& c : categories)
        m_categories->addItem(QString::fromStdString(c));
    m_categories->setCurrentIndex(std::max(0, m_categories->findText(current)));
    fill();
}

void SchemaEditor::setCategory(const QString& category)
{
    const int k = m_categories->findText(category);
    if (k >= 0)
        m_categories->setCurrentIndex(k);
}

QString SchemaEditor::category() const
{
    return m_categories->currentText();
}

void SchemaEditor::fill()
{
    m_filling = true;
    const std::string cat = category().toStdString();
    std::map<std::string, db::StateSchemaEntry> entries;
    for (const db::StateSchemaEntry& e : db::LabelRepository(m_connection).schemaFor(cat))
        if (e.category == cat)
            entries.emplace(e.state, e);
    m_table->setRowCount(int(allStates().size()));
    for (int r = 0; r < int(allStates().size()); ++r) {
        const std::string& state = allStates()[std::size_t(r)];
        const auto it = entries.find(state);
        auto* name = new QTableWidgetItem(QString::fromStdString(state));
        name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
        name->setCheckState(it != entries.end() ? Qt::Checked : Qt::Unchecked);
        auto* key = new QTableWidgetItem(
            it != entries.end() ? QString::fromStdString(it->second.shortcut) : QString());
        m_table->setItem(r, 0, name);
        m_table->setItem(r, 1, key);
    }
    m_filling = false;
}

void SchemaEditor::onItemChanged(int row, int /*column*/)
{
    if (m_filling || row < 0 || row >= int(allStates().size()))
        return;
    const std::string cat = category().toStdString();
    const std::string& state = allStates()[std::size_t(row)];
    const bool on = m_table->item(row, 0)->checkState() == Qt::Checked;
    const std::string key = m_table->item(row, 1)->text().trimmed().toUpper().toStdString();
    try {
        db::LabelRepository repo(m_connection);
        db::writeTransaction(m_connection, [&] {
            if (on)
                repo.putSchemaEntry({cat, state, key, row});
            else
                repo.removeSchemaEntry(cat, state);
        });
    } catch (const std::exception& e) {
        Q_EMIT failed(QString::fromUtf8(e.what()));
        fill();
        return;
    }
    Q_EMIT schemaChanged(category());
}

} // namespace hp::ui
