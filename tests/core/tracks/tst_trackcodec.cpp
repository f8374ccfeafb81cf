// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/tracks/trackcodec.h"

#include "testsupport.h"

#include <cstring>

using namespace hp::core;

namespace {

std::span<const std::byte> bytes(const std::string& s)
{
    return std::as_bytes(std::span(s.data(), s.size()));
}

ObjectTrackSample sample(int k, bool withHand)
{
    ObjectTrackSample s;
    s.entry = 6 * k;
    s.frame = 100 + 7 * k;
    s.objectIndex = k % 3;
    s.object = {{0.1 + 0.01 * k, 0.2, 0.3, 0.4}, 0.75f};
    s.objectCrop = {0.05, 0.1, 0.35, 0.5};
    if (withHand) {
        HandDetection h;
        h.box = {0.4, 0.5, 0.6, 0.9};
        h.score = 0.6f;
        h.state = HandState::StationaryObject;
        h.side = HandSide::Right;
        h.objectOffset = {-0.125, 0.25};
        s.handIndex = 1;
        s.hand = h;
        s.handCrop = Box{0.3, 0.4, 0.7, 1.0};
    }
    return s;
}

} // namespace

class TestTrackCodec : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void roundTrips()
    {
        ObjectTrack track;
        track.entries = {{0, 1}, {1, 0}, {3, 2}};
        track.last = {{0.1, 0.2, 0.3, 0.4}, 0.5f};
        ObjectTrack back;
        decodeTrackEntries(bytes(encodeTrackEntries(track)), back);
        QCOMPARE(back.entries, track.entries);
        QCOMPARE(back.last, track.last);

        const std::vector<ObjectTrackSample> samples{sample(0, true), sample(1, false),
                                                     sample(2, true)};
        QCOMPARE(decodeTrackSamples(bytes(encodeTrackSamples(samples))), samples);
        QVERIFY(decodeTrackSamples(bytes(encodeTrackSamples({}))).empty());

        HandTrack hand;
        hand.start = 10;
        hand.end = 12;
        hand.boxes = {{0.1, 0.1, 0.2, 0.2}, {0.1, 0.1, 0.25, 0.2}};
        hand.scores = {0.9, 0.85};
        hand.hands = {0, -1};
        hand.objects = {2, -1};
        HandTrack handBack;
        handBack.start = 10;
        handBack.end = 12;
        decodeHandTrackFrames(bytes(encodeHandTrackFrames(hand)), handBack);
        QCOMPARE(handBack.boxes, hand.boxes);
        QCOMPARE(handBack.scores, hand.scores);
        QCOMPARE(handBack.objects, hand.objects);

        AcpFrame acp;
        acp.frame = 7;
        acp.rightHand = Box{0.5, 0.5, 0.6, 0.7};
        acp.objects = {{0.1, 0.1, 0.2, 0.2}};
        acp.objectScores = {0.03f};
        QCOMPARE(decodeAcpFrame(bytes(encodeAcpFrame(acp)), 7), acp);
    }

    void rejectsDamagedBlobs_data()
    {
        QTest::addColumn<QByteArray>("blob");
        QTest::addColumn<QString>("reason");
        const std::string good =
            encodeTrackSamples(std::vector<ObjectTrackSample>{sample(0, true), sample(1, true)});
        QTest::newRow("empty") << QByteArray() << "not a HPTS blob";
        QTest::newRow("other tag")
            << QByteArray::fromStdString(encodeTrackEntries({})) << "not a HPTS blob";
        QTest::newRow("truncated") << QByteArray::fromStdString(good.substr(0, good.size() - 3))
                                   << "bytes left for 2 records";
        std::string huge = good;
        huge[8] = '\xff';
        huge[9] = '\xff';
        huge[10] = '\xff';
        huge[11] = '\x7f'; // claims 2^31 records: refused before any allocation
        QTest::newRow("absurd count") << QByteArray::fromStdString(huge) << "bytes left for";
        std::string version = good;
        version[4] = 9;
        QTest::newRow("future version")
            << QByteArray::fromStdString(version) << "version 9 is not supported";
        std::string side = good;
        side[4 + 4 + 4 + 12 + 36 + 32 + 4 + 32 + 4 + 1] = 5; // first sample's hand side
        QTest::newRow("bad enum") << QByteArray::fromStdString(side) << "hand side 5";
    }
    void rejectsDamagedBlobs()
    {
        QFETCH(QByteArray, blob);
        QFETCH(QString, reason);
        try {
            decodeTrackSamples(
                std::as_bytes(std::span(blob.constData(), std::size_t(blob.size()))));
            QFAIL("accepted a damaged blob");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).startsWith("track samples: "), e.what());
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
        }
    }

    void handFramesMustMatchTheRun()
    {
        HandTrack hand;
        hand.start = 0;
        hand.end = 1;
        hand.boxes = {{}};
        hand.scores = {1};
        hand.hands = {0};
        hand.objects = {0};
        const std::string blob = encodeHandTrackFrames(hand);
        hand.end = 5;
        QVERIFY_THROWS_EXCEPTION(Error, decodeHandTrackFrames(bytes(blob), hand));
    }
};

QTEST_GUILESS_MAIN(TestTrackCodec)
#include "tst_trackcodec.moc"
