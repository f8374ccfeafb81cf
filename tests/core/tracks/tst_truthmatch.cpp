// SPDX-License-Identifier: GPL-3.0-or-later
// Track-to-truth matching, by hand and on a small synthetic world (`handprobe synth`): the
// reference tracker must recover the generator's true tracks.
#include "core/base/feedback.h"
#include "core/io/hoa.h"
#include "core/synth/worldgenerator.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/truthmatch.h"

#include "testsupport.h"
#include "trackfixtures.h"

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

TruthTrack truth(int start, int end, Box box)
{
    TruthTrack t;
    t.start = start;
    t.end = end;
    t.boxes.assign(std::size_t(end - start + 1), box);
    return t;
}

} // namespace

class TestTruthMatch : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void trackIouByHand()
    {
        const Box box{0.1, 0.1, 0.3, 0.3};
        std::vector<FrameDetections> frames(100, hp::test::frame({{box, 0.9f}}));
        ObjectTrack mined;
        for (int f = 10; f < 60; ++f)
            mined.entries.push_back({f, 0});
        // Same box on frames 10..59 vs truth 10..59: 1. Truth 10..109 (only 100 frames
        // exist, but the span counts): 50 / 100.
        QCOMPARE(trackIou(mined, frames, truth(10, 59, box)), 1.0);
        QCOMPARE(trackIou(mined, frames, truth(10, 109, box)), 0.5);
        // Disjoint spans: 0. Half the box: IoU 0.5 per frame.
        QCOMPARE(trackIou(mined, frames, truth(70, 99, box)), 0.0);
        QCOMPARE(trackIou(mined, frames, truth(10, 59, Box{0.1, 0.1, 0.2, 0.3})), 0.5);
        // A missed frame inside the mined span still counts in the union.
        mined.entries.erase(mined.entries.begin() + 5);
        QCOMPARE(trackIou(mined, frames, truth(10, 59, box)), 49.0 / 50.0);
    }

    void oneToOneMatching()
    {
        const Box a{0.1, 0.1, 0.3, 0.3};
        const Box b{0.6, 0.6, 0.8, 0.8};
        std::vector<FrameDetections> frames(200, hp::test::frame({{a, 0.9f}, {b, 0.9f}}));
        // Truth: one long track of a, one of b. Mined: a broken in two, and b.
        auto track = [](int from, int to, int object) {
            ObjectTrack t;
            for (int f = from; f <= to; ++f)
                t.entries.push_back({f, object});
            return t;
        };
        const std::vector<ObjectTrack> mined{track(0, 139, 0), track(150, 199, 0),
                                             track(0, 199, 1)};
        const std::vector<TruthTrack> truths{truth(0, 199, a), truth(0, 199, b)};
        const TruthMatching m = matchTracksToTruth(mined, frames, truths);
        QCOMPARE(int(m.matches.size()), 2); // the long piece (IoU 0.7) and b
        QCOMPARE(m.recall(), 1.0);
        QVERIFY(std::abs(m.precision() - 2.0 / 3.0) < 1e-12);
        QVERIFY(std::abs(m.meanLengthRatio() - (140.0 / 200 + 1.0) / 2) < 1e-12);
        // The short piece alone (IoU 0.25) is below 0.5: no match.
        const TruthMatching shortOnly =
            matchTracksToTruth(std::vector<ObjectTrack>{mined[1]}, frames, truths);
        QCOMPARE(int(shortOnly.matches.size()), 0);
        QCOMPARE(shortOnly.recall(), 0.0);
    }

    // A small synthetic world mined with the reference tracker (and fixed quirks): the
    // generator's true tracks must come back. Full-size figures: bench_tracks --truth.
    void recoversSyntheticTruth()
    {
        QTemporaryDir dir;
        SynthConfig config;
        config.participants = 1;
        config.videosPerParticipant = 2;
        config.seconds = 12;
        config.seed = 3;
        Feedback feedback;
        const SynthSummary world = generateWorld(config, dir.path().toStdString(), feedback);
        TruthMatching reference, fixed;
        for (const SynthVideoSummary& v : world.videos) {
            const fs::path root = dir.path().toStdString();
            const std::vector<FrameDetections> frames = readHoaPickle(root / v.detections);
            const std::vector<TruthTrack> truths = readTruthTracks(root / v.groundTruth);
            QCOMPARE(int(truths.size()), v.trueObjectTracks);
            reference += matchTracksToTruth(linkObjectTracks(frames), frames, truths);
            ObjectTrackerOptions o;
            o.quirks = Quirks::fixed();
            fixed += matchTracksToTruth(linkObjectTracks(frames, o), frames, truths);
        }
        qInfo("reference: %lld mined, %lld true, precision %.3f recall %.3f length ratio %.3f",
              reference.minedTracks, reference.truthTracks, reference.precision(),
              reference.recall(), reference.meanLengthRatio());
        qInfo("fixed:     %lld mined, %lld true, precision %.3f recall %.3f length ratio %.3f",
              fixed.minedTracks, fixed.truthTracks, fixed.precision(), fixed.recall(),
              fixed.meanLengthRatio());
        QVERIFY(reference.truthTracks >= 4);
        QVERIFY(reference.recall() >= 0.9);
        QVERIFY(reference.meanLengthRatio() > 0.5);
    }
};

QTEST_GUILESS_MAIN(TestTruthMatch)
#include "tst_truthmatch.moc"
