// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QJsonObject>
#include <QString>

namespace hp::ui {

struct JobSchema;

/// Starts `handprobe <command> --project FILE ...` for `config` as a detached process, so it
/// survives the GUI; the command records itself in the project's jobs table (progress, log,
/// metrics), where the training view finds it and re-attaches after a restart. `program` is
/// the handprobe executable (the running one in the application). Returns the process id, or
/// 0 with `error` set ("handprobe: reason") when it could not start or the config is invalid.
qint64 startHeadlessJob(const QString& program, const JobSchema& schema, const QJsonObject& config,
                        const QString& projectFile, QString* error);

/// Whether process `pid` exists on this machine (a "running" job whose process is gone was
/// killed or crashed: the view shows it as lost).
bool processAlive(qint64 pid);

/// Asks the headless job process `pid` to stop the way Ctrl+C does (SIGINT: the command
/// writes a checkpoint, marks the job cancelled and exits 130). False when there is no such
/// process.
bool interruptProcess(qint64 pid);

} // namespace hp::ui
