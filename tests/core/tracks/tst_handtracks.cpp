// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/tracks/acpframes.h"
#include "core/tracks/handtracks.h"

#include "testsupport.h"
#include "trackfixtures.h"

using namespace hp::core;
using hp::test::frame;
using hp::test::hand;
using hp::test::object;

namespace {

constexpr HandSide L = HandSide::Left;
constexpr HandSide R = HandSide::Right;
const Box kHandBox{0.4, 0.6, 0.5, 0.8};

/// n frames; frames in [from, to) have a left hand of `score`.
std::vector<FrameDetections> leftHandIn(int n, int from, int to, float score = 0.9f)
{
    std::vector<FrameDetections> frames(static_cast<std::size_t>(n));
    for (int f = from; f < to; ++f)
        frames[std::size_t(f)].hands.push_back(hand(L, kHandBox, score));
    return frames;
}

HandTrackOptions options(const Quirks& q)
{
    HandTrackOptions o;
    o.quirks = q;
    return o;
}

} // namespace

class TestHandTracks : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void runEndRule()
    {
        // A hand in every frame: the reference's run ends at n-1, dropping the last frame.
        const auto frames = leftHandIn(30, 0, 30);
        const auto ref = mineHandTracks(frames, 50, 456, 256, options(Quirks::reference()));
        QCOMPARE(int(ref.size()), 1);
        QCOMPARE(ref[0].start, 0);
        QCOMPARE(ref[0].end, 29);
        QCOMPARE(int(ref[0].boxes.size()), 29);
        const auto fixed = mineHandTracks(frames, 50, 456, 256, options(Quirks::fixed()));
        QCOMPARE(fixed[0].end, 30);
    }

    void smoothingGrowsRunsByTheWindowReach()
    {
        // Window 10 (fps 50: rate 5) covers i-5 .. i+4, so raw hands in [10, 26) make frames
        // [6, 31) valid (25 frames > 20: kept).
        const auto t = mineHandTracks(leftHandIn(60, 10, 26), 50, 456, 256);
        QCOMPARE(int(t.size()), 1);
        QCOMPARE(t[0].start, 6);
        QCOMPARE(t[0].end, 31);
        QCOMPARE(t[0].hands.front(), -1); // frame 6 has no raw hand
        QCOMPARE(t[0].hands[4], 0);       // frame 10 has
    }

    void minimumRunLength_data()
    {
        QTest::addColumn<int>("rawFrames");
        QTest::addColumn<int>("tracks");
        // Raw run r grows to r + 9 frames.
        QTest::newRow("21 frames after smoothing: kept") << 12 << 1;
        QTest::newRow("20 frames after smoothing: dropped") << 11 << 0;
    }
    void minimumRunLength()
    {
        QFETCH(int, rawFrames);
        QFETCH(int, tracks);
        QCOMPARE(int(mineHandTracks(leftHandIn(60, 20, 20 + rawFrames), 50, 456, 256).size()),
                 tracks);
    }

    void gapsUpToNineFramesAreFilled_data()
    {
        QTest::addColumn<int>("gap");
        QTest::addColumn<int>("tracks");
        QTest::newRow("gap of 9: one run") << 9 << 1;
        QTest::newRow("gap of 10: two runs") << 10 << 2;
    }
    void gapsUpToNineFramesAreFilled()
    {
        QFETCH(int, gap);
        QFETCH(int, tracks);
        auto frames = leftHandIn(100, 10, 40);
        for (int f = 40 + gap; f < 80; ++f)
            frames[std::size_t(f)].hands.push_back(hand(L, kHandBox, 0.9f));
        QCOMPARE(int(mineHandTracks(frames, 50, 456, 256).size()), tracks);
    }

    void scoreMustExceed08AndBestPerSideWins()
    {
        auto frames = leftHandIn(40, 0, 40, 0.79f);
        QVERIFY(mineHandTracks(frames, 50, 456, 256).empty());
        // A second, better left hand with another box is the one used.
        const Box better{0.1, 0.1, 0.3, 0.5};
        for (auto& f : frames)
            f.hands.push_back(hand(L, better, 0.95f));
        const auto t = mineHandTracks(frames, 50, 456, 256);
        QCOMPARE(int(t.size()), 1);
        QCOMPARE(t[0].hands[3], 1);
        QVERIFY(std::abs(t[0].scores[3] - double(0.95f)) < 1e-12);
        // Constant box: dilated 1.5x about its centre (0.2, 0.3): 0.3 x 0.6.
        QVERIFY(std::abs(t[0].boxes[3].left - (0.2 - 0.15)) < 1e-12);
        QVERIFY(std::abs(t[0].boxes[3].top - 0.0) < 1e-12); // 0.3 - 0.3, clipped at 0
        QVERIFY(std::abs(t[0].boxes[3].bottom - 0.6) < 1e-12);
    }

    void sidesAreSeparateLeftFirst()
    {
        std::vector<FrameDetections> frames(40);
        for (auto& f : frames) {
            f.hands.push_back(hand(R, kHandBox, 0.9f));
            f.hands.push_back(hand(L, kHandBox, 0.9f));
        }
        const auto t = mineHandTracks(frames, 59.94, 456, 256);
        QCOMPARE(int(t.size()), 2);
        QCOMPARE(t[0].side, L);
        QCOMPARE(t[0].index, 0);
        QCOMPARE(t[1].side, R);
        QCOMPARE(t[0].hands[0], 1);
        // 59.94 fps: rate 5, crops every 5th frame of [0, 39).
        QCOMPARE(t[0].sampleRate, 5);
        QCOMPARE(t[0].sampledFrames(), (std::vector<int>{0, 5, 10, 15, 20, 25, 30, 35}));
    }

    void objectIsMatchedInPixels()
    {
        // See TestTrackHands::coordinateSpaceChangesTheNearestObject: object 1 in pixels.
        std::vector<FrameDetections> frames(
            30, frame({object(0.55, 0.45, 0.65, 0.55), object(0.45, 0.6, 0.55, 0.7)},
                      {hand(L, {0.45, 0.45, 0.55, 0.55}, 0.9f, {0, 0})}));
        const auto t = mineHandTracks(frames, 50, 456, 256);
        QCOMPARE(t[0].objects[0], 1);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, mineHandTracks(frames, 50, 0, 256));
    }

    void acpFramesContactOnly()
    {
        const std::vector<FrameDetections> frames{
            frame({}, {}), // no hand: no tuple
            frame({object(0.1, 0.1, 0.2, 0.2, 0.3f)},
                  {hand(L, {0.1, 0.1, 0.2, 0.2}, 0.9f, {}, HandState::NoContact)}),
            frame({object(0.1, 0.1, 0.2, 0.2, 0.3f), object(0.5, 0.5, 0.6, 0.6, 0.02f)},
                  {hand(L, {0.1, 0.1, 0.2, 0.2}, 0.5f, {}, HandState::PortableObject),
                   hand(L, {0.3, 0.3, 0.4, 0.4}, 0.7f, {}, HandState::StationaryObject),
                   hand(R, {0.6, 0.6, 0.7, 0.7}, 0.9f, {}, HandState::SelfContact)}),
        };
        const auto acp = acpFrames(frames);
        QCOMPARE(int(acp.size()), 2);
        // Only a non-contact hand: the tuple exists but holds nothing.
        QCOMPARE(acp[0].frame, 1);
        QVERIFY(!acp[0].leftHand && !acp[0].rightHand);
        QVERIFY(acp[0].objects.empty());
        // The best contact hand per side; all objects, unfiltered.
        QCOMPARE(acp[1].frame, 2);
        QCOMPARE(*acp[1].leftHand, (Box{0.3, 0.3, 0.4, 0.4}));
        QVERIFY(!acp[1].rightHand);
        QCOMPARE(int(acp[1].objects.size()), 2);
        QCOMPARE(acp[1].objectScores[1], 0.02f);

        // Without --contact every state counts.
        const auto all = acpFrames(frames, false);
        QVERIFY(all[0].leftHand.has_value());
        QCOMPARE(*all[1].rightHand, (Box{0.6, 0.6, 0.7, 0.7}));
    }
};

QTEST_GUILESS_MAIN(TestHandTracks)
#include "tst_handtracks.moc"
