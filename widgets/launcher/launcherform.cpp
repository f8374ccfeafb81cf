// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/launcher/launcherform.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QSpinBox>
#include <QToolButton>

#include <cmath>
#include <optional>

namespace hp::ui {
namespace {

using Type = ConfigField::Type;

QString rangeText(const ConfigField& f)
{
    if (f.type != Type::Integer && f.type != Type::Real)
        return {};
    return QStringLiteral(" [%1, %2]").arg(f.minimum).arg(f.maximum);
}

/// A real typed as text ("1e-4"); nullopt when it does not parse.
std::optional<double> parseReal(const QString& text)
{
    bool ok = false;
    const double v = text.trimmed().toDouble(&ok);
    return ok && std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

} // namespace

LauncherForm::LauncherForm(JobSchema schema, QWidget* parent)
    : QWidget(parent)
    , m_schema(std::move(schema))
{
    auto* layout = new QFormLayout(this);
    layout->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    for (const ConfigField& f : m_schema.fields) {
        QWidget* editor = makeEditor(f);
        editor->setToolTip(f.tooltip + rangeText(f));
        editor->setObjectName(f.key);
        m_editors.insert(f.key, editor);
        const QString label = f.required ? f.label + QStringLiteral(" *") : f.label;
        if (f.type == Type::File || f.type == Type::Folder) {
            auto* row = new QWidget(this);
            auto* h = new QHBoxLayout(row);
            h->setContentsMargins(0, 0, 0, 0);
            h->addWidget(editor);
            auto* browse = new QToolButton(row);
            browse->setText(QStringLiteral("…"));
            browse->setToolTip(tr("Choose"));
            h->addWidget(browse);
            auto* line = static_cast<QLineEdit*>(editor);
            const bool folder = f.type == Type::Folder;
            const bool output = f.key == QLatin1String("out");
            connect(browse, &QToolButton::clicked, this, [this, line, folder, output, f] {
                const QString chosen =
                    folder   ? QFileDialog::getExistingDirectory(this, f.label, line->text())
                    : output ? QFileDialog::getSaveFileName(this, f.label, line->text())
                             : QFileDialog::getOpenFileName(this, f.label, line->text());
                if (!chosen.isEmpty())
                    line->setText(chosen);
            });
            layout->addRow(label, row);
        } else {
            layout->addRow(label, editor);
        }
    }
    setConfig(defaultConfig(m_schema));
}

QWidget* LauncherForm::makeEditor(const ConfigField& f)
{
    switch (f.type) {
    case Type::Integer: {
        auto* spin = new QSpinBox(this);
        spin->setRange(int(f.minimum), int(f.maximum));
        connect(spin, &QSpinBox::valueChanged, this, &LauncherForm::changed);
        return spin;
    }
    case Type::Boolean: {
        auto* check = new QCheckBox(this);
        connect(check, &QCheckBox::toggled, this, &LauncherForm::changed);
        return check;
    }
    case Type::Choice: {
        auto* combo = new QComboBox(this);
        combo->addItems(f.choices);
        connect(combo, &QComboBox::currentIndexChanged, this, &LauncherForm::changed);
        return combo;
    }
    default: {
        auto* line = new QLineEdit(this);
        if (f.type == Type::Real)
            line->setPlaceholderText(QString::number(f.defaultValue.toDouble(), 'g', 6));
        connect(line, &QLineEdit::textChanged, this, &LauncherForm::changed);
        return line;
    }
    }
}

QJsonObject LauncherForm::config() const
{
    QJsonObject out;
    for (const ConfigField& f : m_schema.fields) {
        QWidget* editor = m_editors.value(f.key);
        switch (f.type) {
        case Type::Integer:
            out.insert(f.key, static_cast<QSpinBox*>(editor)->value());
            break;
        case Type::Boolean:
            out.insert(f.key, static_cast<QCheckBox*>(editor)->isChecked());
            break;
        case Type::Choice:
            out.insert(f.key, static_cast<QComboBox*>(editor)->currentText());
            break;
        case Type::Real: {
            const QString text = static_cast<QLineEdit*>(editor)->text();
            if (const auto v = parseReal(text))
                out.insert(f.key, *v);
            else if (!text.trimmed().isEmpty())
                out.insert(f.key, text); // kept as text so validation names the problem
            break;
        }
        default:
            if (const QString text = static_cast<QLineEdit*>(editor)->text().trimmed();
                !text.isEmpty())
                out.insert(f.key, text);
        }
    }
    return out;
}

void LauncherForm::setConfig(const QJsonObject& config)
{
    const QJsonObject defaults = defaultConfig(m_schema);
    for (const ConfigField& f : m_schema.fields) {
        // A job's stored config (jobs.config, written by the command) spells keys as its
        // config JSON does: `image_size` for the option `image-size`.
        const QString stored = QString(f.key).replace(QLatin1Char('-'), QLatin1Char('_'));
        const QJsonValue v = config.contains(f.key)    ? config.value(f.key)
                             : config.contains(stored) ? config.value(stored)
                                                       : defaults.value(f.key);
        QWidget* editor = m_editors.value(f.key);
        switch (f.type) {
        case Type::Integer:
            static_cast<QSpinBox*>(editor)->setValue(v.toInt());
            break;
        case Type::Boolean:
            static_cast<QCheckBox*>(editor)->setChecked(v.toBool());
            break;
        case Type::Choice: {
            auto* combo = static_cast<QComboBox*>(editor);
            combo->setCurrentIndex(std::max(0, int(combo->findText(v.toString()))));
            break;
        }
        case Type::Real:
            static_cast<QLineEdit*>(editor)->setText(
                v.isDouble() ? QString::number(v.toDouble(), 'g', 12) : v.toString());
            break;
        default:
            static_cast<QLineEdit*>(editor)->setText(v.toString());
        }
    }
}

QStringList LauncherForm::errors() const
{
    QStringList out;
    const QJsonObject c = config();
    for (const ConfigField& f : m_schema.fields)
        if (f.type == Type::Real && c.value(f.key).isString())
            out << tr("%1: '%2' is not a number").arg(f.key, c.value(f.key).toString());
    for (const QString& e : validateConfig(m_schema, c))
        if (!e.endsWith(QLatin1String(": not a number")))
            out << e;
    return out;
}

} // namespace hp::ui
