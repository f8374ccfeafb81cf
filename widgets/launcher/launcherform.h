// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/launcher/jobschema.h"

#include <QHash>
#include <QJsonObject>
#include <QWidget>

namespace hp::ui {

/// A form generated from a JobSchema: one editor per field (spin box for integers, text with
/// number parsing for reals, check box, combo box, path with a browse button, text), with
/// the field's default, range and tooltip. GUI thread only.
class LauncherForm : public QWidget {
    Q_OBJECT
public:
    explicit LauncherForm(JobSchema schema, QWidget* parent = nullptr);

    const JobSchema& schema() const noexcept { return m_schema; }
    /// The values of the editors (empty texts left out).
    QJsonObject config() const;
    /// Puts `config` into the editors; fields it lacks get their defaults, unknown keys are
    /// ignored (a clone of an older job). A key may also be spelt with underscores, as a
    /// command stores its config in jobs.config (`image_size` for `image-size`).
    void setConfig(const QJsonObject& config);
    /// validateConfig() of config(), plus reals that do not parse ("lr: 'x' is not a number").
    QStringList errors() const;
    /// The editor of `key` (tests), or nullptr.
    QWidget* editor(const QString& key) const { return m_editors.value(key); }

Q_SIGNALS:
    /// An editor changed.
    void changed();

private:
    QWidget* makeEditor(const ConfigField& field);

    JobSchema m_schema;
    QHash<QString, QWidget*> m_editors;
};

} // namespace hp::ui
