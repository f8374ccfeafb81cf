// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/launcher/launcherdialog.h"

#include "widgets/launcher/jobschema.h"
#include "widgets/launcher/launcherform.h"
#include "widgets/launcher/presetstore.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>

namespace hp::ui {

LauncherDialog::LauncherDialog(db::Connection* connection, QWidget* parent)
    : QDialog(parent)
    , m_presets(connection ? std::make_unique<PresetStore>(*connection) : nullptr)
    , m_kinds(new QComboBox(this))
    , m_presetList(new QComboBox(this))
    , m_savePreset(new QPushButton(tr("Save as preset…"), this))
    , m_deletePreset(new QPushButton(tr("Delete preset"), this))
    , m_scroll(new QScrollArea(this))
    , m_errors(new QLabel(this))
    , m_command(new QLabel(this))
    , m_start(nullptr)
{
    setWindowTitle(tr("New job"));
    for (const JobSchema& s : jobCatalog())
        m_kinds->addItem(s.title);
    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Job:"), this));
    top->addWidget(m_kinds, 1);
    top->addSpacing(12);
    top->addWidget(new QLabel(tr("Preset:"), this));
    top->addWidget(m_presetList, 1);
    top->addWidget(m_savePreset);
    top->addWidget(m_deletePreset);
    m_scroll->setWidgetResizable(true);
    m_errors->setWordWrap(true);
    m_errors->setStyleSheet(QStringLiteral("color: #b00020"));
    m_command->setWordWrap(true);
    m_command->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_command->setStyleSheet(QStringLiteral("color: palette(mid); font-family: monospace"));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
    m_start = buttons->addButton(tr("Start"), QDialogButtonBox::AcceptRole);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(top);
    layout->addWidget(m_scroll, 1);
    layout->addWidget(m_errors);
    layout->addWidget(m_command);
    layout->addWidget(buttons);
    resize(640, 620);

    m_presetList->setEnabled(bool(m_presets));
    m_savePreset->setEnabled(bool(m_presets));
    connect(m_kinds, &QComboBox::currentIndexChanged, this, &LauncherDialog::showKind);
    connect(m_presetList, &QComboBox::activated, this, [this](int index) {
        if (index > 0)
            loadPreset(m_presetList->itemText(index));
    });
    connect(m_savePreset, &QPushButton::clicked, this, [this] {
        bool ok = false;
        const QString name =
            QInputDialog::getText(this, tr("Save preset"), tr("Preset name:"), QLineEdit::Normal,
                                  m_presetList->currentText(), &ok);
        if (ok && !name.trimmed().isEmpty())
            savePreset(name.trimmed());
    });
    connect(m_deletePreset, &QPushButton::clicked, this, [this] {
        if (m_presets && m_presetList->currentIndex() > 0) {
            m_presets->remove(kind(), m_presetList->currentText());
            refreshPresets();
        }
    });
    showKind(0);
}

LauncherDialog::~LauncherDialog() = default;

void LauncherDialog::showKind(int index)
{
    if (index < 0 || index >= jobCatalog().size())
        return;
    m_form = new LauncherForm(jobCatalog()[index]);
    m_scroll->setWidget(m_form); // deletes the previous form
    connect(m_form, &LauncherForm::changed, this, &LauncherDialog::revalidate);
    refreshPresets();
    revalidate();
}

void LauncherDialog::refreshPresets()
{
    m_presetList->clear();
    m_presetList->addItem(tr("(defaults)"));
    if (m_presets)
        m_presetList->addItems(m_presets->names(kind()));
    m_deletePreset->setEnabled(false);
}

void LauncherDialog::revalidate()
{
    const QStringList problems = m_form->errors();
    m_errors->setText(problems.join(QLatin1Char('\n')));
    m_errors->setVisible(!problems.isEmpty());
    m_start->setEnabled(problems.isEmpty());
    m_command->setText(problems.isEmpty() ? QStringLiteral("handprobe ") +
                                                commandArguments(m_form->schema(), m_form->config(),
                                                                 QStringLiteral("PROJECT"))
                                                    .join(QLatin1Char(' '))
                                          : QString());
}

void LauncherDialog::setJob(const QString& k, const QJsonObject& config)
{
    // Entries of one kind differ by their method (train states): pick the config's.
    const QJsonValue method = config.value(QStringLiteral("method"));
    int chosen = -1;
    for (int i = 0; i < jobCatalog().size(); ++i) {
        const JobSchema& s = jobCatalog()[i];
        if (s.kind != k)
            continue;
        const ConfigField* m = s.field(QStringLiteral("method"));
        if (chosen < 0 || (m && m->defaultValue.toString() == method.toString()))
            chosen = i;
    }
    if (chosen < 0)
        return;
    m_kinds->setCurrentIndex(chosen); // rebuilds the form through showKind
    m_form->setConfig(config);
    revalidate();
}

QString LauncherDialog::kind() const
{
    return m_form ? m_form->schema().kind : QString();
}

QJsonObject LauncherDialog::config() const
{
    return m_form ? m_form->config() : QJsonObject();
}

bool LauncherDialog::canStart() const
{
    return m_start->isEnabled();
}

bool LauncherDialog::savePreset(const QString& name)
{
    if (!m_presets)
        return false;
    m_presets->save(kind(), name, config());
    refreshPresets();
    m_presetList->setCurrentIndex(m_presetList->findText(name));
    m_deletePreset->setEnabled(true);
    return true;
}

bool LauncherDialog::loadPreset(const QString& name)
{
    if (!m_presets || !m_presets->names(kind()).contains(name))
        return false;
    m_form->setConfig(m_presets->load(kind(), name));
    m_presetList->setCurrentIndex(m_presetList->findText(name));
    m_deletePreset->setEnabled(true);
    revalidate();
    return true;
}

} // namespace hp::ui
