// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/objecttracker.h"

#include "testsupport.h"
#include "trackfixtures.h"

using namespace hp::core;
using hp::test::append;
using hp::test::frame;
using hp::test::object;
using hp::test::repeat;

namespace {

const ObjectDetection kA = object(0.1, 0.1, 0.3, 0.3);
const ObjectDetection kB = object(0.6, 0.6, 0.8, 0.9);

ObjectTrackerOptions withQuirks(const Quirks& quirks)
{
    ObjectTrackerOptions o;
    o.quirks = quirks;
    return o;
}

/// The frames of a track's entries.
std::vector<int> framesOf(const ObjectTrack& t)
{
    std::vector<int> f;
    for (const TrackEntry& e : t.entries)
        f.push_back(e.frame);
    return f;
}

} // namespace

class TestObjectTracker : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void emptyInputs()
    {
        QVERIFY(linkObjectTracks({}).empty());
        // Frames without objects, and frames with only unconfident ones, give nothing.
        QVERIFY(linkObjectTracks(repeat(50, {})).empty());
        QVERIFY(linkObjectTracks(repeat(50, {object(0.1, 0.1, 0.2, 0.2, 0.15f)})).empty());
    }

    void minimumLengthIsStrict_data()
    {
        QTest::addColumn<int>("frames");
        QTest::addColumn<int>("tracks");
        QTest::newRow("32 entries are dropped") << 32 << 0;
        QTest::newRow("33 entries are kept") << 33 << 1;
    }
    void minimumLengthIsStrict()
    {
        QFETCH(int, frames);
        QFETCH(int, tracks);
        const auto result = linkObjectTracks(repeat(frames, {kA}));
        QCOMPARE(int(result.size()), tracks);
        if (tracks) {
            QCOMPARE(int(result[0].entries.size()), frames);
            QCOMPARE(result[0].entries.back(), (TrackEntry{frames - 1, 0}));
        }
    }

    void eightMissesInARowKeepATrackNineCloseIt_data()
    {
        QTest::addColumn<int>("gap");
        QTest::addColumn<int>("tracks");
        QTest::newRow("gap of 8 frames: one track") << 8 << 1;
        QTest::newRow("gap of 9 frames: closed, a new one starts") << 9 << 2;
    }
    void eightMissesInARowKeepATrackNineCloseIt()
    {
        QFETCH(int, gap);
        QFETCH(int, tracks);
        for (const Quirks& q : {Quirks::reference(), Quirks::fixed()}) {
            auto frames = repeat(40, {kA});
            append(frames, repeat(gap, {}));
            append(frames, repeat(40, {kA}));
            const auto result = linkObjectTracks(frames, withQuirks(q));
            QCOMPARE(int(result.size()), tracks);
            QCOMPARE(result[0].missCount, tracks == 1 ? gap : 9);
        }
    }

    // The reference's buffer counts every miss: 9 isolated misses close a track even though
    // it never misses two frames in a row. Fixed, the buffer resets on each match.
    void scatteredMissesCloseOnlyWithTheQuirk()
    {
        auto frames = repeat(40, {kA});
        for (int k = 0; k < 20; ++k) {
            frames.push_back(frame({}));
            frames.push_back(frame({kA}));
        }
        // The 9th miss is at frame 40 + 2*8 = 56, so the track ends with the match at 55.
        const auto ref = linkObjectTracks(frames, withQuirks(Quirks::reference()));
        QCOMPARE(int(ref.size()), 1);
        QCOMPARE(ref[0].entries.back().frame, 55);
        QCOMPARE(ref[0].missCount, 9);
        QCOMPARE(int(ref[0].entries.size()), 48);
        // The object goes on from frame 57 as a new, too short track (12 entries).

        const auto fixed = linkObjectTracks(frames, withQuirks(Quirks::fixed()));
        QCOMPARE(int(fixed.size()), 1);
        QCOMPARE(fixed[0].entries.back().frame, 79);
        QCOMPARE(fixed[0].missCount, 20);
        QCOMPARE(int(fixed[0].entries.size()), 60);
    }

    void thresholdsAreStrict_data()
    {
        QTest::addColumn<float>("score");
        QTest::addColumn<bool>("starts");
        QTest::newRow("score 0.25 is confident") << 0.25f << true;
        // 0.2f is 0.2000000030 in double, as in the reference's Python floats: above 0.2.
        QTest::newRow("score 0.2f is just above 0.2") << 0.2f << true;
        QTest::newRow("score 0.1999f is not") << 0.1999f << false;
    }
    void thresholdsAreStrict()
    {
        QFETCH(float, score);
        QFETCH(bool, starts);
        const auto result = linkObjectTracks(repeat(40, {object(0.1, 0.1, 0.3, 0.3, score)}));
        QCOMPARE(result.size() == 1, starts);
    }

    void iouMustExceedTheThreshold()
    {
        const ObjectDetection a = object(0.0, 0.0, 0.5, 1.0);
        const ObjectDetection b = object(0.0, 0.0, 0.2, 1.0);
        ObjectTrackerOptions exact;
        exact.iouThreshold = iou(a.box, b.box); // the pair sits exactly on the threshold
        ObjectTrackerOptions below = exact;
        below.iouThreshold = std::nextafter(exact.iouThreshold, 0.0);
        auto frames = repeat(40, {a});
        append(frames, repeat(40, {b}));
        // On the threshold the track cannot follow a -> b: two tracks. Just below: one.
        QCOMPARE(int(linkObjectTracks(frames, exact).size()), 2);
        QCOMPARE(int(linkObjectTracks(frames, below).size()), 1);
    }

    void defaultIouThreshold()
    {
        // IoU 0.45 links, 0.35 does not (0.4 is the reference's IOU_THRESH).
        const ObjectDetection base = object(0.0, 0.0, 0.4, 0.5);
        auto linked = repeat(40, {base});
        append(linked, repeat(40, {object(0.0, 0.0, 0.4 * 0.45, 0.5)}));
        QCOMPARE(int(linkObjectTracks(linked).size()), 1);
        auto broken = repeat(40, {base});
        append(broken, repeat(40, {object(0.0, 0.0, 0.4 * 0.35, 0.5)}));
        QCOMPARE(int(linkObjectTracks(broken).size()), 2);
    }

    void lowScoreObjectsNeverMatch()
    {
        // A weak detection on the same box keeps missing: it costs 0 and cannot pass IoU > 0.4.
        auto frames = repeat(40, {kA});
        append(frames, repeat(12, {object(0.1, 0.1, 0.3, 0.3, 0.1f)}));
        const auto result = linkObjectTracks(frames);
        QCOMPARE(int(result.size()), 1);
        QCOMPARE(result[0].missCount, 9);
        QCOMPARE(int(result[0].entries.size()), 40);
    }

    void assignmentIsOptimalNotGreedy()
    {
        // Greedy best-IoU-first would pair P with o1 (0.905) and Q with o2 (0.43): sum 1.33.
        // The assignment pairs P with o2 (0.739) and Q with o1 (0.667): sum 1.41.
        const ObjectDetection p = object(0.30, 0.10, 0.70, 0.50);
        const ObjectDetection q = object(0.20, 0.10, 0.60, 0.50);
        const ObjectDetection o1 = object(0.28, 0.10, 0.68, 0.50);
        const ObjectDetection o2 = object(0.36, 0.10, 0.76, 0.50);
        QVERIFY(iou(p.box, o1.box) > iou(p.box, o2.box));
        QVERIFY(iou(p.box, o2.box) + iou(q.box, o1.box) > iou(p.box, o1.box) + iou(q.box, o2.box));
        std::vector<hp::core::FrameDetections> frames = repeat(35, {p, q});
        append(frames, repeat(1, {o1, o2}));
        ObjectTracker tracker;
        for (const auto& f : frames)
            tracker.addFrame(f.objects);
        const auto result = tracker.finish();
        QCOMPARE(int(result.size()), 2);
        for (const ObjectTrack& t : result)
            QCOMPARE(int(t.entries.size()), 36);
        QCOMPARE(result[0].entries.back(), (TrackEntry{35, 1})); // P took o2
        QCOMPARE(result[1].entries.back(), (TrackEntry{35, 0})); // Q took o1
    }

    void numberedInCompletionOrder()
    {
        // A ends first (closed at frame 49), B survives to the end, C starts later and ends
        // before B closes: closed tracks first in closing order, survivors in list order.
        std::vector<hp::core::FrameDetections> frames;
        const ObjectDetection c = object(0.5, 0.1, 0.7, 0.3);
        for (int f = 0; f < 120; ++f) {
            std::vector<ObjectDetection> objs;
            if (f < 40)
                objs.push_back(kA);
            objs.push_back(kB);
            if (f >= 50 && f < 90)
                objs.push_back(c);
            frames.push_back(frame(objs));
        }
        const auto result = linkObjectTracks(frames);
        QCOMPARE(int(result.size()), 3);
        QCOMPARE(result[0].entries.front().frame, 0); // A
        QCOMPARE(result[0].entries.back().frame, 39);
        QCOMPARE(result[1].entries.front().frame, 50);        // C
        QCOMPARE(result[2].entries.size(), std::size_t(120)); // B, the survivor
        for (int k = 0; k < 3; ++k)
            QCOMPARE(result[k].index, k);
        // Object indices follow each frame's list (B is index 0 once A is gone).
        QCOMPARE(result[2].entries[39].object, 1);
        QCOMPARE(result[2].entries[40].object, 0);
        QCOMPARE(result[0].last, kA);
    }

    void streamingEqualsBatchAndResets()
    {
        auto frames = repeat(40, {kA, kB});
        ObjectTracker tracker;
        for (const auto& f : frames)
            tracker.addFrame(f.objects);
        QCOMPARE(tracker.framesAdded(), 40);
        QCOMPARE(tracker.activeCount(), 2);
        const auto first = tracker.finish();
        QCOMPARE(tracker.framesAdded(), 0);
        for (const auto& f : frames)
            tracker.addFrame(f.objects);
        const auto second = tracker.finish();
        QCOMPARE(first.size(), second.size());
        QCOMPARE(framesOf(first[1]), framesOf(second[1]));
    }
};

QTEST_GUILESS_MAIN(TestObjectTracker)
#include "tst_objecttracker.moc"
