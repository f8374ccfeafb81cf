// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/launcher/headlessjob.h"

#include "widgets/launcher/jobschema.h"

#include <QFileInfo>
#include <QProcess>

#include <cerrno>
#include <csignal>
#include <sys/types.h>

namespace hp::ui {

qint64 startHeadlessJob(const QString& program, const JobSchema& schema, const QJsonObject& config,
                        const QString& projectFile, QString* error)
{
    const QStringList problems = validateConfig(schema, config);
    if (!problems.isEmpty()) {
        if (error)
            *error = problems.first();
        return 0;
    }
    QProcess process;
    process.setProgram(program);
    process.setArguments(commandArguments(schema, config, projectFile));
    process.setWorkingDirectory(QFileInfo(projectFile).absolutePath());
    process.setStandardInputFile(QProcess::nullDevice());
    qint64 pid = 0;
    if (!process.startDetached(&pid)) {
        if (error)
            *error = QStringLiteral("%1: cannot start").arg(program);
        return 0;
    }
    return pid;
}

bool processAlive(qint64 pid)
{
    return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM);
}

bool interruptProcess(qint64 pid)
{
    return pid > 0 && ::kill(pid_t(pid), SIGINT) == 0;
}

} // namespace hp::ui
