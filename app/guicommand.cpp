// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe gui`: the desktop application, and offscreen screenshots of its views.
#include "app/cli/command.h"
#include "app/mainwindow.h"
#include "app/settings.h"
#include "app/version.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QTemporaryDir>
#include <QTimer>

#include <cstdlib>
#include <memory>
#include <ostream>

namespace hp::app {
namespace {

bool hasDisplay()
{
    return std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY") ||
           std::getenv("QT_QPA_PLATFORM");
}

QSize parseSize(const std::string& text)
{
    const QStringList parts = QString::fromStdString(text).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    const int w = parts.value(0).toInt(&okW);
    const int h = parts.value(1).toInt(&okH);
    if (parts.size() != 2 || !okW || !okH || w < 320 || h < 240 || w > 8192 || h > 8192)
        throw UsageError("--size: expected WIDTHxHEIGHT between 320x240 and 8192x8192, got '" +
                         text + "'");
    return {w, h};
}

int runGui(const Args& args, CommandContext& ctx)
{
    const bool screenshot = args.has("screenshot");
    if (screenshot && !hasDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    const QSize size = parseSize(args.value("size"));

    static int argc = 1;
    static char name[] = "handprobe";
    static char* argv[] = {name, nullptr};
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("HandProbe"));
    QApplication::setApplicationVersion(QLatin1String(kVersion));
    QApplication::setDesktopFileName(QLatin1String(kAppId));
    if (QFile style(QStringLiteral(":/styles/handprobe.qss")); style.open(QIODevice::ReadOnly))
        app.setStyleSheet(QString::fromUtf8(style.readAll()));

    // A screenshot shows the default layout and leaves the user's settings (saved layout,
    // recent projects) alone.
    QTemporaryDir scratch;
    const auto settings =
        screenshot ? std::make_unique<Settings>(scratch.filePath(QStringLiteral("settings.ini")))
                   : std::make_unique<Settings>();
    MainWindow window(*settings);
    if (args.has("project")) {
        QString error;
        if (!window.openProject(QString::fromStdString(args.value("project")), &error,
                                /*quiet=*/screenshot)) {
            ctx.err << "handprobe gui: error: " << error.toStdString() << "\n";
            return 1;
        }
    }
    if (args.has("view") && !window.showView(QString::fromStdString(args.value("view"))))
        throw UsageError("--view: no view '" + args.value("view") + "'; views are: " +
                         window.viewNames().join(QStringLiteral(", ")).toStdString());

    if (!screenshot) {
        window.show();
        return app.exec();
    }
    window.resize(size);
    window.show();
    // Let layouts, deferred loads and first paints settle before grabbing; views that load in
    // the background mark themselves with the `hpLoading` property until done (at most 15 s).
    const auto loading = [&window] {
        for (const QWidget* w : window.findChildren<QWidget*>())
            if (w->isVisible() && w->property("hpLoading").toBool())
                return true;
        return false;
    };
    QElapsedTimer settling;
    settling.start();
    // A local loop, not app.exec()/quit(): Qt 6's QCoreApplication::quit() closes every
    // window, which hid the views (so their loading marks were ignored) and, through the main
    // window's closeEvent, cancelled their jobs.
    for (int i = 0; i < 5 || (loading() && settling.elapsed() < 15000); ++i) {
        QEventLoop settle;
        QTimer::singleShot(50, &settle, &QEventLoop::quit);
        settle.exec();
    }
    // A view may have grown the window while it loaded (a wide page briefly counted in the
    // stack's minimum); the screenshot is taken at the size asked for.
    window.resize(size);
    QApplication::processEvents();
    const QString out = QString::fromStdString(args.value("screenshot"));
    const QImage image = window.grab().toImage();
    if (image.isNull() || !image.save(out)) {
        ctx.err << "handprobe gui: error: " << out.toStdString() << ": cannot write screenshot\n";
        return 1;
    }
    if (!ctx.quiet)
        ctx.err << "wrote " << out.toStdString() << " (" << image.width() << "x" << image.height()
                << ", view " << window.currentViewName().toStdString() << ")\n";
    return 0;
}

const CommandRegistration gui{{
    "gui",
    "Open the desktop application (the default without a command).",
    [] {
        return CommandLine("gui", "Open the HandProbe desktop application, optionally on a "
                                  "project and view; with --screenshot, render the window "
                                  "offscreen to a PNG and exit (for docs and tests).")
            .option("project", "FILE", "Project to open.")
            .option("view", "NAME",
                    "View to show (overview, browser, tracks, states, roi, "
                    "training, heatmap, neighbours, embedding, eval).")
            .option("screenshot", "OUT.png", "Render the main window to OUT.png and exit.")
            .option("size", "WxH", "Window size for --screenshot.", "1400x900");
    },
    runGui,
}};

} // namespace
} // namespace hp::app
