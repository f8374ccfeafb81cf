// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QJsonObject>
#include <QString>
#include <QStringList>
#include <QVariant>
#include <QVector>

#include <optional>

namespace hp::ui {

/// One typed setting of an engine job: what the launcher form shows (editor, default, range,
/// tooltip) and how it is passed to the headless command (`--key value`, or `--key` alone for
/// a true Boolean).
struct ConfigField {
    enum class Type { Integer, Real, Boolean, Choice, File, Folder, Text };
    QString key; ///< the command's option name, also the JSON key of jobs.config / presets
    QString label;
    Type type = Type::Text;
    QVariant defaultValue; ///< invalid: no default (optional fields are then left out)
    double minimum = 0;    ///< Integer and Real
    double maximum = 0;
    QStringList choices; ///< Choice
    QString tooltip;     ///< from the command's option help
    bool required = false;
};

/// An engine job the launcher can start: its kind (jobs.kind), the `handprobe` command words
/// and its settings. `projectOption` names the option that receives the open project file
/// (empty: none).
struct JobSchema {
    QString kind;
    QString title;
    QStringList command;
    QString projectOption = QStringLiteral("project");
    QVector<ConfigField> fields;

    const ConfigField* field(const QString& key) const;
};

/// Every job of the launcher: mine; train states with each method (tsc, tsc+ohc, simclr, tcn,
/// simclr+tcn); train acp; train grasp; embed; infer roi / grasp / affordance; eval roi /
/// gao / states. Settings, defaults and ranges mirror the commands' --help.
const QVector<JobSchema>& jobCatalog();
/// The catalog entry of `kind`, or nullptr.
const JobSchema* findJobSchema(const QString& kind);

/// The defaults of every field that has one.
QJsonObject defaultConfig(const JobSchema& schema);
/// One line per problem, "epochs: 0 is below the minimum 1": required fields missing, wrong
/// JSON types, values outside ranges or choices, unknown keys. Empty when valid.
QStringList validateConfig(const JobSchema& schema, const QJsonObject& config);
/// The `handprobe` arguments that run `config` on `projectFile`: the command words, the
/// project option, then every set field in schema order. Call on a valid config.
QStringList commandArguments(const JobSchema& schema, const QJsonObject& config,
                             const QString& projectFile);

/// A stopped job's config (jobs.config) set up to continue its run. A Boolean `resume` field
/// (train states: the newest checkpoint of the output) is switched on; a File one (ACP,
/// GUN-71) names the run's `OUT.resume.pth` when it exists, else `OUT` (the finished file).
/// Nothing, with `*problem` saying why, when the schema has no `resume` field, the config
/// names no output, or neither file exists.
std::optional<QJsonObject> resumeConfig(const JobSchema& schema, QJsonObject config,
                                        QString* problem);

} // namespace hp::ui
