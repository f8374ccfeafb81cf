// SPDX-License-Identifier: GPL-3.0-or-later
// Timeline lanes: span lists, row packing, hit tests and scrubbing, and culling on an hour.
#include "widgets/timeline/timelinelanes.h"
#include "widgets/timeline/timelineview.h"

#include "browserfixtures.h"
#include "testsupport.h"

#include <QSignalSpy>

using namespace hp;

namespace {

ui::LaneSpan span(int start, int end, int value = 0, int ref = -1)
{
    return {start, end, value, ref};
}

QString describe(const std::vector<std::vector<ui::LaneSpan>>& rows)
{
    QStringList out;
    for (const auto& row : rows) {
        QStringList spans;
        for (const ui::LaneSpan& s : row)
            spans << QStringLiteral("%1-%2").arg(s.start).arg(s.end);
        out << spans.join(QLatin1Char(' '));
    }
    return out.join(QStringLiteral(" | "));
}

/// An hour at 60 fps where the left hand changes state every 3 frames and a track starts
/// every 200 frames.
std::shared_ptr<ui::VideoAnnotations> hourOfAnnotations()
{
    constexpr int kFrames = 60 * 60 * 60;
    auto a = std::make_shared<ui::VideoAnnotations>();
    for (int f = 0; f < kFrames; ++f) {
        core::FrameDetections d;
        d.hands.push_back(test::hand({0.1, 0.1, 0.2, 0.2}, core::HandSide::Left,
                                     core::HandState((f / 3) % 5), 0.9f));
        a->detections.add(f, d);
    }
    for (int t = 0; t * 200 + 150 < kFrames; ++t) {
        ui::TrackSpan track;
        track.trackIndex = t;
        track.startFrame = t * 200;
        track.endFrame = t * 200 + 150;
        a->tracks.push_back(track);
    }
    a->finish();
    return a;
}

} // namespace

class TestTimeline : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void contactSpansFollowTheBestHandOfASide()
    {
        const auto a = test::simpleAnnotations(30);
        const auto left = ui::contactSpans(*a, 0, 0.2);
        QCOMPARE(int(left.size()), 1);
        QCOMPARE(left[0].start, 10);
        QCOMPARE(left[0].end, 30);
        QCOMPARE(left[0].value, int(core::HandState::PortableObject));
        const auto right = ui::contactSpans(*a, 1, 0.2);
        QCOMPARE(int(right.size()), 1);
        QCOMPARE(right[0].end, 20);
        QCOMPARE(right[0].value, int(core::HandState::NoContact));
        QVERIFY(ui::contactSpans(*a, 1, 0.5).empty()); // the right hand scores 0.3
    }

    void packRowsAvoidsOverlaps_data()
    {
        QTest::addColumn<QList<QPoint>>("spans");
        QTest::addColumn<int>("maxRows");
        QTest::addColumn<QString>("expected");
        QTest::newRow("disjoint stay in one row")
            << QList<QPoint>{{0, 10}, {10, 20}, {30, 40}} << 3 << "0-10 10-20 30-40";
        QTest::newRow("overlaps open rows") << QList<QPoint>{{0, 10}, {5, 15}, {8, 12}, {12, 20}}
                                            << 3 << "0-10 12-20 | 5-15 | 8-12";
        QTest::newRow("full rows clip the overflow")
            << QList<QPoint>{{0, 10}, {2, 20}, {4, 30}} << 2 << "0-10 10-30 | 2-20";
        QTest::newRow("an overflow that vanishes is dropped")
            << QList<QPoint>{{0, 10}, {0, 10}, {0, 10}} << 2 << "0-10 | 0-10";
    }
    void packRowsAvoidsOverlaps()
    {
        QFETCH(QList<QPoint>, spans);
        QFETCH(int, maxRows);
        QFETCH(QString, expected);
        std::vector<ui::LaneSpan> in;
        for (const QPoint& p : spans)
            in.push_back(span(p.x(), p.y()));
        const auto rows = ui::packRows(in, maxRows);
        QCOMPARE(describe(rows), expected);
        for (const auto& row : rows)
            for (std::size_t i = 1; i < row.size(); ++i)
                QVERIFY(row[i - 1].end <= row[i].start);
    }

    void lanesOfAVideo()
    {
        const auto a = test::simpleAnnotations(30);
        const ui::TimelineLanes lanes = ui::buildLanes(*a, 30, 0.2);
        QCOMPARE(int(lanes.lanes.size()), 5);
        QCOMPARE(lanes.lanes[2].kind, ui::TimelineLane::Kind::Tracks);
        QCOMPARE(lanes.lanes[2].rows[0][0].value, 3);
        QCOMPARE(lanes.lanes[2].rows[0][0].end, 30);
        QCOMPARE(lanes.lanes[3].rows[0][0].start, 5);
        QCOMPARE(lanes.lanes[3].rows[0][0].end, 26);
        QCOMPARE(lanes.lanes[4].rows[0][0].start, 12);
        const ui::LaneSpan* hit = lanes.lanes[0].spanAt(0, 15.5);
        QVERIFY(hit);
        QCOMPARE(hit->start, 10);
        QVERIFY(!lanes.lanes[0].spanAt(0, 5));
    }

    void clicksSelectTracksAndDragsScrub()
    {
        const auto a = test::simpleAnnotations(100);
        ui::TimelineView view;
        view.resize(800, view.sizeHint().height());
        view.setLanes(ui::buildLanes(*a, 100, 0.2), 30, a);
        view.show();
        QSignalSpy track(&view, &ui::TimelineView::trackClicked);
        QSignalSpy seek(&view, &ui::TimelineView::seekRequested);
        QSignalSpy started(&view, &ui::TimelineView::scrubStarted);
        QSignalSpy finished(&view, &ui::TimelineView::scrubFinished);

        const double trackY = view.rowRect(2, 0).center().y();
        QTest::mouseClick(&view, Qt::LeftButton, {}, QPoint(int(view.xOf(50)), int(trackY)));
        QCOMPARE(track.count(), 1);
        QCOMPARE(track.first().at(0).toInt(), 0);
        QCOMPARE(view.selectedTrack(), 0);
        QCOMPARE(seek.count(), 0);

        // Before the track starts, the same row scrubs.
        const int y = int(view.rowRect(0, 0).center().y());
        QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(int(view.xOf(3.5)), y));
        QTest::mouseMove(&view, QPoint(int(view.xOf(20.5)), y));
        QTest::mouseMove(&view, QPoint(int(view.xOf(60.5)), y));
        QTest::mouseRelease(&view, Qt::LeftButton, {}, QPoint(int(view.xOf(60.5)), y));
        QCOMPARE(started.count(), 1);
        QCOMPARE(finished.count(), 1);
        QVERIFY(seek.count() >= 2);
        QCOMPARE(seek.first().at(0).toLongLong(), qint64(3));
        QCOMPARE(seek.last().at(0).toLongLong(), qint64(60));
    }

    void zoomIsBoundedAndKeepsTheAnchor()
    {
        const auto a = test::simpleAnnotations(1000);
        ui::TimelineView view;
        view.resize(900, view.sizeHint().height());
        view.setLanes(ui::buildLanes(*a, 1000, 0.2), 30, a);
        QCOMPARE(view.visibleFrames(), 1000.0);
        const double x = view.xOf(400);
        view.zoomBy(4, x);
        QCOMPARE(view.visibleFrames(), 250.0);
        QVERIFY(std::abs(view.xOf(400) - x) < 1e-6);
        view.zoomBy(1e9, x);
        // Down to single frames, ~24 pixels each.
        QVERIFY(view.visibleFrames() >= 20 && view.visibleFrames() <= 50);
        QCOMPARE(view.frameAt(x), qint64(400));
        view.zoomBy(1e-9, x);
        QCOMPARE(view.visibleFrames(), 1000.0);
        QCOMPARE(view.visibleStart(), 0.0);
    }

    void anHourDrawsOnlyWhatIsVisible()
    {
        const auto a = hourOfAnnotations();
        const int frames = int(a->detections.frameCount());
        ui::TimelineLanes lanes = ui::buildLanes(*a, frames, 0.2);
        QVERIFY(lanes.lanes[0].rows[0].size() > 70000);
        ui::TimelineView view;
        view.resize(1000, view.sizeHint().height());
        view.setLanes(std::move(lanes), 60, a);
        // Whole hour: sub-pixel spans collapse to about one per pixel column and row.
        QImage image(view.size(), QImage::Format_RGB32);
        view.render(&image);
        const int columns = 1000;
        QVERIFY2(view.lastPaintedSpans() <= 4 * columns,
                 qPrintable(QString::number(view.lastPaintedSpans())));
        QVERIFY(view.lastPaintedSpans() > 100);
        // Ten seconds in the middle: only those spans.
        view.setVisibleRange(100000, 600);
        view.render(&image);
        QVERIFY2(view.lastPaintedSpans() <= 600 / 3 + 10,
                 qPrintable(QString::number(view.lastPaintedSpans())));
    }
};

QTEST_MAIN(TestTimeline)
#include "tst_timeline.moc"
