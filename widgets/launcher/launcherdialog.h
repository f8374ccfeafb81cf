// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>
#include <QJsonObject>

class QComboBox;
class QLabel;
class QPushButton;
class QScrollArea;

namespace hp::db {
class Connection;
}

namespace hp::ui {

class LauncherForm;
class PresetStore;

/// "New job": pick an engine job, fill its generated form (or a saved preset), see what is
/// wrong before starting, save the settings as a named preset. Accepting means "start";
/// kind() and config() then say what. Presets need a project connection (nullptr: the preset
/// row is disabled). GUI thread only.
class LauncherDialog : public QDialog {
    Q_OBJECT
public:
    explicit LauncherDialog(db::Connection* connection, QWidget* parent = nullptr);
    ~LauncherDialog() override;

    /// Shows job `kind` filled with `config` (re-run or clone of a past job).
    void setJob(const QString& kind, const QJsonObject& config);
    QString kind() const;
    QJsonObject config() const;
    LauncherForm* form() const noexcept { return m_form; }
    /// Whether Start is enabled (the config is valid).
    bool canStart() const;

    /// Saves the current config as preset `name` of the current kind; false without a project.
    bool savePreset(const QString& name);
    /// Loads preset `name` of the current kind into the form; false when there is none.
    bool loadPreset(const QString& name);

private:
    void showKind(int index);
    void refreshPresets();
    void revalidate();

    std::unique_ptr<PresetStore> m_presets;
    QComboBox* m_kinds;
    QComboBox* m_presetList;
    QPushButton* m_savePreset;
    QPushButton* m_deletePreset;
    QScrollArea* m_scroll;
    LauncherForm* m_form = nullptr;
    QLabel* m_errors;
    QLabel* m_command;
    QPushButton* m_start;
};

} // namespace hp::ui
