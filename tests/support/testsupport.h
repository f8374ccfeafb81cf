// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the Qt Test executables.
#pragma once

#include <QByteArray>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>
#include <QtTest>

#include <filesystem>
#include <string>

namespace hp::test {

/// ../shared/data (or $HP_SHARED_DATA): the real benchmark annotations.
inline std::filesystem::path sharedDataDir()
{
    const QByteArray env = qgetenv("HP_SHARED_DATA");
    return env.isEmpty() ? std::filesystem::path(HP_SHARED_DATA_DIR)
                         : std::filesystem::path(env.toStdString());
}

/// Skips the current test cleanly when shared data `relative` is absent.
#define HP_REQUIRE_SHARED_DATA(relative)                                                           \
    do {                                                                                           \
        if (!std::filesystem::exists(::hp::test::sharedDataDir() / (relative)))                    \
            QSKIP(qPrintable(QStringLiteral("shared data not found: %1")                           \
                                 .arg(QString::fromStdString(                                      \
                                     (::hp::test::sharedDataDir() / (relative)).string()))));      \
    } while (0)

struct ProcessResult {
    int exitCode = -1;
    QString out;
    QString err;
};

/// Runs the built `handprobe` executable with `args` (headless) and waits up to `timeoutMs`.
inline ProcessResult runHandprobe(const QStringList& args, int timeoutMs = 120000,
                                  const QString& workingDir = {})
{
    QProcess process;
    process.setProgram(QStringLiteral(HP_EXECUTABLE));
    process.setArguments(args);
    if (!workingDir.isEmpty())
        process.setWorkingDirectory(workingDir);
    process.start();
    ProcessResult result;
    if (!process.waitForFinished(timeoutMs)) {
        process.kill();
        process.waitForFinished();
        result.err = QStringLiteral("timed out");
        return result;
    }
    result.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    result.out = QString::fromUtf8(process.readAllStandardOutput());
    result.err = QString::fromUtf8(process.readAllStandardError());
    return result;
}

inline std::filesystem::path path(const QTemporaryDir& dir, const char* name)
{
    return std::filesystem::path(dir.path().toStdString()) / name;
}

} // namespace hp::test
