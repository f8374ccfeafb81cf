// SPDX-License-Identifier: GPL-3.0-or-later
// Cross-check: the whole mining pipeline (object tracks with samples and segments, hand
// tracks, ACP frames) on synthetic detections, against bench/tracks/reference_tracks.py
// (a plain Python + scipy implementation of the reference), with and without the quirks.
#include "core/tracks/acpframes.h"
#include "core/tracks/handtracks.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/sampling.h"

#include "detectionsynth.h"
#include "pythonoracle.h"
#include "testsupport.h"

#include <nlohmann/json.hpp>

#include <cstdio>

using namespace hp::core;
using nlohmann::json;

namespace {

bool near(const Box& b, const json& j)
{
    constexpr double kTol = 1e-12;
    return std::abs(b.left - j[0].get<double>()) < kTol &&
           std::abs(b.top - j[1].get<double>()) < kTol &&
           std::abs(b.right - j[2].get<double>()) < kTol &&
           std::abs(b.bottom - j[3].get<double>()) < kTol;
}

std::vector<hp::bench::SynthVideo> videos()
{
    // One video per frame rate that changes a sample rate; dense enough for ties and
    // two-hand frames.
    std::vector<hp::bench::SynthVideo> out;
    const double rates[] = {59.94, 50.0, 29.97, 90.0};
    for (int v = 0; v < 4; ++v) {
        hp::bench::DetectionSynthOptions o;
        o.frames = 700;
        o.fps = rates[v];
        o.seed = 100 + std::uint64_t(v);
        o.concurrentObjects = 3 + v;
        o.dropout = 0.03 + 0.03 * v;
        out.push_back({QStringLiteral("V%1").arg(v).toStdString(), o.fps, 456, 256,
                       hp::bench::synthesizeDetections(o)});
    }
    return out;
}

} // namespace

class TestPythonReference : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void agreesWithReferenceScript_data()
    {
        QTest::addColumn<bool>("fix");
        QTest::newRow("reference quirks") << false;
        QTest::newRow("--fix-quirks") << true;
    }
    void agreesWithReferenceScript()
    {
        QFETCH(bool, fix);
        HP_REQUIRE_PYTHON("scipy numpy");
        const Quirks quirks = fix ? Quirks::fixed() : Quirks::reference();
        const auto input = videos();
        QTemporaryDir dir;
        const std::string inPath = hp::test::path(dir, "in.json").string();
        std::FILE* f = std::fopen(inPath.c_str(), "w");
        QVERIFY(f);
        hp::bench::writeReferenceInput(f, input);
        std::fclose(f);

        QStringList args{QStringLiteral(HP_SOURCE_DIR "/bench/tracks/reference_tracks.py"),
                         QString::fromStdString(inPath)};
        if (fix)
            args << "--fix-quirks";
        QByteArray out;
        QString error;
        QVERIFY2(hp::test::runPython(args, {}, out, error), qPrintable(error));
        const json expected = json::parse(out.toStdString())["videos"];
        QCOMPARE(expected.size(), input.size());

        int totalTracks = 0, totalHandSamples = 0, totalHandTracks = 0;
        for (std::size_t v = 0; v < input.size(); ++v) {
            const auto& video = input[v];
            const json& ev = expected[v];
            ObjectTrackerOptions options;
            options.quirks = quirks;
            std::vector<ObjectTrack> tracks = linkObjectTracks(video.frames, options);
            QCOMPARE(tracks.size(), ev["tracks"].size());
            for (std::size_t t = 0; t < tracks.size(); ++t) {
                const json& et = ev["tracks"][t];
                const MinedObjectTrack m =
                    mineObjectTrack(tracks[t], video.frames, objectSampleRate(video.fps), quirks);
                QCOMPARE(m.track.missCount, et["misses"].get<int>());
                QCOMPARE(m.track.entries.size(), et["entries"].size());
                for (std::size_t e = 0; e < m.track.entries.size(); ++e) {
                    QCOMPARE(m.track.entries[e].frame, et["entries"][e][0].get<int>());
                    QCOMPARE(m.track.entries[e].object, et["entries"][e][1].get<int>());
                }
                QCOMPARE(m.samples.size(), et["samples"].size());
                for (std::size_t k = 0; k < m.samples.size(); ++k) {
                    const ObjectTrackSample& s = m.samples[k];
                    const json& es = et["samples"][k];
                    QCOMPARE(s.entry, es["entry"].get<int>());
                    QVERIFY2(near(s.objectCrop, es["crop"]),
                             qPrintable(QStringLiteral("video %1 track %2 sample %3 crop")
                                            .arg(v)
                                            .arg(t)
                                            .arg(k)));
                    QCOMPARE(s.handIndex, es["hand"].is_null() ? -1 : es["hand"].get<int>());
                    QCOMPARE(s.handCrop.has_value(), !es["hand_crop"].is_null());
                    if (s.handCrop) {
                        QVERIFY(near(*s.handCrop, es["hand_crop"]));
                        ++totalHandSamples;
                    }
                }
                QCOMPARE(m.segments.size(), et["segments"].size());
                for (std::size_t g = 0; g < m.segments.size(); ++g)
                    QCOMPARE(m.segments[g], (SampleRange{et["segments"][g][0].get<int>(),
                                                         et["segments"][g][1].get<int>()}));
                ++totalTracks;
            }

            HandTrackOptions handOptions;
            handOptions.quirks = quirks;
            const auto hands =
                mineHandTracks(video.frames, video.fps, video.width, video.height, handOptions);
            QCOMPARE(hands.size(), ev["hand_tracks"].size());
            for (std::size_t t = 0; t < hands.size(); ++t) {
                const json& eh = ev["hand_tracks"][t];
                QCOMPARE(int(hands[t].side), eh["side"].get<int>());
                QCOMPARE(hands[t].start, eh["start"].get<int>());
                QCOMPARE(hands[t].end, eh["end"].get<int>());
                for (int i = 0; i < hands[t].frameCount(); ++i) {
                    QVERIFY(near(hands[t].boxes[std::size_t(i)], eh["boxes"][std::size_t(i)]));
                    QVERIFY(std::abs(hands[t].scores[std::size_t(i)] -
                                     eh["scores"][std::size_t(i)].get<double>()) < 1e-12);
                    QCOMPARE(hands[t].hands[std::size_t(i)],
                             eh["hands"][std::size_t(i)].get<int>());
                    QCOMPARE(hands[t].objects[std::size_t(i)],
                             eh["objects"][std::size_t(i)].get<int>());
                }
                ++totalHandTracks;
            }

            const auto acp = acpFrames(video.frames);
            QCOMPARE(acp.size(), ev["acp"].size());
            for (std::size_t k = 0; k < acp.size(); ++k) {
                const json& ea = ev["acp"][k];
                QCOMPARE(acp[k].frame, ea["frame"].get<int>());
                QCOMPARE(acp[k].leftHand.has_value(), !ea["left"].is_null());
                QCOMPARE(acp[k].rightHand.has_value(), !ea["right"].is_null());
                if (acp[k].leftHand)
                    QVERIFY(near(*acp[k].leftHand, ea["left"]));
                if (acp[k].rightHand)
                    QVERIFY(near(*acp[k].rightHand, ea["right"]));
                QCOMPARE(acp[k].objects.size(), ea["objects"].size());
            }
        }
        // The synthetic set must exercise the code: tracks, hands and hand tracks.
        QVERIFY(totalTracks >= 8);
        QVERIFY(totalHandSamples >= 50);
        QVERIFY(totalHandTracks >= 4);
    }
};

QTEST_GUILESS_MAIN(TestPythonReference)
#include "tst_pythonreference.moc"
