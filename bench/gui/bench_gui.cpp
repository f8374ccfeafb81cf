// SPDX-License-Identifier: GPL-3.0-or-later
// bench_gui [--out DIR] [--json FILE] [--quick] [--only video|project|timeline] [--cold]
//           [--screenshot PNG] (the window in mid-drag on a proxy frame, 456x256 video)
//           [--proxy-dir PROXIES] (the video group drags only, on the proxies already built
//           in PROXIES, a project's <project>.data/proxies/ after `handprobe import videos
//           --scrub-proxies DIR/epic456.mp4 DIR/hd1080.mp4` or `handprobe proxies`; no build)
//
// The video browser under load, in a real event loop (offscreen unless a display is set):
//   * scrubbing: the mouse drags across the whole timeline of a 456x256 59.94 fps video and
//     of a 1080p one (60 mouse moves a second, 4 s per sweep, forwards then back); for every
//     requested frame that reaches the screen, the time from its drag event to its paint
//     (p50, p95, max), and (rows "... 1st") the time to the first picture painted for a drag
//     event, a stand-in (the nearest frame at hand, with its own number) or the exact frame;
//   * the scrub proxy: its build (ScrubProxyBuilder at nice 0 so the time means something on a
//     loaded machine; the GUI builds at nice 19) under the stall probe, time per minute of
//     video and size on disk; then the same drag with the proxy attached (rows "... proxy":
//     drag event -> exact frame painted, from the proxy or the cache; "... release": button
//     released -> full-quality frame painted);
//   * playback at 1x and 4x: frames shown per second and request-to-paint latency;
//   * opening a project with 100 videos and 50k object tracks: time until the browser shows
//     its first frame and the track table holds every row (row "open project", the GUI's
//     quick Project::open included), the background integrity check running as the main
//     window starts it, then showing, sorting and filtering the table and picking a track
//     (row "use track table"); --cold first drops the project file from the page cache
//     (posix_fadvise DONTNEED), as after a reboot or once other files pushed it out;
// and, through all of it, a timer probe that measures event-loop stalls (the longest gap
// between 5 ms timer ticks beyond the 5 ms, and how many exceeded 50 ms) and the GUI thread's
// own CPU time in the longest stall and in its busiest stretch between two ticks.
// Videos (TestPattern frames, x264, GOP 250 like `handprobe synth`) and the project are made
// once in DIR (default /tmp/handprobe-bench-gui). Prints one table; exit 1 when a displayed
// frame is not the one requested at rest (frame identity check).
#include "core/io/hoa.h"
#include "core/tracks/minedtrack.h"
#include "core/video/scrubproxy.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/timeline/timelinelanes.h"
#include "widgets/timeline/timelineview.h"
#include "widgets/tracks/tracktablemodel.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/scrubproxybuilder.h"
#include "widgets/video/videoannotations.h"
#include "widgets/video/videoplayer.h"
#include "widgets/video/videoview.h"
#include "widgets/views/browserview.h"
#include "widgets/views/tracksview.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMouseEvent>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace hp;

namespace {

struct VideoSpec {
    const char* name;
    int width;
    int height;
    int frames;
};

/// CPU time of the calling thread, ms.
double threadCpuMs()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

/// Time the calling thread has spent runnable but waiting for a core, ms (Linux schedstat;
/// 0 where unavailable).
double threadRunQueueMs()
{
    std::FILE* f = std::fopen("/proc/thread-self/schedstat", "r");
    if (!f)
        return 0;
    unsigned long long run = 0, wait = 0;
    const int n = std::fscanf(f, "%llu %llu", &run, &wait);
    std::fclose(f);
    return n == 2 ? double(wait) / 1e6 : 0;
}

/// Measures event-loop stalls: a 5 ms timer whose late ticks are the stalls. For the longest
/// one it also keeps the GUI thread's CPU time over that gap and its time waiting for a core:
/// CPU near the gap is work on the GUI thread, run-queue time near it is a loaded machine,
/// neither is the thread blocked (a lock, I/O).
class StallProbe {
public:
    StallProbe()
    {
        m_timer.setTimerType(Qt::PreciseTimer);
        m_timer.setInterval(5);
        QObject::connect(&m_timer, &QTimer::timeout, [this] {
            const double gap = double(m_clock.nsecsElapsed()) / 1e6;
            const double cpu = threadCpuMs();
            const double queued = threadRunQueueMs();
            m_clock.restart();
            const double stall = gap - 5;
            m_maxTurnCpu = std::max(m_maxTurnCpu, cpu - m_lastCpu);
            if (stall > m_max) {
                m_max = stall;
                m_maxCpu = cpu - m_lastCpu;
                m_maxQueued = queued - m_lastQueued;
            }
            m_lastCpu = cpu;
            m_lastQueued = queued;
            if (stall > 50)
                ++m_over50;
        });
    }
    void start()
    {
        m_max = 0;
        m_maxCpu = 0;
        m_maxTurnCpu = 0;
        m_over50 = 0;
        m_maxQueued = 0;
        m_lastCpu = threadCpuMs();
        m_lastQueued = threadRunQueueMs();
        m_clock.start();
        m_timer.start();
    }
    void stop() { m_timer.stop(); }
    double maxStall() const { return m_max; }
    /// GUI-thread CPU ms during the longest stall.
    double maxStallCpu() const { return m_maxCpu; }
    /// GUI-thread ms waiting for a core during the longest stall.
    double maxStallQueued() const { return m_maxQueued; }
    /// The most GUI-thread CPU ms between two ticks: the longest stretch of the GUI thread's
    /// own work (an event-loop turn or a few), whatever the machine's load.
    double maxTurnCpu() const { return m_maxTurnCpu; }
    int over50() const { return m_over50; }

private:
    QTimer m_timer;
    QElapsedTimer m_clock;
    double m_max = 0;
    double m_maxCpu = 0;
    double m_maxTurnCpu = 0;
    double m_lastCpu = 0;
    double m_maxQueued = 0;
    double m_lastQueued = 0;
    int m_over50 = 0;
};

struct Stats {
    std::string name;
    int samples = 0;
    double p50 = 0, p95 = 0, max = 0;
    double rate = 0; ///< frames shown per second (playback)
    double maxStall = 0;
    double maxStallCpu = 0;    ///< GUI-thread CPU ms during the longest stall
    double maxStallQueued = 0; ///< GUI-thread ms waiting for a core during it
    double maxTurnCpu = 0;     ///< most GUI-thread CPU ms between two probe ticks
    int stallsOver50 = 0;
    double seconds = 0;
};

double percentile(std::vector<double> v, double p)
{
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const std::size_t i = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
    return v[i];
}

Stats summarise(std::string name, const std::vector<double>& latencies, const StallProbe& probe)
{
    Stats s;
    s.name = std::move(name);
    s.samples = int(latencies.size());
    s.p50 = percentile(latencies, 0.5);
    s.p95 = percentile(latencies, 0.95);
    s.max = latencies.empty() ? 0 : *std::max_element(latencies.begin(), latencies.end());
    s.maxStall = probe.maxStall();
    s.maxStallCpu = probe.maxStallCpu();
    s.maxStallQueued = probe.maxStallQueued();
    s.maxTurnCpu = probe.maxTurnCpu();
    s.stallsOver50 = probe.over50();
    return s;
}

/// Runs the event loop for `ms`.
void spin(int ms)
{
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms)
        QApplication::processEvents(QEventLoop::AllEvents, 5);
}

bool waitFor(const std::function<bool()>& done, int ms)
{
    QElapsedTimer t;
    t.start();
    while (!done()) {
        if (t.elapsed() > ms)
            return false;
        QApplication::processEvents(QEventLoop::AllEvents, 5);
    }
    return true;
}

fs::path ensureVideo(const fs::path& dir, const VideoSpec& spec)
{
    const fs::path file = dir / (std::string(spec.name) + ".mp4");
    if (fs::exists(file))
        return file;
    std::fprintf(stderr, "writing %s (%d frames)...\n", file.c_str(), spec.frames);
    core::VideoWriterOptions options;
    options.fpsNumerator = 60000;
    options.fpsDenominator = 1001;
    options.preset = "ultrafast";
    core::VideoWriter writer(file, spec.width, spec.height, options);
    const core::TestPattern pattern(spec.width, spec.height);
    for (int i = 0; i < spec.frames; ++i)
        writer.write(pattern.frame(i));
    writer.finish();
    return file;
}

std::int64_t patternNumber(const QImage& image)
{
    const cv::Mat bgra(image.height(), image.width(), CV_8UC4, const_cast<uchar*>(image.bits()),
                       std::size_t(image.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
    return core::TestPattern(image.width(), image.height()).readNumber(bgr);
}

/// Drags across the player's timeline from the first to the last frame and back, `sweepMs`
/// each way, one mouse move every 16 ms. Returns the rows: the latencies from a drag event to
/// its exact frame painted (`name`; with a proxy, from the proxy or the cache), to the first
/// picture painted for it, a stand-in or the exact frame (`name` + " 1st"), and with a proxy
/// from the release to the full-quality frame painted (`name` + " release").
std::vector<Stats> scrub(ui::VideoPlayer& player, const std::string& name, int sweepMs,
                         bool& identityOk)
{
    ui::TimelineView* timeline = player.timeline();
    std::vector<double> latencies;
    std::vector<double> firstPictures;
    int proxyFrames = 0;
    bool released = false;
    QElapsedTimer releaseClock;
    double releaseMs = -1;
    const auto connection = QObject::connect(
        &player, &ui::VideoPlayer::frameDisplayed, [&](qint64, double ms, bool proxy) {
            if (released) {
                if (!proxy && releaseMs < 0)
                    releaseMs = double(releaseClock.nsecsElapsed()) / 1e6;
                return;
            }
            latencies.push_back(ms);
            proxyFrames += proxy ? 1 : 0;
        });
    const auto pictures = QObject::connect(&player, &ui::VideoPlayer::pictureDisplayed,
                                           [&](qint64, double ms) { firstPictures.push_back(ms); });
    const int y = int(timeline->rowRect(0, 0).center().y());
    const double x0 = timeline->xOf(0) + 1;
    const double x1 = timeline->xOf(double(player.meta().info.frameCount)) - 1;
    StallProbe probe;
    probe.start();
    QElapsedTimer clock;
    clock.start();
    const auto send = [&](QEvent::Type type, double x) {
        QMouseEvent event(type, QPointF(x, y), timeline->mapToGlobal(QPointF(x, y)), Qt::LeftButton,
                          type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::LeftButton,
                          Qt::NoModifier);
        QApplication::sendEvent(timeline, &event);
    };
    send(QEvent::MouseButtonPress, x0);
    for (int leg = 0; leg < 2; ++leg) {
        const qint64 legStart = clock.elapsed();
        for (;;) {
            const double t = double(clock.elapsed() - legStart) / sweepMs;
            if (t >= 1)
                break;
            send(QEvent::MouseMove, leg == 0 ? x0 + (x1 - x0) * t : x1 - (x1 - x0) * t);
            spin(16);
        }
    }
    releaseClock.start();
    released = true;
    send(QEvent::MouseButtonRelease, x0);
    // The last request settles; the frame shown must be exactly the one asked for.
    const qint64 target = player.controller()->position();
    waitFor([&] { return player.displayedFrame() == target && !player.view()->isProxy(); }, 5000);
    spin(50);
    probe.stop();
    if (player.displayedFrame() != target ||
        patternNumber(player.view()->image()) != target % 65536) {
        std::fprintf(stderr, "%s: shows frame %lld (pattern %lld), expected %lld\n", name.c_str(),
                     (long long)player.displayedFrame(),
                     (long long)patternNumber(player.view()->image()), (long long)target);
        identityOk = false;
    }
    QObject::disconnect(connection);
    QObject::disconnect(pictures);
    Stats s = summarise(name, latencies, probe);
    s.seconds = double(clock.elapsed()) / 1000;
    Stats first = summarise(name + " 1st", firstPictures, probe);
    first.seconds = s.seconds;
    if (proxyFrames == 0)
        return {s, first};
    std::printf("%s: %d of %d exact frames from the proxy\n", name.c_str(), proxyFrames, s.samples);
    Stats release = summarise(name + " release", {releaseMs}, probe);
    release.seconds = s.seconds;
    return {s, first, release};
}

/// Presses on the timeline at 40% of the video, drags to 60%, and saves `window` once the
/// proxy frame is painted; then releases.
void dragScreenshot(QWidget& window, ui::VideoPlayer& player, const std::string& file)
{
    ui::TimelineView* timeline = player.timeline();
    const int y = int(timeline->rowRect(0, 0).center().y());
    const double frames = double(player.meta().info.frameCount);
    const auto send = [&](QEvent::Type type, double frame) {
        const QPointF at(timeline->xOf(frame), y);
        QMouseEvent event(type, at, timeline->mapToGlobal(at), Qt::LeftButton,
                          type == QEvent::MouseButtonRelease ? Qt::NoButton : Qt::LeftButton,
                          Qt::NoModifier);
        QApplication::sendEvent(timeline, &event);
    };
    send(QEvent::MouseButtonPress, frames * 0.4);
    for (double f = 0.4; f <= 0.6; f += 0.02) {
        send(QEvent::MouseMove, frames * f);
        spin(16);
    }
    waitFor([&] { return player.view()->isProxy(); }, 2000);
    spin(30);
    if (!window.grab().save(QString::fromStdString(file)))
        std::fprintf(stderr, "cannot write %s\n", file.c_str());
    send(QEvent::MouseButtonRelease, frames * 0.6);
    waitFor([&] { return !player.view()->isProxy(); }, 5000);
}

struct ProxyBuild {
    Stats stats;
    double seconds = 0;
    double videoMinutes = 0;
    std::uintmax_t bytes = 0;
    std::int64_t frames = 0;
};

/// Builds the scrub proxy of `file` into `proxyDir` with ScrubProxyBuilder (at nice 0) while
/// `player` shows the video, under the stall probe.
ProxyBuild buildProxy(ui::VideoPlayer& player, const fs::path& file, const fs::path& proxyDir,
                      const std::string& name)
{
    const fs::path proxy = core::scrubProxyPath(proxyDir, file);
    fs::remove(proxy);
    ui::ScrubProxyBuilder builder(nullptr, 0);
    bool done = false;
    QString error;
    QObject::connect(&builder, &ui::ScrubProxyBuilder::finished,
                     [&](quint64, bool ok, const QString& message) {
                         done = true;
                         error = ok ? QString() : message;
                     });
    StallProbe probe;
    probe.start();
    QElapsedTimer clock;
    clock.start();
    builder.start(1, QString::fromStdString(file.string()), {},
                  QString::fromStdString(proxy.string()));
    waitFor([&] { return done; }, 600000);
    ProxyBuild b;
    b.seconds = double(clock.nsecsElapsed()) / 1e9;
    probe.stop();
    if (!error.isEmpty())
        std::fprintf(stderr, "%s: %s\n", name.c_str(), qPrintable(error));
    std::error_code ec;
    b.bytes = fs::file_size(proxy, ec);
    b.frames = player.meta().info.frameCount;
    b.videoMinutes = player.meta().info.durationSeconds / 60;
    b.stats = summarise("proxy build " + name, {b.seconds * 1000}, probe);
    b.stats.seconds = b.seconds;
    return b;
}

Stats play(ui::VideoPlayer& player, const std::string& name, double speed, int ms)
{
    std::vector<double> latencies;
    const auto connection = QObject::connect(&player, &ui::VideoPlayer::frameDisplayed,
                                             [&](qint64, double l) { latencies.push_back(l); });
    player.controller()->seek(0);
    waitFor([&] { return player.displayedFrame() == 0; }, 5000);
    latencies.clear();
    StallProbe probe;
    probe.start();
    player.controller()->setSpeed(speed);
    QElapsedTimer clock;
    clock.start();
    player.controller()->play();
    spin(ms);
    player.controller()->pause();
    probe.stop();
    QObject::disconnect(connection);
    Stats s = summarise(name, latencies, probe);
    s.seconds = double(clock.elapsed()) / 1000;
    s.rate = double(latencies.size()) / s.seconds;
    player.controller()->setSpeed(1);
    return s;
}

Stats openVideo(ui::VideoPlayer& player, const fs::path& file, const std::string& name,
                const fs::path& proxyDir = {})
{
    ui::VideoSource source;
    source.code = QString::fromStdString(name);
    source.path = QString::fromStdString(file.string());
    source.proxyDir = QString::fromStdString(proxyDir.string());
    StallProbe probe;
    probe.start();
    QElapsedTimer clock;
    clock.start();
    player.openVideo(source, 0);
    waitFor([&] { return player.displayedFrame() == 0; }, 60000);
    probe.stop();
    Stats s = summarise("open " + name, {double(clock.nsecsElapsed()) / 1e6}, probe);
    s.seconds = double(clock.elapsed()) / 1000;
    return s;
}

/// A project of `videos` videos (all pointing at `video`) with `tracks` object tracks in all,
/// and detections for the first video. Made once.
fs::path ensureProject(const fs::path& dir, const fs::path& video, int frames, int videos,
                       int tracks)
{
    const fs::path file = dir / "load.handprobe";
    if (fs::exists(file))
        return file;
    std::fprintf(stderr, "making %s (%d videos, %d tracks)...\n", file.c_str(), videos, tracks);
    fs::create_directories(dir);
    db::Project project = db::Project::create(file, "bench");
    db::Connection& c = project.connection();
    std::mt19937 rng(7);
    db::writeTransaction(c, [&] {
        db::VideoRepository repo(c);
        for (int v = 0; v < videos; ++v) {
            db::VideoRecord r;
            r.code = "P" + std::to_string(v / 10 + 10) + "_" + std::to_string(v % 10 + 10);
            r.participant = "P" + std::to_string(v / 10 + 10);
            r.path = video.string();
            r.sourceKind = "file";
            r.fps = 60000.0 / 1001;
            r.frameCount = frames;
            r.width = 456;
            r.height = 256;
            repo.add(r);
        }
        // Detections of video 1: a hand and two objects per frame.
        db::DetectionSource source;
        source.videoId = 1;
        source.format = "epic-hoa";
        source.path = "bench";
        source.frameCount = frames;
        std::vector<db::DetectionFrameRow> rows;
        for (int f = 0; f < frames; ++f) {
            core::FrameDetections d;
            d.frameNumber = f + 1;
            const double x = 0.1 + 0.3 * (f % 200) / 200.0;
            d.hands.push_back({{x, 0.4, x + 0.2, 0.8},
                               0.9f,
                               core::HandState::PortableObject,
                               {0.2, 0.0},
                               core::HandSide::Left});
            d.objects.push_back({{x + 0.15, 0.45, x + 0.35, 0.75}, 0.8f});
            d.objects.push_back({{0.7, 0.1, 0.9, 0.3}, 0.5f});
            rows.push_back({f, 1, 2, core::encodeDetections(d)});
        }
        source.handCount = frames;
        source.objectCount = 2 * frames;
        db::DetectionRepository(c).addVideo(source, rows);

        // Object tracks: random spans over the video, a sample every 6 entries, no strips.
        const int perVideo = tracks / videos;
        for (int v = 0; v < videos; ++v) {
            std::vector<core::MinedObjectTrack> mined(static_cast<std::size_t>(perVideo));
            for (int t = 0; t < perVideo; ++t) {
                core::MinedObjectTrack& m = mined[std::size_t(t)];
                const int length = 33 + int(rng() % 400);
                const int start = int(rng() % std::uint32_t(std::max(1, frames - length)));
                m.track.index = t;
                for (int e = 0; e < length; ++e)
                    m.track.entries.push_back({start + e, 0});
                for (int e = 0; e < length; e += 6) {
                    core::ObjectTrackSample sample;
                    sample.entry = e;
                    sample.frame = start + e;
                    sample.object = {{0.4, 0.4, 0.6, 0.7}, 0.8f};
                    sample.objectCrop = {0.35, 0.3, 0.65, 0.8};
                    if (rng() % 2) {
                        sample.handIndex = 0;
                        sample.hand = core::HandDetection{{0.2, 0.4, 0.4, 0.8},
                                                          0.9f,
                                                          core::HandState::PortableObject,
                                                          {0.3, 0.0},
                                                          core::HandSide::Left};
                        sample.handCrop = core::Box{0.15, 0.35, 0.45, 0.85};
                    }
                    m.samples.push_back(sample);
                }
                m.meanScore = 0.3 + 0.6 * double(rng() % 1000) / 1000.0;
            }
            db::MiningRunRecord run;
            run.videoId = v + 1;
            run.kind = "objects";
            db::TrackRepository(c).replaceObjectTracks(
                v + 1, mined, std::vector<std::vector<core::SegmentStrips>>(mined.size()), "", run);
        }
    });
    return file;
}

/// Paint times of the timeline of an hour at 59.94 fps (both hands changing state every few
/// frames, a track every 150 frames, a narration every 6 s) at three zooms.
std::vector<Stats> timelinePaint()
{
    constexpr int kFrames = 60 * 60 * 60;
    auto a = std::make_shared<ui::VideoAnnotations>();
    std::mt19937 rng(3);
    for (int f = 0; f < kFrames; ++f) {
        core::FrameDetections d;
        for (auto side : {core::HandSide::Left, core::HandSide::Right})
            d.hands.push_back({{0.1, 0.1, 0.2, 0.2},
                               0.9f,
                               core::HandState((f / (side == core::HandSide::Left ? 7 : 11)) % 5),
                               {},
                               side});
        a->detections.add(f, d);
    }
    for (int t = 0; t * 150 + 300 < kFrames; ++t) {
        ui::TrackSpan span;
        span.trackIndex = t;
        span.startFrame = t * 150;
        span.endFrame = t * 150 + 60 + int(rng() % 240);
        a->tracks.push_back(span);
    }
    for (int n = 0; n * 360 + 200 < kFrames; ++n)
        a->narrations.push_back({n * 360, n * 360 + 200, QStringLiteral("open"),
                                 QStringLiteral("drawer"), QStringLiteral("open drawer")});
    a->finish();
    QElapsedTimer build;
    build.start();
    ui::TimelineLanes lanes = ui::buildLanes(*a, kFrames, 0.2);
    const double buildMs = double(build.nsecsElapsed()) / 1e6;
    ui::TimelineView view;
    view.resize(1400, view.sizeHint().height());
    view.setLanes(std::move(lanes), 60000.0 / 1001, a);
    QImage image(view.size(), QImage::Format_RGB32);
    std::vector<Stats> out;
    const std::pair<const char*, double> zooms[] = {{"timeline 1 h: whole hour", kFrames},
                                                    {"timeline 1 h: one minute", 3600},
                                                    {"timeline 1 h: 60 frames", 60}};
    for (const auto& [name, frames] : zooms) {
        view.setVisibleRange(kFrames / 2.0, frames);
        std::vector<double> ms;
        for (int i = 0; i < 40; ++i) {
            view.setPosition(qint64(kFrames / 2 + i));
            QElapsedTimer t;
            t.start();
            view.render(&image);
            ms.push_back(double(t.nsecsElapsed()) / 1e6);
        }
        Stats s = summarise(name, ms, StallProbe());
        s.samples = view.lastPaintedSpans();
        out.push_back(s);
    }
    std::printf("timeline lanes of an hour built in %.1f ms\n", buildMs);
    return out;
}

struct LoadResult {
    Stats stats;           ///< Project::open, then setProject until both views are ready
    Stats use;             ///< then showing the table, sorting, filtering, picking a track
    double browserMs = 0;  ///< project set -> first frame painted in the browser
    double tableMs = 0;    ///< project set -> every track row in the table
    double fileOpenMs = 0; ///< db::Project::open of the file, before setProject
    double checkMs = 0;    ///< project set -> background integrity check done (0: not done)
    bool checkOk = false;  ///< the check found no damage
    int rows = 0;
};

/// Drops `file` from the page cache (its pages are clean: nothing writes the bench project).
void evictFromPageCache(const fs::path& file)
{
    const int fd = ::open(file.c_str(), O_RDONLY);
    if (fd < 0 || ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED) != 0)
        std::fprintf(stderr, "cannot drop %s from the page cache\n", file.c_str());
    if (fd >= 0)
        ::close(fd);
}

LoadResult openProject(const fs::path& file, int expectedTracks, bool cold)
{
    ui::JobRunner jobs;
    ui::LogModel log;
    ui::ProjectSession session(&jobs, &log);
    QWidget window;
    window.resize(1400, 900);
    auto* browser = new ui::BrowserView(session, &window);
    auto* tracks = new ui::TracksView(session, &window);
    browser->setGeometry(0, 0, 1400, 900);
    tracks->setGeometry(0, 0, 1400, 900);
    tracks->hide();
    window.show();
    spin(200);

    LoadResult result;
    if (cold)
        evictFromPageCache(file);
    // The quick Project::open runs off the GUI thread as the main window's does, under the
    // stall probe; it is timed on its own: the views' part is what follows setProject(). The
    // full integrity check then runs in the background as MainWindow::openProject starts it.
    StallProbe probe;
    probe.start();
    QElapsedTimer fileClock;
    fileClock.start();
    std::unique_ptr<db::Project> project = ui::openProjectOffThread(file);
    result.fileOpenMs = double(fileClock.nsecsElapsed()) / 1e6;
    QElapsedTimer clock;
    clock.start();
    session.setProject(std::move(project));
    const auto checked =
        QObject::connect(&session, &ui::ProjectSession::integrityChecked, [&](const QString& p) {
            result.checkMs = double(clock.nsecsElapsed()) / 1e6;
            result.checkOk = p.isEmpty();
        });
    session.startIntegrityCheck();
    const auto connection = QObject::connect(
        browser->player(), &ui::VideoPlayer::frameDisplayed, [&](qint64, double, bool) {
            if (result.browserMs == 0)
                result.browserMs = double(clock.nsecsElapsed()) / 1e6;
        });
    waitFor(
        [&] {
            if (result.tableMs == 0 && tracks->model()->rowCount() >= expectedTracks)
                result.tableMs = double(clock.nsecsElapsed()) / 1e6;
            return result.tableMs > 0 && result.browserMs > 0;
        },
        30000);
    result.rows = tracks->model()->rowCount();
    spin(300); // the browser's first frame and the table's first paint settle
    probe.stop();
    result.stats = summarise("open project", {result.browserMs, result.tableMs}, probe);
    result.stats.seconds = double(clock.elapsed()) / 1000;
    // Then use it: show the table, sort it by length, filter it, pick a track.
    probe.start();
    clock.start();
    tracks->show();
    browser->hide();
    spin(50);
    tracks->proxy()->sort(ui::TrackTableModel::LengthColumn, Qt::DescendingOrder);
    tracks->proxy()->setHandsOnly(true);
    spin(50);
    tracks->proxy()->setHandsOnly(false);
    tracks->selectTrack(tracks->model()->trackAt(0).trackId);
    spin(1500);
    probe.stop();
    QObject::disconnect(connection);
    result.use = summarise("use track table", {}, probe);
    result.use.seconds = double(clock.elapsed()) / 1000;
    waitFor([&] { return result.checkMs > 0; }, 60000); // its time, not under the probe
    QObject::disconnect(checked);
    session.closeProject();
    return result;
}

void printRow(const Stats& s)
{
    std::printf("%-28s %7d %9.1f %9.1f %9.1f %9.1f %10.1f %8.1f %8.1f %6d %8.1f\n", s.name.c_str(),
                s.samples, s.p50, s.p95, s.max, s.rate, s.maxStall, s.maxStallCpu, s.maxStallQueued,
                s.stallsOver50, s.maxTurnCpu);
}

QJsonObject toJson(const Stats& s)
{
    return {{"name", QString::fromStdString(s.name)},
            {"samples", s.samples},
            {"p50_ms", s.p50},
            {"p95_ms", s.p95},
            {"max_ms", s.max},
            {"fps", s.rate},
            {"max_stall_ms", s.maxStall},
            {"max_stall_gui_cpu_ms", s.maxStallCpu},
            {"max_stall_run_queue_ms", s.maxStallQueued},
            {"stalls_over_50ms", s.stallsOver50},
            {"max_turn_gui_cpu_ms", s.maxTurnCpu},
            {"seconds", s.seconds}};
}

} // namespace

int main(int argc, char** argv)
{
    fs::path dir = "/tmp/handprobe-bench-gui";
    std::string json;
    bool quick = false;
    bool cold = false;
    std::string screenshot;
    std::string only;  // empty: every case
    fs::path prebuilt; // proxies built by the CLI: drag on them, build none
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc)
            dir = argv[++i];
        else if (a == "--json" && i + 1 < argc)
            json = argv[++i];
        else if (a == "--quick")
            quick = true;
        else if (a == "--cold")
            cold = true;
        else if (a == "--proxy-dir" && i + 1 < argc)
            prebuilt = argv[++i];
        else if (a == "--screenshot" && i + 1 < argc)
            screenshot = argv[++i];
        else if (a == "--only" && i + 1 < argc &&
                 (std::string(argv[i + 1]) == "video" || std::string(argv[i + 1]) == "project" ||
                  std::string(argv[i + 1]) == "timeline"))
            only = argv[++i];
        else {
            std::fprintf(stderr, "usage: bench_gui [--out DIR] [--json FILE] [--quick] "
                                 "[--only video|project|timeline] [--cold] [--screenshot PNG] "
                                 "[--proxy-dir PROXIES]\n");
            return 2;
        }
    }
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") &&
        !std::getenv("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    fs::create_directories(dir);

    const VideoSpec small{"epic456", 456, 256, quick ? 1200 : 3600};
    const VideoSpec hd{"hd1080", 1920, 1080, quick ? 300 : 900};
    const fs::path smallFile = ensureVideo(dir, small);
    const fs::path hdFile = ensureVideo(dir, hd);
    const int videos = 100;
    const int tracks = quick ? 10000 : 50000;
    const fs::path projectFile =
        ensureProject(dir / (quick ? "quick" : "full"), smallFile, small.frames, videos, tracks);

    std::vector<Stats> rows;
    std::vector<std::pair<std::string, ProxyBuild>> proxies;
    bool identityOk = true;
    const auto runs = [&only](const char* group) { return only.empty() || only == group; };
    if (runs("video")) {
        QWidget window;
        window.resize(1400, 900);
        auto* player = new ui::VideoPlayer(true, &window);
        player->setGeometry(0, 0, 1400, 900);
        window.show();
        spin(100);
        for (const auto& [spec, file] : {std::pair{small, smallFile}, std::pair{hd, hdFile}}) {
            if (!prebuilt.empty()) {
                rows.push_back(openVideo(*player, file, spec.name, prebuilt));
                if (!waitFor([&] { return player->hasProxy(); }, 10000)) {
                    std::fprintf(stderr, "no valid proxy of %s in %s\n", file.c_str(),
                                 prebuilt.c_str());
                    return 1;
                }
                for (Stats& s : scrub(*player, std::string("scrub ") + spec.name + " proxy",
                                      quick ? 2000 : 4000, identityOk))
                    rows.push_back(std::move(s));
                player->closeVideo();
                continue;
            }
            rows.push_back(openVideo(*player, file, spec.name));
            for (Stats& s :
                 scrub(*player, std::string("scrub ") + spec.name, quick ? 2000 : 4000, identityOk))
                rows.push_back(std::move(s));
            rows.push_back(
                play(*player, std::string("play 1x ") + spec.name, 1, quick ? 1500 : 4000));
            rows.push_back(
                play(*player, std::string("play 4x ") + spec.name, 4, quick ? 1000 : 2000));
            ProxyBuild proxy = buildProxy(*player, file, dir / "proxies", spec.name);
            rows.push_back(proxy.stats);
            proxies.emplace_back(spec.name, proxy);
            player->closeVideo();
            openVideo(*player, file, spec.name, dir / "proxies");
            waitFor([&] { return player->hasProxy(); }, 10000);
            for (Stats& s : scrub(*player, std::string("scrub ") + spec.name + " proxy",
                                  quick ? 2000 : 4000, identityOk))
                rows.push_back(std::move(s));
            if (!screenshot.empty() && spec.width < 960)
                dragScreenshot(window, *player, screenshot);
            player->closeVideo();
        }
    }
    LoadResult load;
    if (runs("project")) {
        load = openProject(projectFile, tracks, cold);
        rows.push_back(load.stats);
        rows.push_back(load.use);
    }
    if (runs("timeline"))
        for (const Stats& s : timelinePaint())
            rows.push_back(s);

    std::printf("%-28s %7s %9s %9s %9s %9s %10s %8s %8s %6s %8s\n", "case", "frames", "p50 ms",
                "p95 ms", "max ms", "fps", "stall ms", "its CPU", "queued", ">50ms", "turn CPU");
    std::printf(
        "(frames: frames painted (1st rows: drag events that got a picture); for the timeline "
        "rows, spans drawn per paint; its CPU: "
        "GUI-thread CPU ms during the longest stall; queued: ms of it waiting for a core; "
        "turn CPU: the most GUI-thread CPU ms between two 5 ms probe ticks)\n");
    for (const Stats& s : rows)
        printRow(s);
    for (const auto& [name, p] : proxies)
        std::printf("scrub proxy of %s: %lld frames built in %.1f s (%.1f s per minute of video), "
                    "%.1f MB on disk (%.1f KB a frame)\n",
                    name.c_str(), (long long)p.frames, p.seconds,
                    p.videoMinutes > 0 ? p.seconds / p.videoMinutes : 0, double(p.bytes) / 1e6,
                    p.frames > 0 ? double(p.bytes) / 1e3 / double(p.frames) : 0);
    std::printf("project with %d videos, %d tracks (%s): Project::open %.0f ms, then browser "
                "first frame %.0f ms, table (%d rows) %.0f ms: usable %.0f ms after the file "
                "was picked; background integrity check done %.0f ms after setProject (%s)\n",
                videos, tracks, cold ? "cold" : "warm", load.fileOpenMs, load.browserMs, load.rows,
                load.tableMs, load.fileOpenMs + std::max(load.browserMs, load.tableMs),
                load.checkMs, load.checkOk ? "no damage" : "FAILED or not done");
    if (!json.empty()) {
        QJsonArray array;
        for (const Stats& s : rows)
            array.append(toJson(s));
        QJsonArray proxyArray;
        for (const auto& [name, p] : proxies)
            proxyArray.append(QJsonObject{{"video", QString::fromStdString(name)},
                                          {"frames", qint64(p.frames)},
                                          {"build_s", p.seconds},
                                          {"video_minutes", p.videoMinutes},
                                          {"bytes", qint64(p.bytes)}});
        QJsonObject root{{"cases", array},
                         {"proxies", proxyArray},
                         {"project", QJsonObject{{"videos", videos},
                                                 {"cold", cold},
                                                 {"project_open_ms", load.fileOpenMs},
                                                 {"integrity_check_ms", load.checkMs},
                                                 {"integrity_ok", load.checkOk},
                                                 {"tracks", tracks},
                                                 {"browser_first_frame_ms", load.browserMs},
                                                 {"table_ms", load.tableMs},
                                                 {"rows", load.rows}}},
                         {"identity_ok", identityOk}};
        QFile out(QString::fromStdString(json));
        if (out.open(QIODevice::WriteOnly))
            out.write(QJsonDocument(root).toJson());
    }
    return identityOk ? 0 : 1;
}
