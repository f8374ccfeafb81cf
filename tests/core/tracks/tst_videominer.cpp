// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/tracks/videominer.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"

#include "detectionsynth.h"
#include "testsupport.h"

#include <opencv2/imgcodecs.hpp>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 300;

VideoMiningInput input(const QTemporaryDir& dir, int detectionFrames)
{
    hp::bench::DetectionSynthOptions o;
    o.frames = detectionFrames;
    o.fps = 50;
    o.seed = 11;
    o.dropout = 0.02;
    VideoMiningInput in;
    in.code = "P03_04";
    in.fps = 50;
    in.width = 456;
    in.height = 256;
    in.videoFrames = kFrames;
    in.detections = hp::bench::synthesizeDetections(o);
    in.videoPath = hp::test::path(dir, "clip.mp4");
    in.stripDir = hp::test::path(dir, "strips");
    return in;
}

} // namespace

class TestVideoMiner : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        VideoWriterOptions o;
        o.fpsNumerator = 50;
        o.preset = "ultrafast";
        VideoWriter writer(hp::test::path(m_dir, "clip.mp4"), 456, 256, o);
        const TestPattern pattern(456, 256);
        for (int f = 0; f < kFrames; ++f)
            writer.write(pattern.frame(f));
        writer.finish();
    }

    void minesEverythingWithStrips()
    {
        Feedback feedback;
        const VideoMiningResult r = mineVideo(input(m_dir, kFrames), {}, {}, feedback);
        QVERIFY(r.warnings.empty());
        QCOMPARE(r.minedFrames, qint64(kFrames));
        QVERIFY(!r.objectTracks.empty());
        QVERIFY(!r.handTracks.empty());
        QVERIFY(!r.acpFrames.empty());
        QCOMPARE(r.objectSegments.size(), r.objectTracks.size());
        QCOMPARE(r.handSegments.size(), r.handTracks.size());
        long long crops = 0;
        const fs::path root = hp::test::path(m_dir, "strips");
        for (std::size_t t = 0; t < r.objectTracks.size(); ++t) {
            for (const SegmentStrips& s : r.objectSegments[t]) {
                QCOMPARE(QString::fromStdString(s.objectStrip),
                         QStringLiteral("objects/%1.jpg").arg(QString::fromStdString(s.name)));
                const cv::Mat strip = cv::imread((root / s.objectStrip).string());
                QCOMPARE(strip.size(), cv::Size(128 * s.range.count, 128));
                QCOMPARE(s.handStrip.empty(), s.handCount == 0);
                if (!s.handStrip.empty())
                    QCOMPARE(cv::imread((root / s.handStrip).string()).cols, 128 * s.range.count);
                crops += s.range.count + s.handCount;
            }
        }
        for (std::size_t t = 0; t < r.handTracks.size(); ++t)
            for (const SegmentStrips& s : r.handSegments[t]) {
                QVERIFY(fs::exists(root / s.handStrip));
                crops += s.range.count;
            }
        QCOMPARE(r.crops.crops, crops);
        QVERIFY(r.crops.framesDecoded <= kFrames);
    }

    void frameCountMismatchMinesTheOverlap()
    {
        Feedback feedback;
        MiningSelection objectsOnly{true, false, false};
        MiningOptions noCrops;
        noCrops.crops = false;
        const VideoMiningResult r =
            mineVideo(input(m_dir, kFrames + 25), objectsOnly, noCrops, feedback);
        QCOMPARE(r.detectionFrames, qint64(kFrames + 25));
        QCOMPARE(r.minedFrames, qint64(kFrames));
        QCOMPARE(int(r.warnings.size()), 1);
        QVERIFY(QString::fromStdString(r.warnings[0]).startsWith("P03_04: 325 detection frames"));
        for (const MinedObjectTrack& t : r.objectTracks)
            QVERIFY(t.track.entries.back().frame < kFrames);
        QVERIFY(r.handTracks.empty() && r.acpFrames.empty());
        QCOMPARE(r.crops.crops, 0LL);
    }

    void undecodableVideoFailsOnlyWithCrops()
    {
        Feedback feedback;
        VideoMiningInput bad = input(m_dir, kFrames);
        bad.videoPath = hp::test::path(m_dir, "missing.mp4");
        bad.stripDir = hp::test::path(m_dir, "strips-bad");
        QVERIFY_THROWS_EXCEPTION(FileError, mineVideo(bad, {}, {}, feedback));
        MiningOptions noCrops;
        noCrops.crops = false;
        bad = input(m_dir, kFrames);
        bad.videoPath = hp::test::path(m_dir, "missing.mp4");
        QVERIFY(!mineVideo(bad, {}, noCrops, feedback).objectTracks.empty());
        VideoMiningInput noFps = input(m_dir, 10);
        noFps.fps = 0;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, mineVideo(noFps, {}, noCrops, feedback));
    }

    void fixQuirksChangesTheTracks()
    {
        Feedback feedback;
        MiningOptions ref;
        ref.crops = false;
        MiningOptions fixed = ref;
        fixed.quirks = Quirks::fixed();
        const MiningSelection objectsOnly{true, false, false};
        const auto a = mineVideo(input(m_dir, kFrames), objectsOnly, ref, feedback);
        const auto b = mineVideo(input(m_dir, kFrames), objectsOnly, fixed, feedback);
        long long entriesA = 0, entriesB = 0;
        for (const auto& t : a.objectTracks)
            entriesA += (long long)t.track.entries.size();
        for (const auto& t : b.objectTracks)
            entriesB += (long long)t.track.entries.size();
        // Fewer closed tracks without the cumulative buffer: longer tracks overall.
        QVERIFY(entriesB >= entriesA);
        QVERIFY(a.objectTracks.size() != b.objectTracks.size() || entriesA != entriesB);
    }

private:
    QTemporaryDir m_dir;
};

QTEST_GUILESS_MAIN(TestVideoMiner)
#include "tst_videominer.moc"
