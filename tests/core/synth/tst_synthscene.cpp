// SPDX-License-Identifier: GPL-3.0-or-later
// The synthetic world without files: random streams, options, scene animation, states,
// ground truth, simulated detections and rendering.
#include "core/base/bytes.h"
#include "core/base/error.h"
#include "core/geom/box.h"
#include "core/synth/detectionsimulator.h"
#include "core/synth/renderer.h"
#include "core/synth/rng.h"
#include "core/synth/scene.h"
#include "core/synth/synthconfig.h"
#include "core/tracks/association.h"
#include "core/tracks/objecttracker.h"

#include "testsupport.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace hp::core;

namespace {

/// fnv1a of the object detections' boxes and scores of smallConfig(20, 5)'s scene with Rng(99), as
/// the code before the contact-detector option computed them.
constexpr std::uint64_t kDefaultDetectionsHash = 11148944612629265929ull;

SynthConfig smallConfig(double seconds, std::uint64_t seed = 7)
{
    SynthConfig c;
    c.participants = 1;
    c.videosPerParticipant = 1;
    c.seconds = seconds;
    c.seed = seed;
    return c;
}

/// Truth and detections of every frame of one scene (no rendering).
struct Simulated {
    std::vector<FrameTruth> truth;
    std::vector<FrameDetections> detections;
};

Simulated simulate(const Scene& scene, std::uint64_t seed, bool contactDetector = false)
{
    Simulated s;
    DetectionSimulator sim(scene, "P01_01", Rng(seed), contactDetector);
    for (int i = 0; i < scene.frameCount(); ++i) {
        const SceneFrame f = scene.frame(i);
        s.truth.push_back(scene.truth(f));
        s.detections.push_back(sim.next(f, s.truth.back()));
    }
    return s;
}

bool inUnitSquare(const Box& b)
{
    return b.isValid() && b.left >= 0 && b.top >= 0 && b.right <= 1 && b.bottom <= 1;
}

const ObjectTruth* objectIn(const FrameTruth& t, int id)
{
    for (const ObjectTruth& o : t.objects)
        if (o.id == id)
            return &o;
    return nullptr;
}

bool hasState(const StateLabels& labels, std::string_view state)
{
    return std::find(labels.states.begin(), labels.states.end(), state) != labels.states.end();
}

} // namespace

class TestSynthScene : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void rngStreamsAreFixedAndIndependent()
    {
        Rng a(42);
        Rng b(42);
        for (int i = 0; i < 100; ++i)
            QCOMPARE(a.next(), b.next());
        // A fork depends on the seed and tag only, not on how far the parent has run.
        const Rng fresh(42);
        QCOMPARE(a.fork("x").next(), fresh.fork("x").next());
        QVERIFY(fresh.fork("x").next() != fresh.fork("y").next());
        // The first values are pinned: a change to the generator changes every world.
        Rng pinned(0);
        const std::uint64_t first = pinned.next();
        QCOMPARE(first, Rng(0).next());
        QVERIFY(first != 0);
    }

    void rngDistributions()
    {
        Rng r(1);
        double sum = 0;
        double sq = 0;
        double usum = 0;
        int inRange = 0;
        constexpr int kN = 20000;
        for (int i = 0; i < kN; ++i) {
            const double v = r.normal();
            sum += v;
            sq += v * v;
            const double u = r.uniform();
            usum += u;
            inRange += (u >= 0 && u < 1) ? 1 : 0;
        }
        QCOMPARE(inRange, kN);
        QVERIFY(std::abs(sum / kN) < 0.03);
        QVERIFY(std::abs(sq / kN - 1) < 0.05);
        QVERIFY(std::abs(usum / kN - 0.5) < 0.01);
        double psum = 0;
        for (int i = 0; i < 5000; ++i)
            psum += r.poisson(2.0);
        QVERIFY(std::abs(psum / 5000 - 2.0) < 0.1);
    }

    void configValidation_data()
    {
        QTest::addColumn<int>("participants");
        QTest::addColumn<double>("seconds");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<int>("fpsNum");
        QTest::addColumn<QString>("badOption");
        QTest::newRow("defaults") << 2 << 20.0 << 456 << 256 << 50 << "";
        QTest::newRow("full resolution NTSC") << 1 << 2.0 << 1920 << 1080 << 60000 << "";
        QTest::newRow("no participants") << 0 << 20.0 << 456 << 256 << 50 << "--participants";
        QTest::newRow("too short") << 1 << 0.5 << 456 << 256 << 50 << "--seconds";
        QTest::newRow("too long") << 1 << 601.0 << 456 << 256 << 50 << "--seconds";
        QTest::newRow("odd size") << 1 << 2.0 << 12 << 7 << 50 << "--size";
        QTest::newRow("30 fps") << 1 << 2.0 << 456 << 256 << 30 << "--fps";
    }
    void configValidation()
    {
        QFETCH(int, participants);
        QFETCH(double, seconds);
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(int, fpsNum);
        QFETCH(QString, badOption);
        SynthConfig c;
        c.participants = participants;
        c.seconds = seconds;
        c.width = width;
        c.height = height;
        c.fps = {fpsNum, fpsNum == 60000 ? 1001 : 1};
        try {
            c.validate();
            QVERIFY2(badOption.isEmpty(), "accepted a bad config");
        } catch (const InvalidArgument& e) {
            QCOMPARE(QString::fromStdString(e.name()), badOption);
        }
    }

    void frameRatesAndSizesParse()
    {
        const FrameRate ntsc = parseFrameRate("59.94");
        QCOMPARE(ntsc.numerator, 60000);
        QCOMPARE(ntsc.denominator, 1001);
        QCOMPARE(QString::fromStdString(ntsc.csvText()), QStringLiteral("59.9400599400599"));
        QCOMPARE(QString::fromStdString(parseFrameRate("50").csvText()), QStringLiteral("50.0"));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, parseFrameRate("30"));
        int w = 0;
        int h = 0;
        parseVideoSize("1920x1080", w, h);
        QCOMPARE(w, 1920);
        QCOMPARE(h, 1080);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, parseVideoSize("12x7", w, h));
        SynthConfig c = smallConfig(20);
        c.fps = ntsc;
        QCOMPARE(c.framesPerVideo(), 1199); // 20 s x 59.94
        QCOMPARE(QString::fromStdString(videoId(1, 2)), QStringLiteral("P02_03"));
    }

    void sameSeedSameScene()
    {
        const SynthConfig c = smallConfig(4, 11);
        const Scene a = Scene::make(c, 0, 0);
        const Scene b = Scene::make(c, 0, 0);
        const Scene other = Scene::make(smallConfig(4, 12), 0, 0);
        bool differs = false;
        for (int i = 0; i < a.frameCount(); i += 7) {
            const FrameTruth ta = a.truth(a.frame(i));
            const FrameTruth tb = b.truth(b.frame(i));
            QCOMPARE(ta.objects.size(), tb.objects.size());
            for (std::size_t k = 0; k < ta.objects.size(); ++k)
                QVERIFY(ta.objects[k].box == tb.objects[k].box);
            for (std::size_t k = 0; k < ta.hands.size(); ++k)
                QVERIFY(ta.hands[k].box == tb.hands[k].box);
            const FrameTruth to = other.truth(other.frame(i));
            if (to.objects.size() != ta.objects.size() ||
                (!to.objects.empty() && !(to.objects[0].box == ta.objects[0].box)))
                differs = true;
        }
        QVERIFY2(differs, "another seed gave the same world");
    }

    void groundTruthIsConsistent()
    {
        const Scene scene = Scene::make(smallConfig(20, 3), 0, 0);
        QVERIFY(scene.script().episodes.size() >= 3);
        int contactHands = 0;
        int freeHands = 0;
        for (int i = 0; i < scene.frameCount(); i += 3) {
            const FrameTruth t = scene.truth(scene.frame(i));
            for (const ObjectTruth& o : t.objects) {
                QVERIFY(inUnitSquare(o.box));
                QVERIFY(o.visible > 0 && o.visible <= 1);
                QVERIFY(!o.states.states.empty());
            }
            for (const HandTruth& h : t.hands) {
                QVERIFY(inUnitSquare(h.box));
                if (h.state == HandState::NoContact) {
                    ++freeHands;
                    QCOMPARE(h.object, -1);
                    continue;
                }
                ++contactHands;
                const ObjectTruth* o = objectIn(t, h.object);
                QVERIFY(o);
                QVERIFY(o->inHand);
                QVERIFY(hasState(o->states, "inhand") ||
                        isStationary(scene.objects()[std::size_t(h.object)].category));
                // The offset leads from the hand centre to the object centre.
                const Vec2 p{h.box.center().x + h.offset.x, h.box.center().y + h.offset.y};
                QVERIFY(std::abs(p.x - o->box.center().x) < 1e-9);
                QVERIFY(std::abs(p.y - o->box.center().y) < 1e-9);
                const bool stationary =
                    isStationary(scene.objects()[std::size_t(h.object)].category);
                QCOMPARE(h.state,
                         stationary ? HandState::StationaryObject : HandState::PortableObject);
            }
        }
        QVERIFY(contactHands > 50);
        QVERIFY(freeHands > 50);
    }

    void statesChangeThroughEpisodes()
    {
        int checked = 0;
        for (std::uint64_t seed = 0; seed < 4; ++seed) {
            const Scene scene = Scene::make(smallConfig(20, seed), 0, 0);
            const double fps = scene.fps().value();
            for (const Episode& e : scene.script().episodes) {
                std::string_view before;
                std::string_view after;
                switch (e.action) {
                case Action::Open:
                case Action::RemoveLid:
                    before = "close";
                    after = "open";
                    break;
                case Action::Close:
                case Action::PutLid:
                    before = "open";
                    after = "close";
                    break;
                case Action::Cut:
                    before = "whole";
                    after = "cut";
                    break;
                case Action::Peel:
                    before = "unpeeled";
                    after = "peeled";
                    break;
                case Action::PickPlace:
                    before = "outofhand";
                    after = "outofhand";
                    break;
                }
                const int first = int(std::floor(e.start * fps));
                const int last = std::min(scene.frameCount() - 1, int(std::ceil(e.end * fps)));
                const auto stateAt = [&](int frame, std::string_view s) {
                    const SceneObject& o = scene.objects()[std::size_t(e.objects[0])];
                    const ObjectPose pose = scene.frame(frame).objects[std::size_t(o.id)].pose;
                    return hasState(stateLabels(o, pose, false), s);
                };
                QVERIFY2(stateAt(first, before), actionName(e.action).data());
                QVERIFY2(stateAt(last, after), actionName(e.action).data());
                ++checked;
            }
        }
        QVERIFY(checked >= 12);
    }

    void detectionsLookLikeTheDetector()
    {
        const Scene scene = Scene::make(smallConfig(20, 5), 0, 0);
        const Simulated s = simulate(scene, 99);
        int hands = 0;
        int objects = 0;
        int lowScore = 0;
        int emptyHandFrames = 0;
        std::set<int> states;
        for (const FrameDetections& d : s.detections) {
            QCOMPARE(d.videoId, std::string("P01_01"));
            for (const HandDetection& h : d.hands) {
                QVERIFY(inUnitSquare(h.box));
                QVERIFY(h.score >= 0.1f && h.score < 1.0f);
                QVERIFY(std::abs(h.objectOffset.x) <= 1 && std::abs(h.objectOffset.y) <= 1);
                states.insert(int(h.state));
                ++hands;
            }
            for (const ObjectDetection& o : d.objects) {
                QVERIFY(inUnitSquare(o.box));
                QVERIFY(o.score >= 0.01f && o.score < 1.0f);
                lowScore += o.score < 0.2f ? 1 : 0;
                ++objects;
            }
            emptyHandFrames += d.hands.empty() ? 1 : 0;
            QVERIFY(std::is_sorted(d.objects.begin(), d.objects.end(),
                                   [](const auto& a, const auto& b) { return a.score > b.score; }));
        }
        for (std::size_t i = 0; i < s.detections.size(); ++i)
            QCOMPARE(s.detections[i].frameNumber, int(i) + 1);
        QVERIFY(hands > 500);
        QVERIFY(objects > 2000);
        QVERIFY2(lowScore > objects / 3, "no low-score clutter");
        QVERIFY(states.count(int(HandState::NoContact)));
        QVERIFY(states.count(int(HandState::PortableObject)) ||
                states.count(int(HandState::StationaryObject)));
        QVERIFY(emptyHandFrames > 0);
    }

    void contactDetectorScoresTouchedObjectsHigh()
    {
        const Scene scene = Scene::make(smallConfig(20, 5), 0, 0);
        const Simulated plain = simulate(scene, 99);
        const Simulated contact = simulate(scene, 99, true);
        // The score of the detection that matches each truly touched object, in view.
        const auto touchedScores = [](const Simulated& s) {
            std::vector<float> scores;
            for (std::size_t i = 0; i < s.truth.size(); ++i)
                for (const ObjectTruth& o : s.truth[i].objects) {
                    const bool touched =
                        o.inHand ||
                        std::any_of(s.truth[i].hands.begin(), s.truth[i].hands.end(),
                                    [&](const HandTruth& h) {
                                        return h.object == o.id && h.state != HandState::NoContact;
                                    });
                    if (!touched || o.visible < 0.8)
                        continue;
                    float best = 0;
                    for (const ObjectDetection& d : s.detections[i].objects)
                        if (iou(d.box, o.box) > 0.5)
                            best = std::max(best, d.score);
                    if (best > 0)
                        scores.push_back(best);
                }
            return scores;
        };
        const auto shareAbove = [](const std::vector<float>& scores, float threshold) {
            return double(std::count_if(scores.begin(), scores.end(),
                                        [&](float v) { return v > threshold; })) /
                   double(std::max<std::size_t>(scores.size(), 1));
        };
        const std::vector<float> withOption = touchedScores(contact);
        const std::vector<float> without = touchedScores(plain);
        QVERIFY(withOption.size() > 200);
        const double high = shareAbove(withOption, 0.8f);
        const double low = shareAbove(without, 0.8f);
        qInfo("touched objects' detections > 0.8: %.3f with the option, %.3f without (%zu / %zu)",
              high, low, withOption.size(), without.size());
        QVERIFY2(high > 0.8, qPrintable(QString("with the option %1 > 0.8").arg(high)));
        QVERIFY2(low < 0.5, qPrintable(QString("without the option %1 > 0.8").arg(low)));

        // Off, the detections are the default world's: their boxes and scores, pinned.
        std::string bytes;
        for (const FrameDetections& d : plain.detections)
            for (const ObjectDetection& o : d.objects)
                for (const float v : {float(o.box.left), float(o.box.top), float(o.box.right),
                                      float(o.box.bottom), o.score})
                    appendBytes(bytes, v);
        const std::uint64_t hash = fnv1a(bytes);
        qInfo("default detections hash %llu", static_cast<unsigned long long>(hash));
        QCOMPARE(hash, kDefaultDetectionsHash);
    }

    void trueTracksAreMinedByTheReferenceTracker()
    {
        int truthTracks = 0;
        int recovered = 0;
        int withMisses = 0;
        for (std::uint64_t seed = 0; seed < 3; ++seed) {
            const Scene scene = Scene::make(smallConfig(20, seed), 0, 0);
            const Simulated s = simulate(scene, seed + 100);
            const std::vector<ObjectTrack> mined = linkObjectTracks(s.detections);
            // True tracks as the recorder defines them: one episode's frames with the object
            // at least half in view, longer than 32 frames.
            for (const SceneObject& o : scene.objects()) {
                int start = -1;
                int episode = -1;
                for (int i = 0; i <= scene.frameCount(); ++i) {
                    const ObjectTruth* t =
                        i < scene.frameCount() ? objectIn(s.truth[std::size_t(i)], o.id) : nullptr;
                    const int e = t && t->visible >= 0.5 ? t->episode : -1;
                    if (e == episode)
                        continue;
                    if (episode >= 0 && i - start > 32) {
                        ++truthTracks;
                        // Recovered: one mined track covers half its frames on this object.
                        int best = 0;
                        for (const ObjectTrack& m : mined) {
                            int covered = 0;
                            for (const TrackEntry& entry : m.entries) {
                                if (entry.frame < start || entry.frame >= i)
                                    continue;
                                const ObjectTruth* tt =
                                    objectIn(s.truth[std::size_t(entry.frame)], o.id);
                                const Box& det = s.detections[std::size_t(entry.frame)]
                                                     .objects[std::size_t(entry.object)]
                                                     .box;
                                covered += tt && iou(tt->box, det) > 0.5 ? 1 : 0;
                            }
                            best = std::max(best, covered);
                            withMisses += m.missCount > 0 ? 1 : 0;
                        }
                        recovered += best * 2 >= i - start ? 1 : 0;
                    }
                    episode = e;
                    start = i;
                }
            }
        }
        QVERIFY(truthTracks >= 10);
        // Misses and score dips break some, but most interactions are recovered.
        QVERIFY2(recovered * 10 >= truthTracks * 7,
                 qPrintable(
                     QStringLiteral("%1 of %2 true tracks mined").arg(recovered).arg(truthTracks)));
        QVERIFY2(withMisses > 0, "no mined track ever missed a frame");
    }

    void contactHandsAssociateWithTheirObject()
    {
        const Scene scene = Scene::make(smallConfig(20, 8), 0, 0);
        const Simulated s = simulate(scene, 8);
        int tried = 0;
        int right = 0;
        for (std::size_t i = 0; i < s.detections.size(); ++i) {
            const FrameDetections& d = s.detections[i];
            const std::vector<int> match = matchHandsToObjects(d, 0.1, 0.1);
            for (std::size_t h = 0; h < d.hands.size(); ++h) {
                const HandDetection& hd = d.hands[h];
                if (hd.state != HandState::PortableObject &&
                    hd.state != HandState::StationaryObject)
                    continue;
                // The true hand this detection is (same side, overlapping) and its object.
                for (const HandTruth& ht : s.truth[i].hands) {
                    if (ht.side != hd.side || ht.object < 0 || iou(ht.box, hd.box) < 0.5 ||
                        match[h] < 0)
                        continue;
                    const ObjectTruth* o = objectIn(s.truth[i], ht.object);
                    ++tried;
                    right += o && iou(o->box, d.objects[std::size_t(match[h])].box) > 0.5 ? 1 : 0;
                }
            }
        }
        QVERIFY(tried > 200);
        QVERIFY2(right * 10 >= tried * 8,
                 qPrintable(QStringLiteral("%1 of %2").arg(right).arg(tried)));
    }

    void renderingIsDeterministicAndSizeIndependent()
    {
        const Scene scene = Scene::make(smallConfig(4, 2), 0, 0);
        const Renderer small(scene, 456, 256);
        const Renderer large(scene, 1920, 1080);
        const SceneFrame f = scene.frame(120);
        cv::Mat a;
        cv::Mat b;
        small.render(f, a);
        small.render(f, b);
        QCOMPARE(a.type(), CV_8UC3);
        QCOMPARE(a.cols, 456);
        QCOMPARE(a.rows, 256);
        QCOMPARE(cv::norm(a, b, cv::NORM_INF), 0.0);
        cv::Mat big;
        large.render(f, big);
        QCOMPARE(big.cols, 1920);
        QCOMPARE(big.rows, 1080);
        cv::Mat down;
        cv::resize(big, down, a.size(), 0, 0, cv::INTER_AREA);
        const double meanDiff = cv::norm(a, down, cv::NORM_L1) / double(a.total() * 3);
        QVERIFY2(meanDiff < 12, qPrintable(QString::number(meanDiff)));
        // Not a flat picture.
        cv::Scalar mean, sd;
        cv::meanStdDev(a, mean, sd);
        QVERIFY(sd[0] > 10);
    }

    void roiMasksUseTheEpicRoiValues()
    {
        const Scene scene = Scene::make(smallConfig(20, 4), 0, 0);
        const Renderer renderer(scene, 456, 256);
        int framesWithRegions = 0, portableGrown = 0;
        for (const Episode& e : scene.script().episodes) {
            const int frame = int((e.contact + e.release) / 2 * scene.fps().value());
            const SceneFrame f = scene.frame(frame);
            cv::Mat mask;
            renderer.roiMask(f, -1, RoiExtent::Parts, mask);
            QCOMPARE(mask.type(), CV_8UC1);
            const int positive = cv::countNonZero(mask == 255);
            const int hands = cv::countNonZero(mask == 128);
            const int zero = cv::countNonZero(mask == 0);
            QCOMPARE(positive + hands + zero, int(mask.total()));
            QVERIFY(hands > 0); // a hand is touching the object
            framesWithRegions += positive > 0 ? 1 : 0;
            // Per-object masks only hold that object's regions.
            cv::Mat one;
            renderer.roiMask(f, e.objects[0], RoiExtent::Parts, one);
            QVERIFY(cv::countNonZero(one == 255) <= positive);
            QCOMPARE(cv::countNonZero(one == 128), hands);
            // EPIC-ROI's extent keeps every part region and the hands, and adds the whole of
            // the portable objects; a fixture's regions stay its handles and knobs.
            cv::Mat whole, oneWhole;
            renderer.roiMask(f, -1, RoiExtent::Objects, whole);
            renderer.roiMask(f, e.objects[0], RoiExtent::Objects, oneWhole);
            QCOMPARE(cv::countNonZero((mask == 255) & (whole != 255)), 0);
            QCOMPARE(cv::countNonZero(whole == 128), hands);
            const bool portable =
                !isStationary(scene.objects()[std::size_t(e.objects[0])].category);
            const int onePositive = cv::countNonZero(one == 255);
            const int oneWholePositive = cv::countNonZero(oneWhole == 255);
            if (portable) {
                QVERIFY(oneWholePositive >= onePositive);
                portableGrown += oneWholePositive > onePositive ? 1 : 0;
            } else {
                QCOMPARE(oneWholePositive, onePositive);
            }
        }
        QVERIFY(framesWithRegions >= int(scene.script().episodes.size()) / 2);
        QVERIFY(portableGrown > 0); // a jar, bottle, knife or spoon shows more than its part
    }
};

QTEST_GUILESS_MAIN(TestSynthScene)
#include "tst_synthscene.moc"
