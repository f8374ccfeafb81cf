// SPDX-License-Identifier: GPL-3.0-or-later
// Latency of the heatmap view's in-process computation, and its cost on the GUI thread.
//
//   bench_heatmap_preview CHECKPOINT IMAGE [--kind roi|grasp|affordance] [--threads N]
//                         [--scales 30,50,80] [--grid 80x50] [--coarse 96] [--first-only]
//                         [--cache DIR] [--frame-id ID] [--cancel-chunk N]
//   bench_heatmap_preview --view-screenshot OUT.png PROJECT
//
// The second form opens PROJECT in a HeatmapView of 1280x640 (what the main window gives the
// view at 1280x720), lets it restore and compute its last request, and saves the view.
//
// --first-only cancels each request once its first pass is shown (the coarse-preview latency
// of the full §5.7 grid without waiting minutes for the final map on a CPU). --cache DIR and
// --frame-id ID (e.g. a project's `<name>.data/heatmaps` and "P01_01:120") leave the maps in
// that cache under the heatmap view's key for the warm frame. --cancel-chunk N: patches per
// network call between cancellation checks (the view's 32 by default; 0: whole batches, as
// before), i.e. how long a cancelled request keeps the compute pool from the next one.
// Runs three requests through HeatmapComputer on a JobRunner, as the heatmap view does: cold
// (the checkpoint is loaded in the job), warm (same checkpoint, another frame id: no load) and
// a repeat of the warm one (a cache hit). For each it prints the time from the request to the
// first pass on the GUI thread (the coarse preview), to the final map, and the passes. A 5 ms
// timer records the event-loop gaps over the whole run, and each delivery is pasted into a
// HeatmapCanvas (shrink + colour map on the GUI thread) and timed. Finally the colour mapping
// of a 1920x1080 map, at full size and through the canvas's display-size path.
#include "db/project.h"
#include "ml/acp/heatmappredictor.h"
#include "widgets/common/projectsession.h"
#include "widgets/heatmaps/heatmapcanvas.h"
#include "widgets/heatmaps/heatmapcomputer.h"
#include "widgets/heatmaps/overlayrenderer.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/views/heatmapview.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <vector>

using namespace hp;

namespace {

QString option(const QStringList& args, const QString& name, const QString& fallback)
{
    const qsizetype i = args.indexOf(name);
    return i >= 0 && i + 1 < args.size() ? args[i + 1] : fallback;
}

/// Opens `project` in a HeatmapView, waits for its restored request, saves the view.
int viewScreenshot(const QString& out, const QString& project)
{
    ui::JobRunner runner;
    ui::LogModel log;
    ui::ProjectSession session(&runner, &log);
    session.setProject(std::make_unique<db::Project>(db::Project::open(project.toStdString())));
    ui::HeatmapView view(session);
    Q_EMIT session.projectOpened();
    view.resize(1280, 640);
    view.show();
    QElapsedTimer waited;
    waited.start();
    do
        QTest::qWait(100);
    while (view.property("hpLoading").toBool() && waited.elapsed() < 120000);
    QTest::qWait(200);
    const bool ok = view.grab().save(out);
    std::printf("%s: %s after %.1f s (%s)\n", qPrintable(out), ok ? "written" : "NOT written",
                waited.elapsed() / 1000.0, qPrintable(view.status()));
    return ok ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    const QStringList args = app.arguments();
    if (args.size() == 4 && args[1] == QLatin1String("--view-screenshot"))
        return viewScreenshot(args[2], args[3]);
    if (args.size() < 3) {
        std::fprintf(stderr, "usage: bench_heatmap_preview CHECKPOINT IMAGE [--kind roi|grasp|"
                             "affordance] [--threads N]\n");
        return 2;
    }
    const QImage frame(args[2]);
    if (frame.isNull()) {
        std::fprintf(stderr, "%s: not a readable image\n", qPrintable(args[2]));
        return 1;
    }
    const QString kind = option(args, QStringLiteral("--kind"), QStringLiteral("roi"));
    ml::HeatmapSettings settings;
    settings.kind = kind == QLatin1String("grasp")        ? ml::HeatmapKind::Grasp
                    : kind == QLatin1String("affordance") ? ml::HeatmapKind::Affordance
                                                          : ml::HeatmapKind::Roi;
    if (settings.kind != ml::HeatmapKind::Roi)
        settings.grid = ml::InferenceGrid::gao();
    if (const QString scales = option(args, QStringLiteral("--scales"), {}); !scales.isEmpty())
        settings.grid.scales = ml::parseScales(scales.toStdString());
    if (const QString grid = option(args, QStringLiteral("--grid"), {}); !grid.isEmpty())
        ml::parseGrid(grid.toStdString(), settings.grid.columns, settings.grid.rows);
    settings.grid.validate();
    const bool firstOnly = args.contains(QStringLiteral("--first-only"));
    settings.coarsePatches =
        option(args, QStringLiteral("--coarse"), QString::number(settings.coarsePatches)).toInt();
    QTemporaryDir scratch;
    const QString cache = option(args, QStringLiteral("--cache"), scratch.path());
    const QString frameId = option(args, QStringLiteral("--frame-id"), QStringLiteral("bench:2"));

    ui::JobRunner runner;
    ui::HeatmapComputer computer(runner);
    ml::PredictorOptions options;
    options.threads = option(args, QStringLiteral("--threads"), QStringLiteral("0")).toInt();
    options.cancelChunk = option(args, QStringLiteral("--cancel-chunk"),
                                 QString::number(ui::HeatmapComputer::kCancelChunk))
                              .toInt();
    computer.setPredictorOptions(options);
    ui::HeatmapCanvas canvas;
    canvas.resize(1280, 720);
    canvas.setFrame(frame);
    canvas.show();

    QElapsedTimer clock;
    clock.start();
    qint64 last = clock.elapsed(), maxGap = 0;
    QTimer ticker;
    ticker.setInterval(5);
    QObject::connect(&ticker, &QTimer::timeout, [&] {
        const qint64 now = clock.elapsed();
        maxGap = std::max(maxGap, now - last);
        last = now;
    });
    ticker.start();

    double maxPasteMs = 0;
    const auto run = [&](const char* label, const QString& frameId) {
        QElapsedTimer t;
        t.start();
        double first = -1;
        int deliveries = 0, passes = 0;
        bool cached = false;
        QEventLoop loop;
        const auto onUpdate = QObject::connect(
            &computer, &ui::HeatmapComputer::updated, [&](int, const ui::HeatmapDelivery& d) {
                if (first < 0)
                    first = t.elapsed() / 1000.0;
                ++deliveries;
                passes = d.passes;
                cached = d.fromCache;
                QElapsedTimer paste;
                paste.start();
                canvas.setHeatmap(0, d.channels.front());
                maxPasteMs = std::max(maxPasteMs, paste.nsecsElapsed() / 1e6);
                if (firstOnly)
                    loop.quit();
            });
        const auto onFinish = QObject::connect(
            &computer, &ui::HeatmapComputer::finished, [&](int, const ui::JobOutcome& outcome) {
                if (outcome.status != ui::JobOutcome::Status::Succeeded)
                    std::fprintf(stderr, "%s: %s\n", label, qPrintable(outcome.message));
                loop.quit();
            });
        computer.start(0, {args[1], frame, frameId, settings, cache, {}});
        loop.exec();
        double drain = -1;
        if (firstOnly) { // the event loop keeps running (and timed) until the job stops
            const int job = computer.job(0);
            QElapsedTimer canceled;
            canceled.start();
            QEventLoop stopped;
            const auto onStop = QObject::connect(&runner, &ui::JobRunner::jobFinished, [&](int id) {
                if (id == job)
                    stopped.quit();
            });
            computer.cancel(0);
            stopped.exec();
            drain = canceled.elapsed() / 1000.0;
            QObject::disconnect(onStop);
        }
        QObject::disconnect(onUpdate);
        QObject::disconnect(onFinish);
        std::printf("%-6s first pass %.2f s, final %.2f s, %d deliveries of %d passes%s", label,
                    first, t.elapsed() / 1000.0, deliveries, passes, cached ? " (cache hit)" : "");
        if (drain >= 0) // how long the cancelled job kept the compute pool
            std::printf(", stopped %.2f s after the cancel", drain);
        std::printf("\n");
    };
    std::printf("%s on %s (%dx%d), %s, %lld patches, coarse pass <= %d\n", qPrintable(args[1]),
                qPrintable(args[2]), frame.width(), frame.height(), qPrintable(kind),
                static_cast<long long>(settings.grid.patchCount(frame.width(), frame.height())),
                settings.coarsePatches);
    run("cold", QStringLiteral("bench:1"));
    run("warm", frameId);
    if (!firstOnly)
        run("cached", frameId);
    std::printf("GUI thread: largest event-loop gap %lld ms, largest paste of a pass %.1f ms\n",
                static_cast<long long>(maxGap), maxPasteMs);

    // Colour mapping a 1080p map: full size, and as the canvas does it (shrunk first).
    ui::HeatmapImage big{1920, 1080, std::vector<float>(1920 * 1080)};
    for (int y = 0; y < 1080; ++y)
        for (int x = 0; x < 1920; ++x)
            big.values[std::size_t(y) * 1920 + x] = float((x * y) % 997) / 997.0f;
    const auto best = [](const auto& work) {
        double ms = 1e9;
        for (int i = 0; i < 5; ++i) {
            QElapsedTimer t;
            t.start();
            work();
            ms = std::min(ms, t.nsecsElapsed() / 1e6);
        }
        return ms;
    };
    const ui::OverlayStyle style;
    const double full = best([&] { (void)ui::renderHeatmap(big, style); });
    const double shrunk =
        best([&] { (void)ui::renderHeatmap(ui::shrinkHeatmap(big, 1024), style); });
    const double paste = best([&] { canvas.setHeatmap(0, big); });
    const double restyle = best([&] { canvas.setOverlayStyle(style); });
    std::printf("1920x1080 map: colour map %.1f ms at full size, %.1f ms shrunk to 1024 + "
                "mapped; on the canvas a new map %.1f ms, a style change %.1f ms (best of 5)\n",
                full, shrunk, paste, restyle);
    return 0;
}
