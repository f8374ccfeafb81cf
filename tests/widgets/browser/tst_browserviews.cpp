// SPDX-License-Identifier: GPL-3.0-or-later
// The two views on a real project: the browser opens a video with its detections, tracks and
// narrations; the track inspector lists the tracks, and selecting one seeks its video to the
// track's first frame, highlights it and shows its stored crops; screenshots of both views.
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/io/hoa.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/sampling.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/narrationrepository.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/timeline/timelineview.h"
#include "widgets/tracks/trackfilmstrip.h"
#include "widgets/tracks/trackloader.h"
#include "widgets/tracks/tracktablemodel.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/videoplayer.h"
#include "widgets/video/videoview.h"
#include "widgets/views/browserview.h"
#include "widgets/views/tracksview.h"

#include "browserfixtures.h"
#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QImage>
#include <QPainter>
#include <QSignalSpy>
#include <QTableView>

using namespace hp;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 90;

/// A strip of `count` 128-pixel crops, crop k filled with (k, 255 - k, 80).
void writeStrip(const fs::path& file, int count)
{
    fs::create_directories(file.parent_path());
    QImage image(128 * count, 128, QImage::Format_RGB32);
    QPainter painter(&image);
    for (int k = 0; k < count; ++k)
        painter.fillRect(QRect(128 * k, 0, 128, 128), QColor(k, 255 - k, 80));
    painter.end();
    QVERIFY(image.save(QString::fromStdString(file.string())));
}

} // namespace

class TestBrowserViews : public QObject {
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    fs::path m_projectFile;
    qint64 m_videoId = 0;
    qint64 m_trackId = 0;
    int m_trackStart = 0;
    int m_samples = 0;

    std::unique_ptr<db::Project> open() const
    {
        return std::make_unique<db::Project>(db::Project::open(m_projectFile));
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        const fs::path video = test::writePatternVideo(test::path(m_dir, "P01_01.mp4"), kFrames);
        m_projectFile = test::path(m_dir, "p.handprobe");
        db::Project project = db::Project::create(m_projectFile);
        db::Connection& c = project.connection();
        const auto annotations = test::simpleAnnotations(kFrames);
        std::vector<core::FrameDetections> frames;
        for (int f = 0; f < kFrames; ++f)
            frames.push_back(annotations->detections.frame(f));
        std::vector<core::ObjectTrack> linked = core::linkObjectTracks(frames);
        QCOMPARE(int(linked.size()), 1);
        std::vector<core::MinedObjectTrack> mined{
            core::mineObjectTrack(linked[0], frames, core::objectSampleRate(30), {})};
        m_trackStart = mined[0].track.entries.front().frame;
        m_samples = int(mined[0].samples.size());
        std::vector<std::vector<core::SegmentStrips>> segments(1);
        for (std::size_t s = 0; s < mined[0].segments.size(); ++s) {
            const core::SampleRange range = mined[0].segments[s];
            core::SegmentStrips strips;
            strips.name = "P01_01_01_0_" + std::to_string(s);
            strips.range = range;
            strips.objectStrip = "strips/test/" + strips.name + ".png";
            strips.handStrip = "strips/test/" + strips.name + "_hand.png";
            writeStrip(project.dataDir() / strips.objectStrip, range.count);
            writeStrip(project.dataDir() / strips.handStrip, range.count);
            segments[0].push_back(strips);
        }
        db::writeTransaction(c, [&] {
            m_videoId = db::VideoRepository(c).add(
                {0, "P01_01", "P01", project.storePath(video), "file", 30, kFrames, 256, 144});
            db::DetectionSource source;
            source.videoId = m_videoId;
            source.format = "epic-hoa";
            source.path = "synthetic";
            source.frameCount = kFrames;
            std::vector<db::DetectionFrameRow> rows;
            for (int f = 0; f < kFrames; ++f)
                rows.push_back({f, int(frames[std::size_t(f)].hands.size()),
                                int(frames[std::size_t(f)].objects.size()),
                                core::encodeDetections(frames[std::size_t(f)])});
            db::DetectionRepository(c).addVideo(source, rows);
            db::MiningRunRecord run;
            run.videoId = m_videoId;
            run.kind = "objects";
            db::TrackRepository(c).replaceObjectTracks(m_videoId, mined, segments, "", run);
            db::NarrationRecord n;
            n.videoId = m_videoId;
            n.narrationId = "P01_01_0";
            n.startFrame = 6;
            n.stopFrame = 40;
            n.narration = "take cup";
            n.verb = "take";
            n.noun = "cup";
            db::NarrationRepository(c).add(n);
        });
        m_trackId = c.queryInt("SELECT id FROM tracks WHERE kind = 'object'");
        QVERIFY(m_trackId > 0);
    }

    void browserOpensTheFirstVideoWithEverythingOnIt()
    {
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session(&jobs, &log);
        ui::BrowserView browser(session);
        browser.resize(1200, 800);
        browser.show();
        session.setProject(open());
        ui::VideoPlayer* player = browser.player();
        QTRY_COMPARE_WITH_TIMEOUT(player->displayedFrame(), qint64(0), 10000);
        QTRY_VERIFY_WITH_TIMEOUT(player->annotations() != nullptr, 10000);
        const auto& a = *player->annotations();
        QCOMPARE(int(a.tracks.size()), 1);
        QCOMPARE(a.tracks[0].trackId, m_trackId);
        QCOMPARE(a.tracks[0].startFrame, m_trackStart);
        QCOMPARE(int(a.tracks[0].samples.size()), m_samples);
        QCOMPARE(int(a.narrations.size()), 1);
        QCOMPARE(a.narrations[0].startFrame, 5); // EPIC frame 6 is index 5
        QCOMPARE(a.detections.frameCount(), qint64(kFrames));
        QCOMPARE(browser.currentVideoId(), m_videoId);
        // The track lane holds the track; the narration lane the narration.
        const ui::TimelineLanes& lanes = player->timeline()->lanes();
        QCOMPARE(int(lanes.lanes[2].rows[0].size()), 1);
        QCOMPARE(int(lanes.lanes[3].rows[0].size()), 1);

        // Opening at a frame with a track highlights it there.
        QVERIFY(browser.openVideo(m_videoId, 40, m_trackId));
        QTRY_COMPARE(player->displayedFrame(), qint64(40));
        QCOMPARE(player->highlightedTrack(), 0);
        QCOMPARE(test::patternNumber(player->view()->image()), qint64(40));
        QVERIFY(!browser.openVideo(12345));
        session.closeProject();
        QCOMPARE(player->displayedFrame(), qint64(-1));
    }

    void trackTableIsReadFromItsCoveringIndexAndSorted()
    {
        // The table's query never reads the tracks' rows (their BLOBs make a 50k-track table
        // 470 MB): SQLite answers it from the covering index tracks_summary.
        db::Connection c = db::Connection::open(m_projectFile, db::Connection::Mode::ReadOnly);
        db::Statement plan = c.prepare(std::string("EXPLAIN QUERY PLAN ") + ui::trackTableQuery());
        QString steps;
        while (plan.step())
            steps += QString::fromStdString(plan.columnText(3)) + QLatin1Char('\n');
        QVERIFY2(steps.contains(QStringLiteral("COVERING INDEX tracks_summary")),
                 qPrintable(steps));
        core::Feedback feedback;
        const ui::TrackTable table =
            ui::loadTrackTable(c, feedback, ui::TrackTableModel::ScoreColumn, Qt::DescendingOrder);
        QCOMPARE(int(table.rows.size()), 1);
        QCOMPARE(table.rows[0].trackId, m_trackId);
        QCOMPARE(table.rows[0].sampleCount, m_samples);
        QCOMPARE(table.sortColumn, int(ui::TrackTableModel::ScoreColumn));
        QCOMPARE(table.sortOrder, Qt::DescendingOrder);
    }

    void trackSelectionSeeksAndShowsCrops()
    {
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session(&jobs, &log);
        ui::TracksView view(session);
        QAbstractItemModelTester modelTester(view.model());
        QAbstractItemModelTester proxyTester(view.proxy());
        view.resize(1400, 900);
        QSignalSpy loaded(&view, &ui::TracksView::tableLoaded);
        QSignalSpy shown(&view, &ui::TracksView::trackShown);
        session.setProject(open());
        QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, 10000);
        QCOMPARE(view.model()->rowCount(), 1);
        const ui::TrackRow& row = view.model()->trackAt(0);
        QCOMPARE(row.trackId, m_trackId);
        QCOMPARE(row.startFrame, m_trackStart);
        QCOMPARE(row.sampleCount, m_samples);
        QVERIFY(row.handSampleCount > 0);

        // Shown, the first track is selected: its video seeks to its first frame.
        view.show();
        QTRY_COMPARE_WITH_TIMEOUT(shown.count(), 1, 10000);
        QCOMPARE(view.selectedTrack(), m_trackId);
        ui::VideoPlayer* player = view.player();
        QTRY_COMPARE_WITH_TIMEOUT(player->displayedFrame(), qint64(m_trackStart), 10000);
        QCOMPARE(test::patternNumber(player->view()->image()), qint64(m_trackStart));
        QCOMPARE(player->highlightedTrack(), 0);
        QVERIFY(player->frameText().contains(QStringLiteral("%1 / 90").arg(m_trackStart)));
        QCOMPARE(view.filmstrip()->sampleCount(), m_samples);
        QTRY_COMPARE(view.filmstrip()->loadedStrips(), 1);

        // A click on a crop shows its frame.
        ui::TrackFilmstrip* strip = view.filmstrip();
        const int tile = strip->tileSize();
        QTest::mouseClick(strip->viewport(), Qt::LeftButton, {}, QPoint(2 * (tile + 4) + 5, 30));
        QTRY_COMPARE(player->displayedFrame(), qint64(m_trackStart + 2 * 6));

        // Filtering it away and selecting it by id brings it back.
        view.proxy()->setMinLength(1000);
        QCOMPARE(view.proxy()->rowCount(), 0);
        QVERIFY(view.selectTrack(m_trackId));
        QCOMPARE(view.proxy()->rowCount(), 1);
        QSignalSpy browse(&view, &ui::TracksView::browseRequested);
        view.table()->setFocus();
        QTest::keyClick(view.table(), Qt::Key_Return);
        QVERIFY(browse.count() >= 1);
        QCOMPARE(browse.last().at(0).toLongLong(), m_videoId);
        QCOMPARE(browse.last().at(2).toLongLong(), m_trackId);
    }

    /// The GUI's open reads a few pages; the background check reads all: a sound copy passes,
    /// a copy damaged in the tracks table's root page (which the open does not read) opens,
    /// then is reported
    /// with one line naming it; closing the project while a check runs cancels it silently.
    void backgroundCheckReportsDamageTheQuickOpenMissed_data()
    {
        QTest::addColumn<bool>("damage");
        QTest::newRow("sound file") << false;
        QTest::newRow("tracks root page overwritten") << true;
    }
    void backgroundCheckReportsDamageTheQuickOpenMissed()
    {
        QFETCH(bool, damage);
        const fs::path copy = test::path(m_dir, damage ? "hurt.handprobe" : "sound.handprobe");
        std::size_t tracksRoot = 0; // the tracks table's root page: the quick open skips it
        {
            db::Connection c = db::Connection::open(m_projectFile, db::Connection::Mode::ReadOnly);
            tracksRoot =
                std::size_t(c.queryInt("SELECT rootpage FROM sqlite_schema WHERE name = 'tracks'"));
        }
        std::string bytes = core::readFile(m_projectFile);
        QVERIFY(tracksRoot > 1 && tracksRoot * 4096 <= bytes.size());
        if (damage)
            std::fill_n(bytes.begin() + std::ptrdiff_t((tracksRoot - 1) * 4096), 4096, char(0x5a));
        core::writeFileAtomic(copy, bytes);
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session(&jobs, &log);
        QSignalSpy checked(&session, &ui::ProjectSession::integrityChecked);
        session.setProject(ui::openProjectOffThread(copy));
        session.startIntegrityCheck();
        QVERIFY(session.isCheckingIntegrity());
        QTRY_COMPARE_WITH_TIMEOUT(checked.count(), 1, 10000);
        QVERIFY(!session.isCheckingIntegrity());
        const QString problem = checked.at(0).at(0).toString();
        if (!damage) {
            QCOMPARE(problem, QString());
        } else {
            QVERIFY2(problem.contains(QStringLiteral("project file is damaged")),
                     qPrintable(problem));
            QVERIFY(problem.startsWith(QString::fromStdString(copy.string()) + ": "));
            QVERIFY(!problem.contains(QLatin1Char('\n')));
        }
        session.startIntegrityCheck();
        session.closeProject();
        QVERIFY(!session.isCheckingIntegrity());
        QTest::qWait(50);
        QCOMPARE(checked.count(), 1);
    }

    void viewsFitA1280By720Window()
    {
        // Beside the project dock and above the jobs dock of a 1280x720 window.
        ui::JobRunner jobs;
        ui::LogModel log;
        ui::ProjectSession session(&jobs, &log);
        ui::BrowserView browser(session);
        ui::TracksView tracks(session);
        QSignalSpy shown(&tracks, &ui::TracksView::trackShown);
        browser.show();
        tracks.show();
        session.setProject(open());
        QTRY_COMPARE_WITH_TIMEOUT(browser.player()->displayedFrame(), qint64(0), 10000);
        QTRY_VERIFY_WITH_TIMEOUT(browser.player()->annotations() != nullptr, 10000);
        QTRY_COMPARE_WITH_TIMEOUT(shown.count(), 1, 10000);
        for (const QWidget* view :
             {static_cast<QWidget*>(&browser), static_cast<QWidget*>(&tracks)}) {
            const QSize minimum = view->minimumSizeHint().expandedTo(view->minimumSize());
            QVERIFY2(minimum.width() <= 1000 && minimum.height() <= 470,
                     qPrintable(QStringLiteral("%1: minimum %2x%3")
                                    .arg(view->metaObject()->className())
                                    .arg(minimum.width())
                                    .arg(minimum.height())));
        }
    }

    void screenshotsOfBothViews_data()
    {
        QTest::addColumn<QString>("view");
        QTest::newRow("browser") << "browser";
        QTest::newRow("tracks") << "tracks";
    }
    void screenshotsOfBothViews()
    {
        QFETCH(QString, view);
        const QString out = m_dir.filePath(view + QStringLiteral(".png"));
        const test::ProcessResult r =
            test::runHandprobe({QStringLiteral("gui"), QStringLiteral("--project"),
                                QString::fromStdString(m_projectFile.string()),
                                QStringLiteral("--view"), view, QStringLiteral("--screenshot"), out,
                                QStringLiteral("--size"), QStringLiteral("1600x1000")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QImage image(out);
        QCOMPARE(image.size(), QSize(1600, 1000));
    }
};

QTEST_MAIN(TestBrowserViews)
#include "tst_browserviews.moc"
