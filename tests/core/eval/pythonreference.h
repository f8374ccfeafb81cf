// SPDX-License-Identifier: GPL-3.0-or-later
// Runs a Python reference script of bench/eval with Debian's /usr/bin/python3.
#pragma once

#include <QFileInfo>
#include <QProcess>
#include <QStringList>

#include <nlohmann/json.hpp>

#include <optional>

namespace hp::test {

/// Runs `/usr/bin/python3 HP_SOURCE_DIR/bench/eval/<script> args...` and parses its stdout as
/// JSON. nullopt with `skip` set when Python or one of its modules (Pillow, NumPy, torch,
/// scikit-learn) is missing; a failure of the script itself is returned in `error`.
inline std::optional<nlohmann::json>
runPythonReference(const QString& script, const QStringList& args, QString& skip, QString& error)
{
    const QString python = QStringLiteral("/usr/bin/python3");
    if (!QFileInfo::exists(python)) {
        skip = python + QStringLiteral(" not found");
        return std::nullopt;
    }
    QProcess p;
    p.start(python, QStringList{QStringLiteral(HP_SOURCE_DIR "/bench/eval/") + script} + args);
    if (!p.waitForFinished(300000)) {
        error = script + QStringLiteral(" timed out");
        return std::nullopt;
    }
    const QByteArray err = p.readAllStandardError();
    if (p.exitCode() != 0) {
        if (err.contains("ModuleNotFoundError") || err.contains("No module named"))
            skip = QString::fromUtf8(err.trimmed().split('\n').last());
        else
            error = QString::fromUtf8(err);
        return std::nullopt;
    }
    return nlohmann::json::parse(p.readAllStandardOutput().toStdString());
}

} // namespace hp::test
