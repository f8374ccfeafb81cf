// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/objecttracker.h"
#include "core/tracks/sanitize.h"

#include "testsupport.h"
#include "trackfixtures.h"

#include <limits>

using namespace hp::core;
using hp::test::frame;
using hp::test::hand;
using hp::test::object;

class TestSanitize : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void clipsAndRejects_data()
    {
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        QTest::addColumn<double>("left");
        QTest::addColumn<double>("right");
        QTest::addColumn<float>("score");
        QTest::addColumn<int>("clipped");
        QTest::addColumn<int>("rejected");
        QTest::newRow("inside is untouched") << 0.1 << 0.2 << 0.5f << 0 << 0;
        QTest::newRow("outside [0,1] is clipped") << -0.1 << 1.2 << 0.5f << 1 << 0;
        QTest::newRow("inverted is rejected") << 0.3 << 0.2 << 0.5f << 0 << 1;
        QTest::newRow("NaN coordinate is rejected") << nan << 0.2 << 0.5f << 0 << 1;
        QTest::newRow("infinite coordinate is rejected")
            << 0.1 << std::numeric_limits<double>::infinity() << 0.5f << 0 << 1;
        QTest::newRow("NaN score is rejected")
            << 0.1 << 0.2 << std::numeric_limits<float>::quiet_NaN() << 0 << 1;
    }
    void clipsAndRejects()
    {
        QFETCH(double, left);
        QFETCH(double, right);
        QFETCH(float, score);
        QFETCH(int, clipped);
        QFETCH(int, rejected);
        std::vector<FrameDetections> frames{frame({object(left, 0.1, right, 0.3, score)})};
        const DetectionCleanup c = sanitizeDetections(frames);
        QCOMPARE(c.clipped, clipped);
        QCOMPARE(c.rejected, rejected);
        const ObjectDetection& o = frames[0].objects[0];
        QVERIFY(o.box.isValid());
        QVERIFY(o.box.left >= 0 && o.box.right <= 1);
        QCOMPARE(o.score == kRejectedScore, rejected == 1);
        // Running twice changes nothing more.
        const DetectionCleanup again = sanitizeDetections(frames);
        QCOMPARE(again.clipped + again.rejected, 0LL);
    }

    void handsAndOffsets()
    {
        std::vector<FrameDetections> frames{
            frame({}, {hand(HandSide::Left, {0.1, 0.1, 0.2, 0.2}, 0.9f, {1.5, -0.2}),
                       hand(HandSide::Right, {0.1, 0.1, 0.2, 0.2}, 0.9f,
                            {std::numeric_limits<double>::quiet_NaN(), 0})})};
        const DetectionCleanup c = sanitizeDetections(frames);
        QCOMPARE(c.clipped, 1LL);
        QCOMPARE(c.rejected, 1LL);
        QCOMPARE(frames[0].hands[0].objectOffset.x, 1.0);
        QCOMPARE(frames[0].hands[1].score, kRejectedScore);
    }

    void rejectedKeepTheirIndexAndAreNeverTracked()
    {
        std::vector<FrameDetections> frames;
        for (int f = 0; f < 40; ++f)
            frames.push_back(frame({object(0.5, 0.5, 0.4, 0.6), object(0.1, 0.1, 0.3, 0.3)}));
        sanitizeDetections(frames);
        QCOMPARE(int(frames[0].objects.size()), 2);
        const auto tracks = linkObjectTracks(frames);
        QCOMPARE(int(tracks.size()), 1);
        QCOMPARE(tracks[0].entries[0].object, 1); // the good box keeps index 1
    }
};

QTEST_GUILESS_MAIN(TestSanitize)
#include "tst_sanitize.moc"
