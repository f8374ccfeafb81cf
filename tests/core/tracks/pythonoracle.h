// SPDX-License-Identifier: GPL-3.0-or-later
// Runs /usr/bin/python3 (the Debian interpreter with numpy/scipy/torch) as a reference
// oracle; tests QSKIP when it or a module is missing.
#pragma once

#include <QFileInfo>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace hp::test {

inline const QString kSystemPython = QStringLiteral("/usr/bin/python3");

/// True when /usr/bin/python3 exists and imports every module of `modules` ("scipy torch").
inline bool pythonHas(const QString& modules)
{
    if (!QFileInfo::exists(kSystemPython))
        return false;
    QProcess p;
    p.start(kSystemPython,
            {QStringLiteral("-c"), QStringLiteral("import ") + modules.split(' ').join(',')});
    return p.waitForFinished(60000) && p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
}

#define HP_REQUIRE_PYTHON(modules)                                                                 \
    do {                                                                                           \
        if (!::hp::test::pythonHas(QStringLiteral(modules)))                                       \
            QSKIP("/usr/bin/python3 with " modules " is not available");                           \
    } while (0)

/// Runs `/usr/bin/python3 args...` with `input` on stdin. True on exit code 0, with its stdout
/// in `out`; otherwise false with stderr (or the timeout) in `error`.
inline bool runPython(const QStringList& args, const QByteArray& input, QByteArray& out,
                      QString& error, int timeoutMs = 120000)
{
    QProcess p;
    p.start(kSystemPython, args);
    p.write(input);
    p.closeWriteChannel();
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        error = QStringLiteral("python timed out");
        return false;
    }
    out = p.readAllStandardOutput();
    error = QString::fromUtf8(p.readAllStandardError());
    return p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0;
}

} // namespace hp::test
