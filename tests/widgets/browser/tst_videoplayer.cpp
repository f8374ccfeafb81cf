// SPDX-License-Identifier: GPL-3.0-or-later
// The decode thread, the playback controller and the player: frame-exact display, latest
// request wins, keyboard shortcuts, track selection -> seek -> displayed frame, scrub proxies.
#include "core/base/feedback.h"
#include "core/video/scrubproxy.h"
#include "core/video/videoreader.h"
#include "widgets/timeline/timelineview.h"
#include "widgets/video/collapsingrow.h"
#include "widgets/video/frameprovider.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/scrubproxybuilder.h"
#include "widgets/video/videoplayer.h"
#include "widgets/video/videoview.h"

#include "browserfixtures.h"
#include "testsupport.h"

#include <QApplication>
#include <QFile>
#include <QLabel>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QSpinBox>
#include <QVBoxLayout>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

using namespace hp;

namespace {

constexpr int kFrames = 90;

struct Delivered {
    quint64 id = 0;
    qint64 frame = -1;
    QImage image;
};

} // namespace

class TestVideoPlayer : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    std::filesystem::path m_video;

    ui::VideoSource source() const
    {
        ui::VideoSource s;
        s.videoId = 1;
        s.code = QStringLiteral("P01_01");
        s.path = QString::fromStdString(m_video.string());
        s.indexCacheDir = m_dir.path() + QStringLiteral("/video-index");
        return s;
    }

    /// Waits until the player shows `frame`, and checks the picture really is that frame.
    static bool showsFrame(ui::VideoPlayer& player, qint64 frame)
    {
        if (!QTest::qWaitFor([&] { return player.displayedFrame() == frame; }, 5000))
            return false;
        return test::patternNumber(player.view()->image()) == frame;
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_video = test::writePatternVideo(test::path(m_dir, "pattern.mp4"), kFrames);
    }

    void providerDeliversTheRequestedFrame_data()
    {
        QTest::addColumn<QList<qint64>>("frames");
        QTest::newRow("sequential") << QList<qint64>{0, 1, 2, 3};
        QTest::newRow("random jumps") << QList<qint64>{37, 5, 89, 12, 88};
        QTest::newRow("backwards across GOPs") << QList<qint64>{60, 47, 35, 23, 11, 0};
    }
    void providerDeliversTheRequestedFrame()
    {
        QFETCH(QList<qint64>, frames);
        ui::FrameProviderThread thread;
        ui::FrameProvider* provider = thread.provider();
        QSignalSpy opened(provider, &ui::FrameProvider::opened);
        QSignalSpy ready(provider, &ui::FrameProvider::frameReady);
        QMetaObject::invokeMethod(provider, [&] { provider->open(7, source().path, {}); });
        QTRY_COMPARE_WITH_TIMEOUT(opened.count(), 1, 10000);
        const auto meta = opened.first().at(1).value<ui::VideoMeta>();
        QCOMPARE(meta.info.frameCount, qint64(kFrames));
        QCOMPARE(qint64(meta.frameTimes->size()), qint64(kFrames));
        QCOMPARE(meta.timeOf(30), 1.0);
        quint64 id = 100;
        for (qint64 frame : frames) {
            ready.clear();
            provider->requestFrame(++id, frame);
            QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 5000);
            QCOMPARE(ready.first().at(0).toULongLong(), id);
            QCOMPARE(ready.first().at(1).toLongLong(), frame);
            const QImage image = ready.first().at(2).value<QImage>();
            QCOMPARE(image.size(), QSize(256, 144));
            QCOMPARE(test::patternNumber(image), frame);
        }
    }

    void latestRequestWins()
    {
        ui::FrameProviderThread thread;
        ui::FrameProvider* provider = thread.provider();
        QSignalSpy opened(provider, &ui::FrameProvider::opened);
        QMetaObject::invokeMethod(provider, [&] { provider->open(1, source().path, {}); });
        QTRY_COMPARE_WITH_TIMEOUT(opened.count(), 1, 10000);
        std::vector<Delivered> delivered;
        connect(provider, &ui::FrameProvider::frameReady, this,
                [&](quint64 id, qint64 frame, const QImage& image) {
                    delivered.push_back({id, frame, image});
                });
        // A scrub: 80 requests far faster than frames decode.
        for (int i = 0; i < 80; ++i)
            provider->requestFrame(quint64(i + 1), (i * 37) % kFrames);
        const qint64 last = (79 * 37) % kFrames;
        QTRY_VERIFY_WITH_TIMEOUT(!delivered.empty() && delivered.back().id == 80, 10000);
        QCOMPARE(delivered.back().frame, last);
        QCOMPARE(test::patternNumber(delivered.back().image), last);
        QVERIFY2(delivered.size() < 40, qPrintable(QString::number(delivered.size())));
        for (std::size_t i = 1; i < delivered.size(); ++i)
            QVERIFY(delivered[i].id > delivered[i - 1].id);
    }

    /// While dragging: a frame far from its keyframe first gets a stand-in, which is the picture
    /// of the frame it names; going backwards the frames on the way are kept, so the next step
    /// back is served at once without one.
    void scrubbingShowsStandInsWithTheirOwnNumbers()
    {
        ui::FrameProviderThread thread;
        ui::FrameProvider* provider = thread.provider();
        QSignalSpy opened(provider, &ui::FrameProvider::opened);
        QMetaObject::invokeMethod(provider, [&] { provider->open(1, source().path, {}); });
        QTRY_COMPARE_WITH_TIMEOUT(opened.count(), 1, 10000);
        std::vector<std::pair<bool, Delivered>> events; // (stand-in?, what came)
        connect(provider, &ui::FrameProvider::frameReady, this,
                [&](quint64 id, qint64 frame, const QImage& image) {
                    events.push_back({false, {id, frame, image}});
                });
        connect(provider, &ui::FrameProvider::framePreview, this,
                [&](quint64 id, qint64 frame, const QImage& image) {
                    events.push_back({true, {id, frame, image}});
                });
        provider->setScrubbing(true);
        // Keyframes every 12 frames: 47 and 35 lie 11 frames after theirs, 26 is kept on the
        // way back to 35.
        const std::pair<qint64, bool> steps[] = {{47, true}, {35, true}, {26, false}};
        quint64 id = 0;
        for (const auto& [frame, standIn] : steps) {
            events.clear();
            provider->requestFrame(++id, frame);
            QTRY_VERIFY_WITH_TIMEOUT(!events.empty() && !events.back().first, 5000);
            QCOMPARE(events.back().second.frame, frame);
            QCOMPARE(test::patternNumber(events.back().second.image), frame);
            QCOMPARE(events.size(), std::size_t(standIn ? 2 : 1));
            if (standIn) {
                const Delivered& preview = events.front().second;
                QVERIFY(events.front().first);
                QCOMPARE(preview.id, id);
                QVERIFY(preview.frame != frame);
                QCOMPARE(test::patternNumber(preview.image), preview.frame);
            }
        }
        // Not dragging: no stand-ins.
        provider->setScrubbing(false);
        events.clear();
        provider->requestFrame(++id, 83);
        QTRY_VERIFY_WITH_TIMEOUT(!events.empty(), 5000);
        QCOMPARE(events.size(), std::size_t(1));
        QVERIFY(!events.front().first);
    }

    void providerReportsBadInput()
    {
        ui::FrameProviderThread thread;
        ui::FrameProvider* provider = thread.provider();
        QSignalSpy failed(provider, &ui::FrameProvider::openFailed);
        QSignalSpy frameFailed(provider, &ui::FrameProvider::frameFailed);
        const auto garbage = test::path(m_dir, "garbage.mp4");
        QFile file(QString::fromStdString(garbage.string()));
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(QByteArray(4096, 'x'));
        file.close();
        QMetaObject::invokeMethod(
            provider, [&] { provider->open(3, QString::fromStdString(garbage.string()), {}); });
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, 10000);
        QCOMPARE(failed.first().at(0).toULongLong(), quint64(3));
        QVERIFY(failed.first().at(1).toString().contains(QStringLiteral("garbage.mp4")));
        provider->requestFrame(9, 0);
        QTRY_COMPARE(frameFailed.count(), 1);
        QVERIFY(frameFailed.first().at(2).toString().contains(QStringLiteral("no video")));

        QSignalSpy opened(provider, &ui::FrameProvider::opened);
        QMetaObject::invokeMethod(provider, [&] { provider->open(4, source().path, {}); });
        QTRY_COMPARE_WITH_TIMEOUT(opened.count(), 1, 10000);
        provider->requestFrame(10, kFrames);
        QTRY_COMPARE(frameFailed.count(), 2);
        QVERIFY(frameFailed.last().at(2).toString().contains(QStringLiteral("outside 0..89")));
    }

    void controllerClampsStepsAndShuttles()
    {
        ui::PlaybackController c;
        QSignalSpy moved(&c, &ui::PlaybackController::positionChanged);
        c.setVideo(100, 50);
        QCOMPARE(c.position(), qint64(0));
        c.step(-1);
        QCOMPARE(c.position(), qint64(0));
        c.step(10);
        QCOMPARE(c.position(), qint64(10));
        c.seek(1000);
        QCOMPARE(c.position(), qint64(99));
        c.setSpeed(10);
        QCOMPARE(c.speed(), 4.0);
        c.setSpeed(0.01);
        QCOMPARE(c.speed(), 0.25);
        c.setSpeed(1);
        c.shuttleForward(); // at the end: replays from the start
        QCOMPARE(c.position(), qint64(0));
        QCOMPARE(c.rate(), 1.0);
        c.shuttleForward();
        QCOMPARE(c.rate(), 2.0);
        c.shuttleBackward();
        QCOMPARE(c.rate(), -2.0);
        c.shuttleStop();
        QVERIFY(!c.isPlaying());
        QVERIFY(moved.count() >= 3);
    }

    void playbackFollowsTheClockAndStopsAtTheEnd()
    {
        ui::PlaybackController c;
        c.setVideo(50, 100);
        c.setSpeed(4);
        c.play();
        QVERIFY(c.isPlaying());
        // 50 frames at 400 frames/s: done in 125 ms.
        QTRY_VERIFY_WITH_TIMEOUT(!c.isPlaying(), 3000);
        QCOMPARE(c.position(), qint64(49));
        c.shuttleBackward();
        QTRY_VERIFY_WITH_TIMEOUT(!c.isPlaying(), 3000);
        QCOMPARE(c.position(), qint64(0));
    }

    void playerShowsExactFramesForShortcuts()
    {
        QWidget window;
        auto* layout = new QVBoxLayout(&window);
        auto* player = new ui::VideoPlayer(true, &window);
        layout->addWidget(player);
        window.resize(900, 600);
        window.show();
        QApplication::setActiveWindow(&window);
        QVERIFY(QTest::qWaitForWindowActive(&window));
        player->openVideo(source(), 5);
        QVERIFY(showsFrame(*player, 5));
        QVERIFY(player->frameText().contains(QStringLiteral("5 / 90")));
        QVERIFY(player->timeText().startsWith(QStringLiteral("00:00.167")));
        player->view()->setFocus();

        struct Key {
            int key;
            Qt::KeyboardModifiers modifiers;
            qint64 expected;
        };
        const Key keys[] = {
            {Qt::Key_Right, Qt::NoModifier, 6},   {Qt::Key_Right, Qt::ShiftModifier, 16},
            {Qt::Key_Left, Qt::NoModifier, 15},   {Qt::Key_Left, Qt::ShiftModifier, 5},
            {Qt::Key_End, Qt::NoModifier, 89},    {Qt::Key_Home, Qt::NoModifier, 0},
            {Qt::Key_Left, Qt::ShiftModifier, 0},
        };
        for (const Key& k : keys) {
            QTest::keyClick(player->view(), Qt::Key(k.key), k.modifiers);
            QVERIFY2(showsFrame(*player, k.expected), qPrintable(QString::number(k.expected)));
            QCOMPARE(player->timeline()->position(), k.expected);
        }

        // Ctrl+G puts the focus in the frame box; typing a number and Enter goes there.
        auto* goTo = player->findChild<QSpinBox*>(QStringLiteral("goToFrame"));
        QVERIFY(goTo);
        QTest::keyClick(player->view(), Qt::Key_G, Qt::ControlModifier);
        QTRY_VERIFY(goTo->hasFocus());
        QTest::keyClicks(goTo, QStringLiteral("42"));
        QTest::keyClick(goTo, Qt::Key_Return);
        QVERIFY(showsFrame(*player, 42));

        // Space plays, K pauses, L/J shuttle.
        player->view()->setFocus();
        QTest::keyClick(player->view(), Qt::Key_Space);
        QVERIFY(player->controller()->isPlaying());
        QTest::keyClick(player->view(), Qt::Key_K);
        QVERIFY(!player->controller()->isPlaying());
        QTest::keyClick(player->view(), Qt::Key_L);
        QCOMPARE(player->controller()->rate(), 1.0);
        QTest::keyClick(player->view(), Qt::Key_L);
        QCOMPARE(player->controller()->rate(), 2.0);
        QTest::keyClick(player->view(), Qt::Key_J);
        QCOMPARE(player->controller()->rate(), -2.0);
        QTest::keyClick(player->view(), Qt::Key_Space);
        QVERIFY(!player->controller()->isPlaying());
        const qint64 paused = player->controller()->position();
        QVERIFY(showsFrame(*player, paused));

        // Zoom keys.
        QTest::keyClick(player->view(), Qt::Key_1);
        QCOMPARE(player->view()->scale(), 1.0);
        QTest::keyClick(player->view(), Qt::Key_F);
        QVERIFY(player->view()->isFit());
    }

    void playbackShowsFramesInOrderToTheEnd()
    {
        ui::VideoPlayer player(false);
        player.resize(640, 420);
        player.show();
        player.openVideo(source(), 0);
        QVERIFY(showsFrame(player, 0));
        std::vector<qint64> shown;
        connect(&player, &ui::VideoPlayer::frameDisplayed, this,
                [&](qint64 frame, double latencyMs) {
                    QVERIFY(latencyMs >= 0);
                    shown.push_back(frame);
                });
        player.controller()->setSpeed(2);
        player.controller()->play();
        QTRY_VERIFY_WITH_TIMEOUT(!player.controller()->isPlaying(), 10000);
        QVERIFY(showsFrame(player, kFrames - 1));
        QVERIFY(shown.size() > 10);
        QVERIFY(std::is_sorted(shown.begin(), shown.end()));
    }

    void trackSelectionSeeksAndHighlights()
    {
        ui::VideoPlayer player(true);
        player.resize(900, 600);
        player.show();
        player.openVideo(source(), 50);
        QVERIFY(showsFrame(player, 50));
        player.setAnnotations(test::simpleAnnotations(kFrames));
        QSignalSpy selected(&player, &ui::VideoPlayer::trackSelected);
        ui::TimelineView* timeline = player.timeline();
        // The track lane is lane 2; its span covers frames 10..89.
        const QRectF row = timeline->rowRect(2, 0);
        QTest::mouseClick(timeline, Qt::LeftButton, {},
                          QPointF(timeline->xOf(40), row.center().y()).toPoint());
        QCOMPARE(selected.count(), 1);
        QCOMPARE(selected.first().at(0).toInt(), 0);
        QCOMPARE(player.highlightedTrack(), 0);
        QVERIFY(showsFrame(player, 10));
        QVERIFY(player.frameText().contains(QStringLiteral("10 / 90")));

        // A click on an empty lane scrubs there instead.
        QTest::mouseClick(
            timeline, Qt::LeftButton, {},
            QPointF(timeline->xOf(70.5), timeline->rowRect(4, 0).center().y()).toPoint());
        QVERIFY(showsFrame(player, 70));
        QCOMPARE(selected.count(), 1);
    }

    void timelineScrubsAVideoWithoutAnnotations()
    {
        // A bare file (no loader): the lanes are empty but span the video, so a drag scrubs.
        ui::VideoPlayer player(true);
        player.resize(900, 600);
        player.show();
        player.openVideo(source(), 0);
        QVERIFY(showsFrame(player, 0));
        ui::TimelineView* timeline = player.timeline();
        QCOMPARE(timeline->lanes().frameCount, kFrames);
        const int y = int(timeline->rowRect(0, 0).center().y());
        const auto at = [&](double frame) { return QPointF(timeline->xOf(frame), y).toPoint(); };
        QTest::mousePress(timeline, Qt::LeftButton, {}, at(20.5));
        QVERIFY(showsFrame(player, 20));
        for (double f : {30.5, 45.5, 61.5}) {
            QMouseEvent move(QEvent::MouseMove, QPointF(at(f)), timeline->mapToGlobal(at(f)),
                             Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
            QApplication::sendEvent(timeline, &move);
        }
        QTest::mouseRelease(timeline, Qt::LeftButton, {}, at(61.5));
        QVERIFY(showsFrame(player, 61));
        QCOMPARE(player.controller()->position(), qint64(61));
    }

    void proxyBuilderWritesAProxyAndCancels()
    {
        ui::ScrubProxyBuilder builder(nullptr, 0); // nice 0: done quickly on a loaded machine
        QSignalSpy finished(&builder, &ui::ScrubProxyBuilder::finished);
        QSignalSpy progress(&builder, &ui::ScrubProxyBuilder::progress);
        const QString file = m_dir.path() + QStringLiteral("/built/pattern.hpscrub");
        builder.start(3, source().path, {}, file);
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 20000);
        QCOMPARE(finished.first().at(0).toULongLong(), quint64(3));
        QVERIFY2(finished.first().at(1).toBool(), qPrintable(finished.first().at(2).toString()));
        QVERIFY(progress.count() > 0);
        QCOMPARE(progress.last().at(1).toDouble(), 1.0);
        QVERIFY(core::ScrubProxy::open(file.toStdString(), m_video, kFrames));

        const QString other = m_dir.path() + QStringLiteral("/built/canceled.hpscrub");
        finished.clear();
        builder.start(4, source().path, {}, other);
        builder.cancel();
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 20000);
        QCOMPARE(finished.first().at(1).toBool(), false);
        QCOMPARE(finished.first().at(2).toString(), QString());
        QVERIFY(!QFile::exists(other));
    }

    void dragShowsExactProxyFramesThenFullQuality()
    {
        ui::VideoSource s = source();
        s.proxyDir = m_dir.path() + QStringLiteral("/proxies");
        {
            auto reader = core::VideoReader::open(m_video);
            core::Feedback feedback;
            core::buildScrubProxy(*reader, core::scrubProxyPath(s.proxyDir.toStdString(), m_video),
                                  core::ScrubProxyOptions{}, feedback);
        }
        ui::VideoPlayer player(true);
        player.resize(900, 600);
        player.show();
        QSignalSpy displayed(&player, &ui::VideoPlayer::frameDisplayed);
        player.openVideo(s, 0);
        QVERIFY(showsFrame(player, 0));
        QTRY_VERIFY_WITH_TIMEOUT(player.hasProxy(), 5000);
        ui::TimelineView* timeline = player.timeline();
        const int y = int(timeline->rowRect(0, 0).center().y());
        const auto at = [&](double frame) { return QPointF(timeline->xOf(frame), y).toPoint(); };
        const auto move = [&](double frame) {
            QMouseEvent event(QEvent::MouseMove, QPointF(at(frame)),
                              timeline->mapToGlobal(at(frame)), Qt::NoButton, Qt::LeftButton,
                              Qt::NoModifier);
            QApplication::sendEvent(timeline, &event);
        };
        // Frames 47 and 23 lie 11 frames after their keyframes: the proxy has them at once.
        QTest::mousePress(timeline, Qt::LeftButton, {}, at(5.5));
        for (double f : {47.5, 23.5}) {
            move(f);
            QTRY_VERIFY_WITH_TIMEOUT(player.displayedFrame() == qint64(f), 5000);
            if (!player.view()->isProxy())
                continue; // the decoder had it cached already
            QCOMPARE(test::patternNumber(player.view()->image()), qint64(f));
            QVERIFY(player.frameText().contains(QString::number(qint64(f))));
        }
        QVERIFY(std::any_of(displayed.begin(), displayed.end(),
                            [](const QList<QVariant>& args) { return args.at(2).toBool(); }));
        // Resting on a proxy frame brings the full-quality one, while the button is still down.
        move(71.5);
        QTRY_VERIFY_WITH_TIMEOUT(player.displayedFrame() == 71 && !player.view()->isProxy(), 5000);
        QCOMPARE(test::patternNumber(player.view()->image()), qint64(71));
        QTRY_VERIFY_WITH_TIMEOUT(displayed.last().at(0).toLongLong() == 71 &&
                                     !displayed.last().at(2).toBool(),
                                 5000); // painted, as full quality
        // Releasing asks for it at once.
        move(35.5);
        QTest::mouseRelease(timeline, Qt::LeftButton, {}, at(35.5));
        QTRY_VERIFY_WITH_TIMEOUT(player.displayedFrame() == 35 && !player.view()->isProxy(), 5000);
        QCOMPARE(test::patternNumber(player.view()->image()), qint64(35));
    }

    /// A proxy built outside the player while it waits (a `handprobe proxies` run or the main
    /// window's proxies job, which hold the proxy's build lock) is picked up without a
    /// restart, and the player's own builder does not build a second copy.
    void proxyBuiltOutsideThePlayerIsUsed()
    {
        ui::VideoSource s = source();
        s.proxyDir = m_dir.path() + QStringLiteral("/outside-proxies");
        const auto file = core::scrubProxyPath(s.proxyDir.toStdString(), m_video);
        const auto lockFile = std::filesystem::path(file) += ".lock";
        std::filesystem::create_directories(file.parent_path());
        const int lock = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        QVERIFY(lock >= 0 && ::flock(lock, LOCK_EX | LOCK_NB) == 0);
        ui::VideoPlayer player(true);
        QSignalSpy status(&player, &ui::VideoPlayer::proxyStatus);
        player.openVideo(s, 0);
        QVERIFY(showsFrame(player, 0));
        QTRY_VERIFY_WITH_TIMEOUT(!status.isEmpty(), 10000); // no proxy: its builder starts
        QVERIFY(!player.hasProxy());
        {
            auto reader = core::VideoReader::open(m_video);
            core::Feedback feedback;
            core::buildScrubProxy(*reader, file, core::ScrubProxyOptions{}, feedback);
        }
        const auto mtime = std::filesystem::last_write_time(file);
        ::unlink(lockFile.c_str());
        ::close(lock);
        QTRY_VERIFY_WITH_TIMEOUT(player.hasProxy(), 20000);
        QCOMPARE(std::filesystem::last_write_time(file), mtime); // not built again
        QVERIFY2(status.last().at(0).toString().contains(QStringLiteral("ready")),
                 qPrintable(status.last().at(0).toString()));
    }

    void damagedProxyIsNotUsed()
    {
        ui::VideoSource s = source();
        s.proxyDir = m_dir.path() + QStringLiteral("/damaged-proxies");
        const auto file = core::scrubProxyPath(s.proxyDir.toStdString(), m_video);
        std::filesystem::create_directories(file.parent_path());
        QFile junk(QString::fromStdString(file.string()));
        QVERIFY(junk.open(QIODevice::WriteOnly));
        junk.write(QByteArray(4096, 'x'));
        junk.close();
        ui::VideoPlayer player(true);
        QSignalSpy status(&player, &ui::VideoPlayer::proxyStatus);
        player.openVideo(s, 0);
        QVERIFY(showsFrame(player, 0));
        // Refused and rebuilt in the background (at nice 19: not waited for here).
        QTRY_VERIFY_WITH_TIMEOUT(!status.isEmpty(), 10000);
        QVERIFY2(status.first().at(0).toString().startsWith(QStringLiteral("Building")),
                 qPrintable(status.first().at(0).toString()));
        QVERIFY(!player.hasProxy());
    }

    void transportCollapsesInANarrowPlayer()
    {
        ui::VideoPlayer player(true);
        player.openVideo(source(), 0);
        player.resize(1400, 600);
        player.show();
        QVERIFY(showsFrame(player, 0));
        auto* bar = player.findChild<ui::CollapsingRow*>(QStringLiteral("transportBar"));
        QVERIFY(bar);
        auto* title = player.findChild<QLabel*>(QStringLiteral("videoTitle"));
        auto* goTo = player.findChild<QSpinBox*>(QStringLiteral("goToFrame"));
        auto* play = player.findChild<QWidget*>(QStringLiteral("playButton"));
        auto* frame = player.findChild<QLabel*>(QStringLiteral("frameLabel"));
        QTRY_VERIFY(title->isVisible() && goTo->isVisible());
        // The player no longer needs the width of every control.
        QVERIFY2(player.minimumSizeHint().width() <= 520,
                 qPrintable(QString::number(player.minimumSizeHint().width())));
        player.resize(player.minimumSizeHint().width(), 600);
        QTRY_VERIFY(bar->isCollapsed(title));
        QVERIFY(bar->isCollapsed(goTo));
        QVERIFY(play->isVisible() && frame->isVisible());
        QVERIFY(play->geometry().right() < frame->geometry().left());
        QVERIFY(frame->geometry().right() <= bar->width());
        player.resize(1400, 600);
        QTRY_VERIFY(!bar->isCollapsed(title));
        QVERIFY(goTo->isVisible());
    }

    void reopeningAnotherVideoDropsStaleFrames()
    {
        const auto other = test::writePatternVideo(test::path(m_dir, "short.mp4"), 20, 128, 96);
        ui::VideoPlayer player(false);
        player.resize(640, 420);
        player.show();
        player.openVideo(source(), 80);
        ui::VideoSource second = source();
        second.videoId = 2;
        second.path = QString::fromStdString(other.string());
        player.openVideo(second, 7); // before the first has shown anything
        QTRY_COMPARE_WITH_TIMEOUT(player.displayedFrame(), qint64(7), 10000);
        QCOMPARE(player.view()->image().size(), QSize(128, 96));
        QCOMPARE(player.meta().info.frameCount, qint64(20));
        QTest::qWait(100);
        QCOMPARE(player.displayedFrame(), qint64(7));
    }
};

QTEST_MAIN(TestVideoPlayer)
#include "tst_videoplayer.moc"
