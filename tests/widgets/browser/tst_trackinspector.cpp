// SPDX-License-Identifier: GPL-3.0-or-later
// The track inspector's parts: table model and filter proxy (QAbstractItemModelTester), the
// virtualised filmstrip, the analysis and plots.
#include "core/tracks/sampling.h"
#include "widgets/plots/trackplot.h"
#include "widgets/tracks/trackanalysis.h"
#include "widgets/tracks/trackfilmstrip.h"
#include "widgets/tracks/tracktablemodel.h"
#include "widgets/video/loaderpool.h"

#include "browserfixtures.h"
#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QLabel>
#include <QPainter>
#include <QScrollBar>
#include <QSignalSpy>

#include <stdexcept>

#include <sys/resource.h>
#include <unistd.h>

using namespace hp;

namespace {

/// `videos` videos P01_01.. with `perVideo` tracks each; track t of video v has length
/// 10 + (t * 7 + v) % 90, a hand on every third track, and a score unless t % 10 == 9.
ui::TrackTable makeTable(int videos, int perVideo)
{
    ui::TrackTable table;
    for (int v = 0; v < videos; ++v) {
        // Codes listed in reverse, so sorting by video is not the load order.
        table.videoCodes.push_back(QStringLiteral("P%1_%2")
                                       .arg(v / 10 + 1, 2, 10, QLatin1Char('0'))
                                       .arg(v % 10 + 1, 2, 10, QLatin1Char('0')));
        table.videoIds.push_back(1000 - v);
    }
    std::int64_t id = 1;
    for (int v = videos - 1; v >= 0; --v)
        for (int t = 0; t < perVideo; ++t) {
            ui::TrackRow r;
            r.trackId = id++;
            r.videoId = table.videoIds[std::size_t(v)];
            r.videoRow = v;
            r.trackIndex = t;
            r.startFrame = t * 50;
            r.length = 10 + (t * 7 + v) % 90;
            r.endFrame = r.startFrame + r.length + 3;
            r.sampleCount = (r.length + 5) / 6;
            r.handSampleCount = t % 3 == 0 ? r.sampleCount / 2 + 1 : 0;
            r.meanScore = t % 10 == 9 ? NAN : 0.5 + 0.001 * t;
            table.rows.push_back(r);
        }
    return table;
}

std::vector<int> column(const QAbstractItemModel& model, int col,
                        int role = ui::TrackTableModel::SortRole)
{
    std::vector<int> out;
    for (int r = 0; r < model.rowCount(); ++r)
        out.push_back(model.index(r, col).data(role).toInt());
    return out;
}

/// A strip image of `count` crops of `side` pixels, crop k filled with colour (k, 255 - k, 80).
QImage stripImage(int count, int side)
{
    QImage image(side * count, side, QImage::Format_RGB32);
    QPainter painter(&image);
    for (int k = 0; k < count; ++k)
        painter.fillRect(QRect(k * side, 0, side, side), QColor(k % 256, 255 - k % 256, 80));
    return image;
}

} // namespace

class TestTrackInspector : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void modelPassesTheTesterAndSortsTyped_data()
    {
        QTest::addColumn<int>("sortColumn");
        QTest::addColumn<int>("order");
        QTest::newRow("length ascending")
            << int(ui::TrackTableModel::LengthColumn) << int(Qt::AscendingOrder);
        QTest::newRow("length descending")
            << int(ui::TrackTableModel::LengthColumn) << int(Qt::DescendingOrder);
        QTest::newRow("start frame")
            << int(ui::TrackTableModel::StartColumn) << int(Qt::AscendingOrder);
        QTest::newRow("hand crops")
            << int(ui::TrackTableModel::HandColumn) << int(Qt::DescendingOrder);
    }
    void modelPassesTheTesterAndSortsTyped()
    {
        QFETCH(int, sortColumn);
        QFETCH(int, order);
        ui::TrackTableModel model;
        ui::TrackFilterProxy proxy;
        proxy.setSourceModel(&model);
        QAbstractItemModelTester modelTester(&model);
        QAbstractItemModelTester proxyTester(&proxy);
        model.setTable(makeTable(5, 40));
        QCOMPARE(model.rowCount(), 200);
        QCOMPARE(model.columnCount(), int(ui::TrackTableModel::ColumnCount));
        // A persistent index follows its row through the sort.
        const QPersistentModelIndex tracked = model.index(17, 0);
        const qint64 trackedId = tracked.data(ui::TrackTableModel::TrackIdRole).toLongLong();
        proxy.sort(sortColumn, Qt::SortOrder(order));
        QCOMPARE(tracked.data(ui::TrackTableModel::TrackIdRole).toLongLong(), trackedId);
        const std::vector<int> values = column(proxy, sortColumn);
        if (order == Qt::AscendingOrder)
            QVERIFY(std::is_sorted(values.begin(), values.end()));
        else
            QVERIFY(std::is_sorted(values.rbegin(), values.rend()));
    }

    void sortByVideoUsesCodesAndUnknownScoresComeFirst()
    {
        ui::TrackTableModel model;
        model.setTable(makeTable(12, 10));
        model.sort(ui::TrackTableModel::VideoColumn);
        QStringList codes;
        for (int r = 0; r < model.rowCount(); ++r)
            codes << model.index(r, 0).data().toString();
        QVERIFY(std::is_sorted(codes.begin(), codes.end()));
        QCOMPARE(codes.first(), QStringLiteral("P01_01"));
        QCOMPARE(model.index(1, ui::TrackTableModel::TrackColumn).data().toString(),
                 QStringLiteral("#1"));
        model.sort(ui::TrackTableModel::ScoreColumn);
        QCOMPARE(model.index(0, ui::TrackTableModel::ScoreColumn).data().toString(),
                 QStringLiteral("–"));
        QCOMPARE(
            model.index(model.rowCount() - 1, ui::TrackTableModel::ScoreColumn).data().toString(),
            QStringLiteral("0.508"));
    }

    void proxyFilters_data()
    {
        QTest::addColumn<qint64>("video");
        QTest::addColumn<int>("minLength");
        QTest::addColumn<bool>("handsOnly");
        QTest::addColumn<QString>("search");
        QTest::addColumn<int>("expected");
        // 4 videos x 30 tracks.
        QTest::newRow("everything") << qint64(0) << 0 << false << "" << 120;
        QTest::newRow("one video") << qint64(999) << 0 << false << "" << 30;
        QTest::newRow("tracks with a hand") << qint64(0) << 0 << true << "" << 40;
        QTest::newRow("video and hand") << qint64(1000) << 0 << true << "" << 10;
        QTest::newRow("search by video code") << qint64(0) << 0 << false << "p01_03" << 30;
        QTest::newRow("search by track number") << qint64(0) << 0 << false << "#7" << 4;
        QTest::newRow("no match") << qint64(0) << 0 << false << "P09" << 0;
    }
    void proxyFilters()
    {
        QFETCH(qint64, video);
        QFETCH(int, minLength);
        QFETCH(bool, handsOnly);
        QFETCH(QString, search);
        QFETCH(int, expected);
        ui::TrackTableModel model;
        ui::TrackFilterProxy proxy;
        proxy.setSourceModel(&model);
        QAbstractItemModelTester tester(&proxy);
        model.setTable(makeTable(4, 30));
        proxy.setVideoFilter(video);
        proxy.setMinLength(minLength);
        proxy.setHandsOnly(handsOnly);
        proxy.setSearchText(search);
        QCOMPARE(proxy.rowCount(), expected);
        for (int r = 0; r < proxy.rowCount(); ++r) {
            if (video)
                QCOMPARE(proxy.index(r, 0).data(ui::TrackTableModel::VideoIdRole).toLongLong(),
                         video);
            if (handsOnly)
                QVERIFY(proxy.index(r, ui::TrackTableModel::HandColumn).data().toInt() > 0);
        }
    }

    void minLengthFilter()
    {
        ui::TrackTableModel model;
        ui::TrackFilterProxy proxy;
        proxy.setSourceModel(&model);
        model.setTable(makeTable(3, 50));
        proxy.setMinLength(60);
        QVERIFY(proxy.rowCount() > 0 && proxy.rowCount() < 150);
        for (int r = 0; r < proxy.rowCount(); ++r)
            QVERIFY(proxy.index(r, ui::TrackTableModel::LengthColumn).data().toInt() >= 60);
    }

    void fiftyThousandRowsStayResponsive()
    {
        // Not a timing test: it checks the sort and filter do typed work on every row.
        ui::TrackTableModel model;
        ui::TrackFilterProxy proxy;
        proxy.setSourceModel(&model);
        model.setTable(makeTable(100, 500));
        QCOMPARE(proxy.rowCount(), 50000);
        proxy.sort(ui::TrackTableModel::LengthColumn, Qt::DescendingOrder);
        QCOMPARE(proxy.index(0, ui::TrackTableModel::LengthColumn).data().toInt(), 99);
        proxy.setHandsOnly(true);
        QVERIFY(proxy.rowCount() > 16000 && proxy.rowCount() < 17000);
        QVERIFY(model.rowOfTrack(50000) >= 0);
        QVERIFY(model.rowOfTrack(50001) < 0);
    }

    void aTableSortedOnTheLoaderIsInstalledWithoutASort()
    {
        // The loader sorts; the model then takes the rows as they are and a sort by the same
        // column and order is a no-op (no layout change on the GUI thread).
        ui::TrackTable table = makeTable(6, 30);
        const std::vector<int> moved =
            ui::sortTrackRows(table, ui::TrackTableModel::LengthColumn, Qt::DescendingOrder);
        QCOMPARE(int(moved.size()), 180);
        QCOMPARE(table.sortColumn, int(ui::TrackTableModel::LengthColumn));
        QCOMPARE(table.sortOrder, Qt::DescendingOrder);
        ui::TrackTableModel model;
        ui::TrackFilterProxy proxy;
        proxy.setSourceModel(&model);
        QAbstractItemModelTester tester(&proxy);
        model.setTable(table);
        const std::vector<int> lengths = column(model, ui::TrackTableModel::LengthColumn);
        QVERIFY(std::is_sorted(lengths.rbegin(), lengths.rend()));
        // The same rows as the model's own sort gives.
        ui::TrackTableModel reference;
        reference.setTable(makeTable(6, 30));
        reference.sort(ui::TrackTableModel::LengthColumn, Qt::DescendingOrder);
        for (int r = 0; r < model.rowCount(); ++r)
            QCOMPARE(model.trackAt(r).trackId, reference.trackAt(r).trackId);
        QSignalSpy layout(&model, &QAbstractItemModel::layoutChanged);
        proxy.sort(ui::TrackTableModel::LengthColumn, Qt::DescendingOrder);
        QCOMPARE(layout.count(), 0);
        proxy.sort(ui::TrackTableModel::LengthColumn, Qt::AscendingOrder);
        QCOMPARE(layout.count(), 1);
        QCOMPARE(model.index(0, ui::TrackTableModel::LengthColumn).data().toInt(), 10);
        // A column outside the model changes nothing.
        QVERIFY(
            ui::sortTrackRows(table, ui::TrackTableModel::ColumnCount, Qt::AscendingOrder).empty());
        QCOMPARE(table.sortColumn, int(ui::TrackTableModel::LengthColumn));
    }

    void loadsRunBelowTheGuiThreadsPriority()
    {
        const int gui = ::getpriority(PRIO_PROCESS, id_t(::gettid()));
        const int loader =
            ui::runLoader([] { return ::getpriority(PRIO_PROCESS, id_t(::gettid())); }).result();
        QCOMPARE(loader, std::max(gui, ui::kLoaderNice));
        QCOMPARE(::getpriority(PRIO_PROCESS, id_t(::gettid())), gui); // the caller's is its own
        // What the task throws reaches the caller as itself, message included.
        const QFuture<int> failed =
            ui::runLoader([]() -> int { throw std::runtime_error("no such table: tracks"); });
        try {
            ui::loaderResult(failed);
            QFAIL("no exception");
        } catch (const std::runtime_error& e) {
            QCOMPARE(QString::fromUtf8(e.what()), QStringLiteral("no such table: tracks"));
        }
    }

    void filmstripIsVirtualisedAndShowsHandsUnderObjects()
    {
        constexpr int kSamples = 256;
        std::vector<ui::FilmstripSample> samples;
        for (int k = 0; k < kSamples; ++k) {
            ui::FilmstripSample s;
            s.frame = 100 + 6 * k;
            s.object = {{0.1, 0.2, 0.3, 0.4}, 0.7f};
            if (k % 2 == 0)
                s.hand = test::hand({0.2, 0.3, 0.4, 0.5}, core::HandSide::Right,
                                    core::HandState::PortableObject, 0.95f);
            samples.push_back(s);
        }
        ui::TrackFilmstrip strip;
        strip.resize(900, 300);
        strip.show();
        QSignalSpy loaded(&strip, &ui::TrackFilmstrip::stripsLoaded);
        // Two segments (two strip pairs), as the mining cuts a long track.
        strip.setTrack(samples, {{QString(), QString(), 0, 200}, {QString(), QString(), 200, 56}});
        strip.setStripImages(0, stripImage(200, 128), stripImage(200, 128));
        strip.setStripImages(1, stripImage(56, 128), stripImage(56, 128));
        QVERIFY(loaded.count() >= 1);
        QCOMPARE(strip.loadedStrips(), 2);
        const int tile = strip.tileSize();
        QVERIFY(tile >= 40 && tile <= 128);

        QImage image = strip.viewport()->grab().toImage();
        auto [first, last] = strip.lastPaintedRange();
        QCOMPARE(first, 0);
        QVERIFY2(last - first < 25, qPrintable(QString::number(last - first)));
        // Tile 3: the object crop is crop 3's colour; no hand, so its hand tile is blank.
        const int pitch = tile + 4;
        const QPoint object3(3 * pitch + tile / 2, 14 + tile / 2);
        const QPoint hand3(3 * pitch + tile / 2, 14 + tile + 4 + tile / 2);
        const QPoint hand2(2 * pitch + tile / 2, 14 + tile + 4 + tile / 2);
        QVERIFY(qAbs(qRed(image.pixel(object3)) - 3) <= 2);
        QVERIFY(qAbs(qGreen(image.pixel(object3)) - 252) <= 2);
        QVERIFY(qGreen(image.pixel(hand3)) < 40);
        QVERIFY(qAbs(qGreen(image.pixel(hand2)) - 253) <= 2);

        // Scrolled to the end: only the last tiles are drawn, from the second strip.
        strip.ensureVisible(kSamples - 1);
        image = strip.viewport()->grab().toImage();
        std::tie(first, last) = strip.lastPaintedRange();
        QCOMPARE(last, kSamples);
        QVERIFY(first > 200);
        const int scroll = strip.horizontalScrollBar()->value();
        const QPoint object250(250 * pitch - scroll + tile / 2, 14 + tile / 2);
        QVERIFY(qAbs(qRed(image.pixel(object250)) - 50) <= 2); // crop 50 of strip 2

        QCOMPARE(strip.sampleAt(QPoint(250 * pitch - scroll + 3, 20)), 250);
        QCOMPARE(strip.sampleAt(QPoint(250 * pitch - scroll + tile + 1, 20)), -1);
        QSignalSpy activated(&strip, &ui::TrackFilmstrip::sampleActivated);
        QTest::mouseClick(strip.viewport(), Qt::LeftButton, {},
                          QPoint(250 * pitch - scroll + 5, 30));
        QCOMPARE(activated.count(), 1);
        QCOMPARE(activated.first().at(1).toInt(), 100 + 6 * 250);

        strip.setCurrentFrame(100 + 6 * 10 + 3);
        QCOMPARE(strip.currentSample(), 10);
        strip.setCurrentFrame(50);
        QCOMPARE(strip.currentSample(), -1);
    }

    /// A track without stored crops: the message sits on the blank tiles' row, clear of the
    /// frame labels (it used to be drawn at the top right, over them), and the labels show.
    void filmstripMessageLeavesTheFrameLabelsFree_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("tracks view at 1280x720") << QSize(780, 150);
        QTest::newRow("narrow") << QSize(320, 120);
    }
    void filmstripMessageLeavesTheFrameLabelsFree()
    {
        QFETCH(QSize, size);
        std::vector<ui::FilmstripSample> samples(20);
        for (int k = 0; k < 20; ++k)
            samples[std::size_t(k)].frame = 1000 + 6 * k;
        ui::TrackFilmstrip strip;
        strip.resize(size);
        strip.show();
        QVERIFY(QTest::qWaitForWindowExposed(&strip));
        const QString message = QStringLiteral("No crops stored for this track (mined with "
                                               "--no-crops?)");
        strip.setTrack(samples, {}, message);
        const QRect box = strip.messageRect();
        QVERIFY(!box.isEmpty());
        QVERIFY(!box.intersects(strip.labelRow()));
        QVERIFY(strip.viewport()->rect().contains(box));
        // The label row still carries the first frame number's light text at the left.
        const QImage image = strip.viewport()->grab().toImage();
        int light = 0;
        for (int y = 0; y < strip.labelRow().height(); ++y)
            for (int x = 0; x < 30; ++x)
                light += qGray(image.pixel(x, y)) > 110;
        QVERIFY2(light > 5, qPrintable(QString::number(light)));
        strip.setTrack(samples, {});
        QVERIFY(strip.messageRect().isEmpty());
    }

    void analysisFollowsTheMiningSteps()
    {
        const auto a = test::simpleAnnotations(100);
        const ui::TrackSpan& track = a->tracks[0];
        const ui::TrackAnalysis analysis = ui::analyseTrack(track, a->detections, 59.94);
        QCOMPARE(int(analysis.entryFrames.size()), 90);
        QCOMPARE(analysis.entryFrames.front(), 10);
        QCOMPARE(analysis.mined.sampleRate, 6);
        QCOMPARE(int(analysis.mined.samples.size()), int(core::samplePositions(90, 6).size()));
        QCOMPARE(analysis.mined.samples[1].frame, 16);
        // Both hands map to the one object up to frame 19: the side counters tie, so the
        // reference's rule picks RIGHT; afterwards only the left hand is there.
        for (const core::ObjectTrackSample& s : analysis.mined.samples) {
            QVERIFY(s.hand.has_value());
            QCOMPARE(s.hand->side, s.frame < 20 ? core::HandSide::Right : core::HandSide::Left);
        }
        // A constant box: the square is 1.2 x the larger side in 456x256 pixels.
        const core::Box& q = analysis.objectSquares[40];
        const double side = 1.2 * std::max(0.2 * 456, 0.3 * 256);
        QVERIFY2(
            std::abs(q.width() * 456 - side) < 1e-3,
            qPrintable(QStringLiteral("width %1 px, expected %2").arg(q.width() * 456).arg(side)));
        QVERIFY2(std::abs(q.height() * 256 - side) < 1e-3,
                 qPrintable(
                     QStringLiteral("height %1 px, expected %2").arg(q.height() * 256).arg(side)));

        const ui::TrackPlotSeries series = ui::trackPlotSeries(analysis);
        QCOMPARE(series.frames.size(), 90);
        QVERIFY(std::abs(series.rawWidth[0] - 0.2 * 456) < 1e-3);
        QVERIFY(std::abs(series.medianHeight[50] - 0.3 * 256) < 1e-3);
        QVERIFY(std::abs(series.squareSide[20] - side) < 1e-3);
        QCOMPARE(series.handFrames.size(), 15);
        // Sample 2 (frame 22), left hand: centre (0.2, 0.6), object centre (0.45, 0.6), sizes
        // 0.2x0.4 vs 0.2x0.3.
        QCOMPARE(series.handFrames[2], 22.0);
        QVERIFY(std::abs(series.motion[0][2] - 0.25 / 0.2) < 1e-5);
        QVERIFY(std::abs(series.motion[1][2]) < 1e-6);
        QVERIFY(std::abs(series.motion[2][2] - 1.0) < 1e-5);
        QVERIFY(std::abs(series.motion[3][2] - 0.4 / 0.3) < 1e-5);

        ui::TrackPlot plot;
        plot.resize(600, 400);
        plot.setSeries(series);
        QCOMPARE(plot.graphCounts(), std::make_pair(5, 4));
        QCOMPARE(plot.sizePointCount(), 90);
        // The legends get all the room they need, inside the widget, at the inspector's
        // smallest size for the plots.
        plot.resize(420, 220);
        plot.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plot));
        const auto [sizeLegend, motionLegend] = plot.legends();
        QVERIFY(sizeLegend->text().contains(QStringLiteral("dilated square")));
        QVERIFY(motionLegend->text().contains(QStringLiteral("H_h / H_o")));
        for (const QLabel* legend : {sizeLegend, motionLegend}) {
            QVERIFY(plot.rect().contains(legend->geometry()));
            QVERIFY(legend->width() >= legend->sizeHint().width());
            QVERIFY(legend->height() >= legend->sizeHint().height());
        }
        plot.clear();
        QCOMPARE(plot.sizePointCount(), 0);
    }

    void analysisSkipsEntriesWithoutDetections()
    {
        const auto a = test::simpleAnnotations(40);
        ui::TrackSpan broken = a->tracks[0];
        broken.entries.push_back({500, 0}); // past the stored frames
        broken.entries.push_back({15, 4});  // no such object
        const ui::TrackAnalysis analysis = ui::analyseTrack(broken, a->detections, 50);
        QCOMPARE(int(analysis.entryFrames.size()), 30);
        QCOMPARE(analysis.mined.sampleRate, 5);
    }
};

QTEST_MAIN(TestTrackInspector)
#include "tst_trackinspector.moc"
