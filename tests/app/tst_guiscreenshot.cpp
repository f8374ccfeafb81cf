// SPDX-License-Identifier: GPL-3.0-or-later
#include "testsupport.h"

#include <QImage>
#include <QSet>

using hp::test::runHandprobe;

namespace {

/// A screenshot is "non-blank" when it has many distinct colours, not a flat fill.
int distinctColours(const QImage& image)
{
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 3)
        for (int x = 0; x < image.width(); x += 3)
            colours.insert(image.pixel(x, y));
    return int(colours.size());
}

} // namespace

class TestGuiScreenshot : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void overviewOfAProject()
    {
        QTemporaryDir dir;
        const QString project = dir.filePath(QStringLiteral("p.handprobe"));
        QCOMPARE(runHandprobe({"project", "create", project}).exitCode, 0);
        const QString png = dir.filePath(QStringLiteral("shot.png"));
        const auto r = runHandprobe({"gui", "--project", project, "--view", "overview",
                                     "--screenshot", png, "--size", "1200x800"});
        QCOMPARE(r.exitCode, 0);
        const QImage image(png);
        QCOMPARE(image.size(), QSize(1200, 800));
        QVERIFY2(distinctColours(image) > 20, "screenshot looks blank");
    }

    void unknownViewIsAUsageError()
    {
        QTemporaryDir dir;
        const auto r = runHandprobe(
            {"gui", "--view", "nonsense", "--screenshot", dir.filePath(QStringLiteral("x.png"))});
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.err.contains(QStringLiteral("overview")));
    }

    void brokenProjectFailsCleanly()
    {
        QTemporaryDir dir;
        const auto r =
            runHandprobe({"gui", "--project", dir.filePath(QStringLiteral("none.handprobe")),
                          "--screenshot", dir.filePath(QStringLiteral("x.png"))});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.contains(QStringLiteral("no such project file")));
    }
};

QTEST_GUILESS_MAIN(TestGuiScreenshot)
#include "tst_guiscreenshot.moc"
