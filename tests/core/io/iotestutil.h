// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the tests of engine/core/io.
#pragma once

#include "core/base/files.h"

#include "testsupport.h"

#include <filesystem>
#include <span>
#include <string>

namespace hp::test {

/// tests/data/io/<name>: the committed synthetic fixtures (see make_fixtures.py there).
inline std::filesystem::path ioFixture(const char* name)
{
    return std::filesystem::path(HP_TEST_DATA_DIR) / "io" / name;
}

inline std::string readFixture(const char* name)
{
    return core::readFile(ioFixture(name));
}

inline std::span<const std::byte> bytesOf(const std::string& data)
{
    return std::as_bytes(std::span(data));
}

/// /usr/bin/python3 (Debian's, with numpy and protobuf), or empty when absent.
inline QString debianPython()
{
    return QFileInfo::exists(QStringLiteral("/usr/bin/python3"))
               ? QStringLiteral("/usr/bin/python3")
               : QString();
}

/// Runs /usr/bin/python3 with `args`; skips the calling test when Python or one of `modules` is
/// missing. Returns stdout; fails the test on a non-zero exit.
#define HP_RUN_PYTHON(result, modules, ...)                                                        \
    QString result;                                                                                \
    do {                                                                                           \
        if (::hp::test::debianPython().isEmpty())                                                  \
            QSKIP("/usr/bin/python3 not found");                                                   \
        QProcess probe;                                                                            \
        probe.start(::hp::test::debianPython(),                                                    \
                    {QStringLiteral("-c"), QStringLiteral("import %1").arg(modules)});             \
        probe.waitForFinished(60000);                                                              \
        if (probe.exitCode() != 0)                                                                 \
            QSKIP(qPrintable(QStringLiteral("python modules missing: %1").arg(modules)));          \
        QProcess run;                                                                              \
        run.start(::hp::test::debianPython(), QStringList{__VA_ARGS__});                           \
        QVERIFY(run.waitForFinished(120000));                                                      \
        const QString err = QString::fromUtf8(run.readAllStandardError());                         \
        QVERIFY2(run.exitCode() == 0, qPrintable(err));                                            \
        result = QString::fromUtf8(run.readAllStandardOutput());                                   \
    } while (0)

} // namespace hp::test
