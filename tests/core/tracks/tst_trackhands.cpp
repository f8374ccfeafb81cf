// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/tracks/association.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/trackhands.h"

#include "detectionsynth.h"
#include "testsupport.h"
#include "trackfixtures.h"

#include <algorithm>

using namespace hp::core;
using hp::test::frame;
using hp::test::hand;
using hp::test::object;

namespace {

constexpr HandSide L = HandSide::Left;
constexpr HandSide R = HandSide::Right;

// Object 0 at the left of the frame, object 1 at the right.
const ObjectDetection kLeftObject = object(0.10, 0.40, 0.30, 0.60);
const ObjectDetection kRightObject = object(0.70, 0.40, 0.90, 0.60);

/// A hand below the frame centre whose offset points at object 0 or 1.
HandDetection touching(HandSide side, int target, float score)
{
    const Box box{0.45, 0.70, 0.55, 0.90}; // centre (0.5, 0.8)
    const Vec2 to = target == 0 ? Vec2{0.2 - 0.5, 0.5 - 0.8} : Vec2{0.8 - 0.5, 0.5 - 0.8};
    return hand(side, box, score, to);
}

ObjectTrack trackOnObject0(int entries)
{
    ObjectTrack t;
    for (int f = 0; f < entries; ++f)
        t.entries.push_back({f, 0});
    return t;
}

TrackHandOptions options(const Quirks& q)
{
    TrackHandOptions o;
    o.quirks = q;
    return o;
}

} // namespace

class TestTrackHands : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void matchesNearestCentrePlusOffset()
    {
        const FrameDetections f =
            frame({kLeftObject, kRightObject}, {touching(L, 1, 0.9f), touching(R, 0, 0.9f)});
        QCOMPARE(matchHandsToObjects(f, 0.1, 0.1), (std::vector<int>{1, 0}));
    }

    void thresholdDirections_data()
    {
        QTest::addColumn<float>("objectScore");
        QTest::addColumn<float>("handScore");
        QTest::addColumn<int>("expected");
        QTest::newRow("object score >= threshold is a candidate") << 0.5f << 0.5f << 0;
        QTest::newRow("object below the threshold is not") << 0.09f << 0.5f << -1;
        QTest::newRow("hand at or below the threshold is skipped") << 0.5f << 0.09f << -1;
        // 0.1f is 0.1000000015 in double: a hand "at" 0.1 is just above, so it is matched.
        QTest::newRow("hand 0.1f is above 0.1") << 0.5f << 0.1f << 0;
    }
    void thresholdDirections()
    {
        QFETCH(float, objectScore);
        QFETCH(float, handScore);
        QFETCH(int, expected);
        ObjectDetection o = kLeftObject;
        o.score = objectScore;
        const FrameDetections f = frame({o}, {touching(L, 0, handScore)});
        QCOMPARE(matchHandsToObjects(f, 0.1, 0.1).at(0), expected);
    }

    void handWithoutCandidateIsSkipped()
    {
        // The reference crashes (argmin of an empty list); here the hand just gets -1.
        const FrameDetections none = frame({}, {touching(L, 0, 0.9f)});
        QCOMPARE(matchHandsToObjects(none, 0.1, 0.1), (std::vector<int>{-1}));
        const FrameDetections weak =
            frame({object(0.1, 0.1, 0.2, 0.2, 0.05f)}, {touching(L, 0, 0.9f)});
        QCOMPARE(matchHandsToObjects(weak, 0.1, 0.1), (std::vector<int>{-1}));
        ObjectTrack t = trackOnObject0(1);
        QCOMPARE(associateTrackHands(t, std::vector<FrameDetections>{weak}),
                 (std::vector<int>{-1}));
    }

    void firstCandidateWinsATie()
    {
        // Two objects with the same centre: argmin keeps the first.
        const FrameDetections f = frame(
            {object(0.1, 0.4, 0.3, 0.6), object(0.15, 0.45, 0.25, 0.55)}, {touching(L, 0, 0.9f)});
        QCOMPARE(matchHandsToObjects(f, 0.1, 0.1), (std::vector<int>{0}));
    }

    void coordinateSpaceChangesTheNearestObject()
    {
        // From p = (0.5, 0.5): object 0 is 0.1 away in x (45.6 px at 456 wide), object 1 is
        // 0.15 away in y (38.4 px at 256 high). Normalised, object 0 is nearer; in pixels 1.
        const FrameDetections f =
            frame({object(0.55, 0.45, 0.65, 0.55), object(0.45, 0.6, 0.55, 0.7)},
                  {hand(L, {0.45, 0.45, 0.55, 0.55}, 0.9f, {0, 0})});
        QCOMPARE(matchHandsToObjects(f, 0, 0).at(0), 0);
        QCOMPARE(matchHandsToObjects(f, 0, 0, 456, 256).at(0), 1);
    }

    void keptHandMustHaveTheTopScoreOfItsSide()
    {
        // The left hand on object 0 (0.5) is beaten by a left hand elsewhere (0.9): dropped,
        // even though the other hand does not touch the object.
        const std::vector<FrameDetections> frames{
            frame({kLeftObject, kRightObject}, {touching(L, 0, 0.5f), touching(L, 1, 0.9f)})};
        QCOMPARE(associateTrackHands(trackOnObject0(1), frames), (std::vector<int>{-1}));
        // With equal top scores the first kept hand of the side is the one.
        const std::vector<FrameDetections> tied{
            frame({kLeftObject}, {touching(L, 0, 0.9f), touching(L, 0, 0.9f)})};
        QCOMPARE(associateTrackHands(trackOnObject0(1), tied), (std::vector<int>{0}));
    }

    // hands = [A: left on object 1, B: right on object 1, C: left on 0, D: right on 0]
    // with C and D the top scores of their sides, so both are kept for object 0.
    void twoHandsIndexTheFrameListWithTheQuirk_data()
    {
        QTest::addColumn<int>("singleLeftFramesBefore");
        QTest::addColumn<int>("reference");
        QTest::addColumn<int>("fixed");
        // Counters tie (1:1): best = RIGHT. Reference: hands[0] is left, so it takes
        // hands[1] = B, a right hand on another object. Fixed: D.
        QTest::newRow("tied counters pick RIGHT") << 0 << 1 << 3;
        // One earlier left-only frame: 2:1, best = LEFT. Reference: hands[0] = A. Fixed: C.
        QTest::newRow("more LEFT so far") << 1 << 0 << 2;
    }
    void twoHandsIndexTheFrameListWithTheQuirk()
    {
        QFETCH(int, singleLeftFramesBefore);
        QFETCH(int, reference);
        QFETCH(int, fixed);
        std::vector<FrameDetections> frames;
        for (int k = 0; k < singleLeftFramesBefore; ++k)
            frames.push_back(frame({kLeftObject, kRightObject}, {touching(L, 0, 0.9f)}));
        frames.push_back(
            frame({kLeftObject, kRightObject}, {touching(L, 1, 0.5f), touching(R, 1, 0.4f),
                                                touching(L, 0, 0.9f), touching(R, 0, 0.8f)}));
        const ObjectTrack t = trackOnObject0(int(frames.size()));
        QCOMPARE(associateTrackHands(t, frames, options(Quirks::reference())).back(), reference);
        QCOMPARE(associateTrackHands(t, frames, options(Quirks::fixed())).back(), fixed);
    }

    void singleHandsCountTowardsTheSide()
    {
        // Two right-only frames, then both hands: 1:3, best = RIGHT.
        std::vector<FrameDetections> frames(2, frame({kLeftObject}, {touching(R, 0, 0.9f)}));
        frames.push_back(frame({kLeftObject}, {touching(R, 0, 0.9f), touching(L, 0, 0.9f)}));
        const auto picked = associateTrackHands(trackOnObject0(3), frames);
        QCOMPARE(picked, (std::vector<int>{0, 0, 0})); // hands[0] is the right hand
    }

    void minedTrackSamplesAndSmoothsHands()
    {
        // 40 entries, a hand on every third entry: 40 entries at rate 6 give samples at 0, 6,
        // ..., 36 (7 samples); the hand samples are the sampled entries divisible by 3.
        std::vector<FrameDetections> frames;
        for (int f = 0; f < 40; ++f) {
            std::vector<HandDetection> hands;
            if (f % 3 == 0)
                hands.push_back(touching(L, 0, 0.9f));
            frames.push_back(frame({kLeftObject}, hands));
        }
        const MinedObjectTrack m = mineObjectTrack(trackOnObject0(40), frames, 6, Quirks());
        QCOMPARE(int(m.samples.size()), 7);
        QCOMPARE(m.samples[1].entry, 6);
        QCOMPARE(m.samples[1].frame, 6);
        QCOMPARE(m.samples[1].object, kLeftObject);
        QCOMPARE(m.handSamples(), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
        QVERIFY(m.samples[0].hand.has_value());
        QVERIFY(m.samples[0].handCrop.has_value());
        // Smoothed hand crop: hand 0.1 x 0.2 -> side max(0.1*1.2*228, 0.2*1.2*128) = 30.72.
        QVERIFY(std::abs(m.samples[0].handCrop->height() - 2 * 30.72 / 256) < 1e-12);
        QCOMPARE(m.segments, (std::vector<SampleRange>{{0, 7}}));

        // Entries without a hand keep none; the compacted hand sequence still lines up.
        std::vector<FrameDetections> sparse = frames;
        for (int f = 0; f < 40; ++f)
            if (f != 12)
                sparse[std::size_t(f)].hands.clear();
        const MinedObjectTrack s = mineObjectTrack(trackOnObject0(40), sparse, 6, Quirks());
        QCOMPARE(s.handSamples(), (std::vector<int>{2}));
        QCOMPARE(s.samples[2].handIndex, 0);
        QVERIFY(!s.samples[3].handCrop.has_value());
    }

    // The per-video match cache gives every track the hands the per-entry matching gives.
    void videoHandMatchesGiveTheSameHands()
    {
        hp::bench::DetectionSynthOptions o;
        o.frames = 300;
        const std::vector<FrameDetections> frames = hp::bench::synthesizeDetections(o);
        const std::vector<ObjectTrack> tracks = linkObjectTracks(frames);
        QVERIFY(tracks.size() >= 2);
        for (const Quirks& q : {Quirks::reference(), Quirks::fixed()}) {
            const TrackHandOptions opts = options(q);
            const VideoHandMatches matches(frames, opts.objectThreshold, opts.handThreshold);
            int withHand = 0;
            for (const ObjectTrack& t : tracks) {
                const std::vector<int> cached = associateTrackHands(t, frames, matches, opts);
                QCOMPARE(cached, associateTrackHands(t, frames, opts));
                withHand +=
                    int(std::count_if(cached.begin(), cached.end(), [](int h) { return h >= 0; }));
                QCOMPARE(mineObjectTrack(t, frames, 6, q, &matches).samples,
                         mineObjectTrack(t, frames, 6, q).samples);
            }
            QVERIFY(withHand > 0);
        }
        const VideoHandMatches other(frames, 0.5, 0.1);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 associateTrackHands(tracks[0], frames, other, options({})));
    }
};

QTEST_GUILESS_MAIN(TestTrackHands)
#include "tst_trackhands.moc"
