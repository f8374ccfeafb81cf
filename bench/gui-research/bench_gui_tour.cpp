// SPDX-License-Identifier: GPL-3.0-or-later
// The research GUI end to end, driven like a user (issue #10), repeatable:
//
//   xvfb-run -a bench_gui_tour --project P --out DIR [--handprobe EXE] [--states-batches N]
//                              [--acp-iters N] [--states CKPT] [--frame IMAGE]
//                              [--phases training,heatmap,embed,views] [--embed-runs N]
//
// Opens the real MainWindow (1280x720) on a copy of a demo project and: starts a TSC+OHC run
// from the training view's launcher (form fields set, Start pressed), watches its curves,
// presses Cancel, then Resume and lets it finish; starts an ACP run (a few iterations);
// switches to the heatmap view (Ctrl+7: the restored request) and computes a frame cold (the
// checkpoint load included) and warm (loaded), taking the coarse preview; embeds the project's
// crops from the neighbour panel with the new TSC+OHC checkpoint and shows a crop's
// neighbours; the embedding map of that file; the evaluation tables. Each step writes
// DIR/NN-step.png; DIR/tour.json has the measurements: event-loop gaps (a 5 ms timer) while
// each training job runs (max, p99, count over 100 ms), the loss plot's repaints and data
// updates per second, coarse-preview latencies, the embed time, and the load average.
// --phases runs a subset (the embed phase needs --states CKPT without the training phase);
// --embed-runs N repeats the embed phase (phases embed-1 .. embed-N) to catch rare stalls.
#include "app/mainwindow.h"
#include "app/settings.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/launcher/launcherdialog.h"
#include "widgets/plots/lossplot.h"
#include "widgets/views/embeddingview.h"
#include "widgets/views/heatmapview.h"
#include "widgets/views/neighboursview.h"
#include "widgets/views/trainingview.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMap>
#include <QPushButton>
#include <QTableView>
#include <QTemporaryDir>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>

using namespace hp;

namespace {

QString option(const QStringList& args, const QString& name, const QString& fallback = {})
{
    const qsizetype i = args.indexOf(name);
    return i >= 0 && i + 1 < args.size() ? args[i + 1] : fallback;
}

QString loadAverage()
{
    QFile f(QStringLiteral("/proc/loadavg"));
    return f.open(QIODevice::ReadOnly) ? QString::fromLatin1(f.readAll()).section(' ', 0, 2)
                                       : QString();
}

/// Spins the event loop until `done` or `timeoutMs`; false on timeout.
bool waitUntil(const std::function<bool()>& done, int timeoutMs)
{
    QElapsedTimer t;
    t.start();
    while (!done()) {
        if (t.elapsed() > timeoutMs)
            return false;
        QEventLoop loop;
        QTimer::singleShot(20, &loop, &QEventLoop::quit);
        loop.exec();
    }
    return true;
}

void settle(int ms)
{
    waitUntil([] { return false; }, ms);
}

/// Event-loop gaps of a 5 ms timer, recorded while a phase is named; gaps over kLongGapMs
/// are also listed with when they ended (ms since the phase first started), next to marks (job
/// started / finished) that say how long the event loop had been away when they ran.
class StallProbe {
public:
    static constexpr qint64 kLongGapMs = 50;

    StallProbe()
    {
        m_clock.start();
        m_tick.setInterval(5);
        QObject::connect(&m_tick, &QTimer::timeout, [this] {
            const qint64 now = m_clock.elapsed();
            if (!m_phase.isEmpty() && m_last >= 0) {
                m_gaps[m_phase].push_back(double(now - m_last));
                if (now - m_last > kLongGapMs)
                    m_events[m_phase].append(QJsonObject{{"gap_ms", now - m_last},
                                                         {"at_ms", now - m_phaseStart[m_phase]}});
            }
            m_last = now;
        });
        m_tick.start();
    }
    /// Starts recording under `phase`; an empty name pauses (screenshots, set-up).
    void setPhase(const QString& phase)
    {
        m_phase = phase;
        m_last = -1;
        if (!phase.isEmpty() && !m_phaseStart.contains(phase)) // resumed after a screenshot
            m_phaseStart.insert(phase, m_clock.elapsed());
    }
    /// Notes `label` now, with the time since the last tick (what ran before it in this
    /// event-loop pass).
    void mark(const QString& label)
    {
        if (m_phase.isEmpty())
            return;
        const qint64 now = m_clock.elapsed();
        m_events[m_phase].append(QJsonObject{{"mark", label},
                                             {"at_ms", now - m_phaseStart[m_phase]},
                                             {"since_tick_ms", m_last >= 0 ? now - m_last : -1}});
    }
    QJsonObject report() const
    {
        QJsonObject out;
        for (auto it = m_gaps.begin(); it != m_gaps.end(); ++it) {
            std::vector<double> g = it.value();
            std::sort(g.begin(), g.end());
            if (g.empty())
                continue;
            const double p99 = g[std::size_t(0.99 * double(g.size() - 1))];
            const auto over = std::count_if(g.begin(), g.end(), [](double v) { return v > 100; });
            double total = 0;
            for (double v : g)
                total += v;
            out.insert(it.key(), QJsonObject{{"max_ms", g.back()},
                                             {"p99_ms", p99},
                                             {"over_100ms", qint64(over)},
                                             {"ticks", qint64(g.size())},
                                             {"seconds", total / 1000.0},
                                             {"events", m_events.value(it.key())}});
        }
        return out;
    }

private:
    QElapsedTimer m_clock;
    QTimer m_tick;
    QString m_phase;
    qint64 m_last = -1;
    QMap<QString, qint64> m_phaseStart; ///< first start of each phase
    QMap<QString, std::vector<double>> m_gaps;
    QMap<QString, QJsonArray> m_events;
};

class Tour {
public:
    Tour(app::MainWindow& window, QString out, QString handprobe)
        : m_window(window)
        , m_out(std::move(out))
        , m_handprobe(std::move(handprobe))
    {
        m_training = window.findChild<ui::TrainingView*>(QStringLiteral("trainingView"));
        m_heatmap = window.findChild<ui::HeatmapView*>(QStringLiteral("heatmapView"));
        m_neighbours = window.findChild<ui::NeighboursView*>(QStringLiteral("neighboursView"));
        m_embedding = window.findChild<ui::EmbeddingView*>(QStringLiteral("embeddingView"));
        m_training->setExecutable(m_handprobe);
        // Connected after the views: a mark runs once their slots for the same signal have.
        ui::JobRunner* jobs = window.session().jobs();
        QObject::connect(jobs, &ui::JobRunner::jobStarted, jobs, [this](int id) {
            m_probe.mark(QStringLiteral("job %1 started").arg(id));
        });
        QObject::connect(jobs, &ui::JobRunner::jobFinished, jobs, [this](int id) {
            m_probe.mark(QStringLiteral("job %1 finished").arg(id));
        });
        // Repaints of the loss plot, and changes of its data, per second while a job runs.
        m_plotPaints.installOn(m_training->plot());
    }

    int run(const QJsonObject& settings);

private:
    /// Counts paint events of a widget.
    struct PaintCounter : QObject {
        int paints = 0;
        void installOn(QWidget* w)
        {
            w->installEventFilter(this);
            for (QWidget* child : w->findChildren<QWidget*>()) // QCustomPlot paints itself
                child->installEventFilter(this);
        }
        bool eventFilter(QObject*, QEvent* e) override
        {
            paints += e->type() == QEvent::Paint;
            return false;
        }
    };

    void shot(const QString& name)
    {
        const QString saved = m_phase;
        m_probe.setPhase({});
        settle(300);
        const QString file = QDir(m_out).filePath(name + QStringLiteral(".png"));
        QWidget* modal = QApplication::activeModalWidget();
        const QImage image = (modal ? modal->grab() : m_window.grab()).toImage();
        image.save(file);
        m_shots.append(file);
        std::printf("  screenshot %s\n", qPrintable(file));
        std::fflush(stdout);
        m_probe.setPhase(saved);
    }
    void phase(const QString& name)
    {
        m_phase = name;
        m_probe.setPhase(name);
    }
    bool showView(const QString& name)
    {
        for (QAction* a : m_window.findChildren<QAction*>())
            if (a->data().toString() == name) {
                a->trigger(); // what Ctrl+N does
                return m_window.currentViewName() == name;
            }
        return false;
    }
    QPushButton* button(QWidget* parent, const QString& prefix) const
    {
        for (QPushButton* b : parent->findChildren<QPushButton*>())
            if (b->text().startsWith(prefix))
                return b;
        return nullptr;
    }
    /// The newest job's status ("" without jobs), read like the training view does.
    QString newestStatus(qint64* id = nullptr) const
    {
        db::Statement s = m_window.session().project()->connection().prepare(
            "SELECT id, status FROM jobs ORDER BY id DESC LIMIT 1");
        if (!s.step())
            return {};
        if (id)
            *id = s.columnInt(0);
        return QString::fromStdString(s.columnText(1));
    }
    /// Loss points the job has written.
    qint64 metricPoints(qint64 job) const
    {
        db::Statement s = m_window.session().project()->connection().prepare(
            "SELECT COUNT(*) FROM job_metrics WHERE job_id = ? AND series = 'loss'");
        s.bind(1, std::int64_t(job));
        return s.step() ? s.columnInt(0) : 0;
    }
    /// Presses `press` (which opens the launcher modally), fills it with `config` of `kind`
    /// (kind empty: as it opened, a Resume), takes a screenshot and presses Start.
    bool launch(QPushButton* press, const QString& kind, const QJsonObject& config,
                const QString& shotName)
    {
        if (!press || !waitUntil([press] { return press->isEnabled(); }, 10000))
            return false;
        bool started = false;
        QTimer::singleShot(500, [&] {
            auto* dialog = qobject_cast<ui::LauncherDialog*>(QApplication::activeModalWidget());
            if (!dialog)
                return;
            if (!kind.isEmpty())
                dialog->setJob(kind, config);
            settle(200);
            shot(shotName);
            QPushButton* start = button(dialog, QStringLiteral("Start"));
            if (start && dialog->canStart()) {
                started = true;
                start->click();
            } else {
                dialog->reject();
            }
        });
        press->click();
        return started;
    }
    /// Runs until the newest job is no longer running; records the plot rate under `name`.
    QJsonObject watch(const QString& name, int timeoutMs, qint64 cancelAfterPoints = 0);
    /// The tour's parts (see the file comment); training() is false when a job did not start.
    bool training(const QJsonObject& settings, const QString& states, QJsonObject& report);
    void heatmaps(const QJsonObject& settings, QJsonObject& report);
    void embedAndQuery(const QString& checkpoint, int runs, QJsonObject& report);
    void otherViews();

    app::MainWindow& m_window;
    QString m_out;
    QString m_handprobe;
    ui::TrainingView* m_training;
    ui::HeatmapView* m_heatmap;
    ui::NeighboursView* m_neighbours;
    ui::EmbeddingView* m_embedding;
    StallProbe m_probe;
    PaintCounter m_plotPaints;
    QString m_phase;
    QStringList m_shots;
};

QJsonObject Tour::watch(const QString& name, int timeoutMs, qint64 cancelAfterPoints)
{
    qint64 job = 0;
    waitUntil([&] { return newestStatus(&job) == QLatin1String("running"); }, 60000);
    m_training->table()->selectRow(0);
    phase(name);
    QElapsedTimer t;
    t.start();
    const int paints0 = m_plotPaints.paints;
    int dataUpdates = 0;
    qsizetype lastPoints = -1;
    bool canceled = false;
    bool curvesShot = false;
    waitUntil(
        [&] {
            const auto& runs = m_training->plot()->runs();
            qsizetype n = 0;
            for (const auto& r : runs)
                n += r.values.size();
            dataUpdates += n != lastPoints && lastPoints >= 0;
            lastPoints = n;
            const qint64 points = metricPoints(job);
            if (!curvesShot && points >= 1) {
                curvesShot = true;
                shot(name + QStringLiteral("-curves"));
            }
            if (cancelAfterPoints && !canceled && points >= cancelAfterPoints) {
                canceled = true;
                m_training->table()->selectRow(0);
                if (QPushButton* cancel = button(m_training, QStringLiteral("Cancel")))
                    cancel->click();
            }
            return newestStatus() != QLatin1String("running");
        },
        timeoutMs);
    const double seconds = t.elapsed() / 1000.0;
    phase({});
    settle(1500); // the view's next poll shows the final state
    QJsonObject r{
        {"job", job},
        {"status", newestStatus()},
        {"seconds", seconds},
        {"metric_points", metricPoints(job)},
        {"plot_repaints_per_s", (m_plotPaints.paints - paints0) / std::max(seconds, 1e-3)},
        {"plot_data_updates_per_s", dataUpdates / std::max(seconds, 1e-3)},
        {"load_after", loadAverage()}};
    std::printf("%s: %s\n", qPrintable(name),
                QJsonDocument(r).toJson(QJsonDocument::Compact).constData());
    std::fflush(stdout);
    return r;
}

int Tour::run(const QJsonObject& settings)
{
    QJsonObject report{{"load_before", loadAverage()}};
    const QString states = QDir(m_out).filePath(QStringLiteral("tsc-ohc.pt"));
    const QStringList phases = settings.value("phases").toString().split(QLatin1Char(','));
    if (phases.contains(QLatin1String("training")) && !training(settings, states, report))
        return 1;
    if (phases.contains(QLatin1String("heatmap")))
        heatmaps(settings, report);
    if (phases.contains(QLatin1String("embed")))
        embedAndQuery(settings.value("states").toString().isEmpty()
                          ? states
                          : settings.value("states").toString(),
                      settings.value("embed-runs").toInt(), report);
    if (phases.contains(QLatin1String("views")))
        otherViews();

    report.insert("stalls", m_probe.report());
    report.insert("load_after", loadAverage());
    QJsonArray shots;
    for (const QString& s : m_shots)
        shots.append(s);
    report.insert("screenshots", shots);
    QFile json(QDir(m_out).filePath(QStringLiteral("tour.json")));
    if (!json.open(QIODevice::WriteOnly))
        return std::fprintf(stderr, "cannot write %s\n", qPrintable(json.fileName())), 1;
    json.write(QJsonDocument(report).toJson());
    std::printf("wrote %s\n", qPrintable(json.fileName()));
    return 0;
}

bool Tour::training(const QJsonObject& settings, const QString& states, QJsonObject& report)
{
    // 1. The training view, then a TSC+OHC run from its launcher.
    showView(QStringLiteral("training"));
    settle(1500);
    shot(QStringLiteral("01-training"));
    QJsonObject tscOhc{
        {"method", "tsc+ohc"},   {"out", states},
        {"epochs", 2},           {"max-batches", settings.value("states-batches").toInt()},
        {"batch", 16},           {"image-size", 64},
        {"checkpoint-every", 1}, {"workers", 1}};
    if (!launch(button(m_training, QStringLiteral("New job")), QStringLiteral("train-states"),
                tscOhc, QStringLiteral("02-launcher-tsc-ohc")))
        return std::fprintf(stderr, "the launcher did not start the TSC+OHC job\n"), false;
    // Cancelled once it has written a few loss points (the CLI's SIGINT path), then resumed.
    // (`train states` writes a loss point per log interval: one per epoch of 4 batches here.)
    report.insert("tsc_ohc_first", watch(QStringLiteral("03-tsc-ohc"), 600000, 1));
    shot(QStringLiteral("04-tsc-ohc-canceled"));
    m_training->table()->selectRow(0); // the cancelled run
    if (!launch(button(m_training, QStringLiteral("Resume")), {}, {},
                QStringLiteral("05-launcher-resume")))
        return std::fprintf(stderr, "Resume did not start a job\n"), false;
    report.insert("tsc_ohc_resumed", watch(QStringLiteral("06-tsc-ohc-resumed"), 900000));
    shot(QStringLiteral("07-tsc-ohc-done"));

    // 2. An ACP run of a few iterations.
    const QJsonObject acp{{"out", QDir(m_out).filePath(QStringLiteral("acp.pth"))},
                          {"epochs", 2},
                          {"iters-per-epoch", settings.value("acp-iters").toInt()},
                          {"batch", 8},
                          {"backbone", "resnet18"},
                          {"validation-every", 1},
                          {"checkpoint-every", 0},
                          {"max-frames", 60}};
    if (!launch(button(m_training, QStringLiteral("New job")), QStringLiteral("train-acp"), acp,
                QStringLiteral("08-launcher-acp")))
        return std::fprintf(stderr, "the launcher did not start the ACP job\n"), false;
    report.insert("acp", watch(QStringLiteral("09-acp"), 900000));
    shot(QStringLiteral("10-acp-done"));
    return true;
}

void Tour::heatmaps(const QJsonObject& settings, QJsonObject& report)
{
    // 3. Heatmaps: the restored request (a cache hit without loading the network), then a
    // frame computed cold and warm; the coarse preview is timed, the rest cancelled.
    QElapsedTimer t;
    t.start();
    phase(QStringLiteral("heatmap"));
    int shownPasses = 0;
    bool cached = false;
    const QMetaObject::Connection counting =
        QObject::connect(m_heatmap, &ui::HeatmapView::mapShown, m_heatmap,
                         [&](int layer, int, bool, bool fromCache) {
                             shownPasses += layer == 0;
                             cached = cached || fromCache;
                         });
    showView(QStringLiteral("heatmap"));
    QJsonObject heat;
    if (waitUntil([&] { return shownPasses > 0; }, 60000))
        heat.insert("restored_cache_hit_s", t.elapsed() / 1000.0);
    heat.insert("restored_from_cache", cached);
    shot(QStringLiteral("11-heatmap-restored"));
    const QImage frame(settings.value("frame").toString());
    const auto preview = [&](const QString& label, const QImage& picture) {
        const QString file = QDir(m_out).filePath(label + QStringLiteral("-frame.png"));
        picture.save(file);
        if (!m_heatmap->openImage(file))
            return;
        shownPasses = 0;
        cached = false;
        QElapsedTimer p;
        p.start();
        if (!m_heatmap->compute())
            return;
        if (waitUntil([&] { return shownPasses > 0; }, 120000))
            heat.insert(label + QStringLiteral("_coarse_s"), p.elapsed() / 1000.0);
        heat.insert(label + QStringLiteral("_from_cache"), cached);
    };
    if (!frame.isNull()) {
        preview(QStringLiteral("cold"), frame.mirrored(true, false)); // new pictures: misses
        shot(QStringLiteral("12-heatmap-preview-cold"));
        m_heatmap->cancel();
        preview(QStringLiteral("warm"), frame.mirrored(false, true));
        shot(QStringLiteral("13-heatmap-preview-warm"));
        m_heatmap->cancel();
    }
    phase({});
    QObject::disconnect(counting); // it refers to this function's counters
    report.insert("heatmap", heat);
    std::printf("heatmap: %s\n", QJsonDocument(heat).toJson(QJsonDocument::Compact).constData());
}

void Tour::embedAndQuery(const QString& checkpoint, int runs, QJsonObject& report)
{
    // 4. Embed the crops from the neighbour panel with the new checkpoint, then a query.
    showView(QStringLiteral("neighbours"));
    ui::EmbedJobRequest embed;
    embed.checkpoint = checkpoint;
    embed.options.layer = ml::EmbeddingLayer::Head;
    embed.options.batch = 32;
    QJsonObject neighbours;
    QJsonArray seconds, submitMs;
    for (int run = 1; run <= std::max(1, runs); ++run) {
        QElapsedTimer t;
        t.start();
        phase(runs > 1 ? QStringLiteral("embed-%1").arg(run) : QStringLiteral("embed"));
        const bool started = m_neighbours->embedWithCheckpoint(embed);
        submitMs.append(t.nsecsElapsed() / 1e6); // on the GUI thread: the project's strips
        if (started && waitUntil([&] { return m_neighbours->embedJob() == 0; }, 600000))
            seconds.append(t.elapsed() / 1000.0);
        settle(500); // what the end of the job leaves on the GUI thread is still in the phase
        phase({});
    }
    neighbours.insert("embed_s", seconds.size() == 1 ? seconds.first() : QJsonValue(seconds));
    neighbours.insert("submit_ms", submitMs);
    // A click on a listed crop: its own neighbours.
    if (m_neighbours->grid()->count() > 1) {
        QListWidgetItem* item = m_neighbours->grid()->item(1);
        m_neighbours->showNeighboursOfRow(item->data(Qt::UserRole).toLongLong());
    }
    neighbours.insert("hits", qint64(m_neighbours->hits().size()));
    neighbours.insert("status", m_neighbours->status()->text());
    report.insert("neighbours", neighbours);
    shot(QStringLiteral("14-neighbours"));
}

void Tour::otherViews()
{
    // 5. The embedding map of the new file, 6. the evaluation tables.
    showView(QStringLiteral("embedding"));
    const QDir embeddings(
        QString::fromStdString((m_window.session().project()->dataDir() / "embeddings").string()));
    const QStringList files =
        embeddings.entryList({QStringLiteral("*.npy")}, QDir::Files, QDir::Time);
    if (!files.isEmpty())
        m_embedding->openEmbeddings(embeddings.filePath(files.first()));
    settle(3000);
    shot(QStringLiteral("15-embedding"));
    showView(QStringLiteral("eval"));
    settle(1500);
    shot(QStringLiteral("16-eval"));
}

} // namespace

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    const QStringList args = app.arguments();
    const QString project = option(args, QStringLiteral("--project"));
    const QString out = option(args, QStringLiteral("--out"));
    if (project.isEmpty() || out.isEmpty()) {
        std::fprintf(stderr, "usage: bench_gui_tour --project P --out DIR [--handprobe EXE] "
                             "[--states-batches N] [--acp-iters N] [--states CKPT] "
                             "[--frame IMAGE] [--phases training,heatmap,embed,views] "
                             "[--embed-runs N]\n");
        return 2;
    }
    QDir().mkpath(out);
    if (QFile style(QStringLiteral(":/styles/handprobe.qss")); style.open(QIODevice::ReadOnly))
        app.setStyleSheet(QString::fromUtf8(style.readAll()));
    QTemporaryDir scratch; // default layout, the user's settings untouched
    app::Settings settings(scratch.filePath(QStringLiteral("settings.ini")));
    app::MainWindow window(settings);
    window.resize(1280, 720);
    window.show();
    QString error;
    if (!window.openProject(project, &error, /*quiet=*/true))
        return std::fprintf(stderr, "%s\n", qPrintable(error)), 1;
    // The heatmap view's restored picture by default (the demo's frame).
    const QString frame = option(
        args, QStringLiteral("--frame"),
        QString::fromStdString(
            (window.session().project()->dataDir() / "heatmaps" / "view-frame.png").string()));
    Tour tour(window, out,
              option(args, QStringLiteral("--handprobe"), QStringLiteral(HP_HANDPROBE)));
    return tour.run(
        {{"states-batches", option(args, QStringLiteral("--states-batches"), "6").toInt()},
         {"acp-iters", option(args, QStringLiteral("--acp-iters"), "4").toInt()},
         {"states", option(args, QStringLiteral("--states"))},
         {"frame", frame},
         {"phases",
          option(args, QStringLiteral("--phases"), QStringLiteral("training,heatmap,embed,views"))},
         {"embed-runs", option(args, QStringLiteral("--embed-runs"), "1").toInt()}});
}
