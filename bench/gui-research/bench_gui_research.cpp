// SPDX-License-Identifier: GPL-3.0-or-later
// Event-loop stalls of the research views under load, and embedding-map times.
//
//   bench_gui_research [--points N] [--dim D] [--seconds S]
//
// A project with a "headless" training job (a thread that appends a loss point and a log line
// every 20 ms through its own connection, as `handprobe train` does) is shown in the training
// view (1 Hz polling + curve redraw), while a t-SNE of N x D points runs as a compute job and a
// second busy thread spins, so both cores are loaded. A 5 ms timer records the gaps of the GUI
// event loop; the report gives the largest gap, the 99th percentile and the plot refresh count.
// Then the heatmap canvas repaints a 1920x1080 frame with a full-resolution map (ms per paint).
#include "core/base/feedback.h"
#include "core/embedding/pca.h"
#include "core/embedding/tsne.h"
#include "db/jobrepository.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/heatmaps/heatmapcanvas.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/plots/lossplot.h"
#include "widgets/views/embeddingview.h"
#include "widgets/views/trainingview.h"

#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QTableView>
#include <QTemporaryDir>
#include <QTimer>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <random>
#include <thread>

using namespace hp;

namespace {

int option(const QStringList& args, const QString& name, int fallback)
{
    const qsizetype i = args.indexOf(name);
    return i >= 0 && i + 1 < args.size() ? args[i + 1].toInt() : fallback;
}

std::vector<float> clusters(int rows, int dim)
{
    std::mt19937 rng(1);
    std::normal_distribution<float> normal;
    std::vector<float> data(std::size_t(rows) * std::size_t(dim));
    for (int r = 0; r < rows; ++r)
        for (int d = 0; d < dim; ++d)
            data[std::size_t(r) * dim + d] = normal(rng) + (d == r % 10 ? 8.0f : 0.0f);
    return data;
}

} // namespace

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    const QStringList args = app.arguments();
    const int points = option(args, QStringLiteral("--points"), 20000);
    const int dim = option(args, QStringLiteral("--dim"), 128);
    const int seconds = option(args, QStringLiteral("--seconds"), 20);

    // Map times on their own first (single process, all cores).
    const std::vector<float> data = clusters(points, dim);
    core::Feedback quiet;
    QElapsedTimer t;
    t.start();
    core::computePca(data, points, dim, 2, quiet);
    std::printf("PCA %d x %d -> 2: %.2f s\n", points, dim, t.elapsed() / 1000.0);

    QTemporaryDir dir;
    const std::string file = (dir.path() + QStringLiteral("/bench.handprobe")).toStdString();
    auto project = std::make_unique<db::Project>(db::Project::create(file));
    db::Connection writerConnection = project->connect();
    db::JobRepository writer(writerConnection);
    const auto job = writer.create("train-states", "bench run", "{}");
    writer.markRunning(job, qint64(QCoreApplication::applicationPid()));

    ui::JobRunner runner;
    ui::LogModel log;
    ui::ProjectSession session(&runner, &log);
    session.setProject(std::move(project));
    ui::TrainingView training(session);
    training.resize(1400, 900);
    training.show();
    ui::EmbeddingView embedding(session);

    std::atomic<bool> stop{false};
    std::thread headless([&] {
        for (int step = 0; !stop; ++step) {
            writer.addMetric(job, "loss", step, std::nullopt, 2.0 / (1 + step * 0.01));
            if (step % 10 == 0)
                writer.appendLog(job, "info", "step " + std::to_string(step));
            writer.updateProgress(job, "epoch 1", std::min(1.0, step / 5000.0), 50.0, "img", 100.0);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    });
    std::thread spinner([&] {
        volatile double x = 0;
        while (!stop)
            x = x + 1e-9;
    });
    training.table()->selectRow(0);

    ui::EmbeddingSet set;
    set.features = data;
    set.rows = points;
    set.dim = dim;
    QElapsedTimer tsneTimer;
    double tsneSeconds = -1;
    QObject::connect(&embedding, &ui::EmbeddingView::layoutReady, [&] {
        if (tsneTimer.isValid())
            tsneSeconds = tsneTimer.elapsed() / 1000.0;
    });
    embedding.setEmbeddings(set); // PCA job first
    QTimer::singleShot(1500, [&] {
        embedding.methodBox()->setCurrentIndex(1);
        tsneTimer.start();
        embedding.computeLayout();
    });

    std::vector<double> gaps;
    QElapsedTimer clock;
    clock.start();
    qint64 last = clock.elapsed();
    QTimer tick;
    tick.setInterval(5);
    QObject::connect(&tick, &QTimer::timeout, [&] {
        const qint64 now = clock.elapsed();
        gaps.push_back(double(now - last));
        last = now;
    });
    tick.start();
    int plotUpdates = 0;
    std::size_t lastPoints = 0;
    QTimer probe;
    probe.setInterval(100);
    QObject::connect(&probe, &QTimer::timeout, [&] {
        const auto& runs = training.plot()->runs();
        const std::size_t n = runs.isEmpty() ? 0 : std::size_t(runs[0].values.size());
        if (n != lastPoints)
            ++plotUpdates;
        lastPoints = n;
    });
    probe.start();
    QTimer::singleShot(seconds * 1000, &app, &QApplication::quit);
    app.exec();
    stop = true;
    headless.join();
    spinner.join();

    std::sort(gaps.begin(), gaps.end());
    const double p99 = gaps.empty() ? 0 : gaps[std::size_t(0.99 * double(gaps.size() - 1))];
    std::printf("event loop over %d s with training polling, t-SNE job and a busy thread: "
                "max gap %.0f ms, p99 %.0f ms (%zu ticks)\n",
                seconds, gaps.empty() ? 0 : gaps.back(), p99, gaps.size());
    std::printf("loss plot updates: %d in %d s (%.2f Hz), %zu points shown\n", plotUpdates, seconds,
                plotUpdates / double(seconds), lastPoints);
    if (tsneSeconds >= 0)
        std::printf("t-SNE %d x %d in the GUI job: %.1f s\n", points, dim, tsneSeconds);
    else
        std::printf("t-SNE %d x %d still running after %d s\n", points, dim, seconds);
    runner.cancelAll();
    runner.waitForDone();

    ui::HeatmapCanvas canvas;
    canvas.resize(1280, 720);
    QImage frame(1920, 1080, QImage::Format_RGB32);
    frame.fill(Qt::gray);
    canvas.setFrame(frame);
    ui::HeatmapImage heat{1920, 1080, std::vector<float>(1920u * 1080u)};
    for (std::size_t i = 0; i < heat.values.size(); ++i)
        heat.values[i] = float(i % 1920) / 1920.0f;
    QElapsedTimer paint;
    paint.start();
    canvas.setHeatmap(0, heat);
    const double renderMs = paint.nsecsElapsed() / 1e6;
    paint.restart();
    for (int i = 0; i < 10; ++i)
        canvas.grab();
    std::printf("heatmap 1920x1080: colour-map render %.1f ms, paint %.1f ms per frame\n", renderMs,
                paint.nsecsElapsed() / 1e6 / 10);
    return 0;
}
