// SPDX-License-Identifier: GPL-3.0-or-later
// generateWorld: the files it writes, their agreement with each other, determinism.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/io/hoa.h"
#include "core/synth/worldgenerator.h"
#include "core/video/videoreader.h"

#include "testsupport.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <set>

using namespace hp::core;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

SynthConfig tinyConfig(int videos = 1, double seconds = 2, std::uint64_t seed = 5)
{
    SynthConfig c;
    c.participants = 1;
    c.videosPerParticipant = videos;
    c.seconds = seconds;
    c.seed = seed;
    return c;
}

json readJson(const fs::path& file)
{
    return json::parse(readFile(file));
}

std::vector<fs::path> filesUnder(const fs::path& dir)
{
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file())
            files.push_back(fs::relative(e.path(), dir));
    std::sort(files.begin(), files.end());
    return files;
}

class CancelAtOnce final : public Feedback {
protected:
    bool externalCancel() const override { return true; }
};

} // namespace

class TestSynthWorld : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void manifestCountsMatchTheFiles()
    {
        QTemporaryDir tmp;
        const fs::path out = hp::test::path(tmp, "world");
        Feedback feedback;
        const SynthSummary summary = generateWorld(tinyConfig(2), out, feedback);
        QCOMPARE(int(summary.videos.size()), 2);
        const json m = readJson(out / "manifest.json");
        QCOMPARE(m.at("generator").get<std::string>(), std::string("handprobe synth"));
        QCOMPARE(m.at("videos").get<int>(), 2);

        std::int64_t frames = 0, hands = 0, objects = 0, tracks = 0, handTracks = 0;
        for (const json& v : m.at("per_video")) {
            const std::vector<FrameDetections> d =
                readHoaPickle(out / v.at("detections").get<std::string>());
            const json gt = readJson(out / v.at("ground_truth").get<std::string>());
            const VideoInfo info = probeVideo(out / v.at("video").get<std::string>());
            QCOMPARE(std::int64_t(d.size()), v.at("frames").get<std::int64_t>());
            QCOMPARE(gt.at("frame_count").get<std::int64_t>(), std::int64_t(d.size()));
            QCOMPARE(std::int64_t(gt.at("frames").size()), std::int64_t(d.size()));
            QCOMPARE(info.frameCount, std::int64_t(d.size()));
            QCOMPARE(info.width, 456);
            QCOMPARE(info.height, 256);
            QCOMPARE(info.fpsNumerator, 50);
            DetectionCheck check;
            std::int64_t h = 0, o = 0;
            for (std::size_t i = 0; i < d.size(); ++i) {
                QCOMPARE(d[i].frameNumber, int(i) + 1);
                QCOMPARE(d[i].videoId, v.at("video_id").get<std::string>());
                checkDetections(d[i], std::int64_t(i), check);
                h += std::int64_t(d[i].hands.size());
                o += std::int64_t(d[i].objects.size());
            }
            QVERIFY2(check.ok(), check.summary().c_str());
            QCOMPARE(h, v.at("hand_detections").get<std::int64_t>());
            QCOMPARE(o, v.at("object_detections").get<std::int64_t>());
            QCOMPARE(std::int64_t(gt.at("object_tracks").size()),
                     v.at("true_tracks").get<std::int64_t>());
            frames += std::int64_t(d.size());
            hands += h;
            objects += o;
            tracks += std::int64_t(gt.at("object_tracks").size());
            handTracks += std::int64_t(gt.at("hand_tracks").size());
            // Every ROI mask the ground truth names exists and holds only EPIC-ROI values.
            for (const json& r : gt.at("roi").at("annotated_frames")) {
                const cv::Mat mask =
                    cv::imread((out / "ground_truth" / r.at("mask").get<std::string>()).string(),
                               cv::IMREAD_UNCHANGED);
                QCOMPARE(mask.type(), CV_8UC1);
                QCOMPARE(mask.cols, 456);
                QCOMPARE(cv::countNonZero(mask == 255), r.at("positive_pixels").get<int>());
                QCOMPARE(cv::countNonZero(mask == 255) + cv::countNonZero(mask == 128) +
                             cv::countNonZero(mask == 0),
                         int(mask.total()));
                for (const json& g : r.at("regions"))
                    QVERIFY(fs::exists(out / "ground_truth" / g.at("mask").get<std::string>()));
            }
        }
        QCOMPARE(m.at("frames").get<std::int64_t>(), frames);
        QCOMPARE(m.at("detections").get<std::int64_t>(), hands + objects);
        QCOMPARE(m.at("true_tracks").get<std::int64_t>(), tracks);
        QCOMPARE(m.at("true_hand_tracks").get<std::int64_t>(), handTracks);
        QVERIFY(tracks > 0);

        int pngs = 0;
        for (const fs::path& f : filesUnder(out / "ground_truth" / "roi"))
            pngs += f.extension() == ".png" ? 1 : 0;
        QCOMPARE(pngs, m.at("roi_masks").get<int>());
        QVERIFY(m.at("roi_frames").get<int>() > 0);

        const CsvTable states = CsvTable::read(out / "ground_truth" / "states.csv");
        QCOMPARE(std::int64_t(states.rows().size()), m.at("state_labels").get<std::int64_t>());
        QVERIFY(!states.rows().empty());
        const CsvTable info = CsvTable::read(out / "EPIC_100_video_info.csv");
        QCOMPARE(int(info.rows().size()), 2);
        const auto& row = info.rows()[1].fields;
        QCOMPARE(QString::fromStdString(row[info.column("video_id")]), QStringLiteral("P01_02"));
        QCOMPARE(QString::fromStdString(row[info.column("duration")]), QStringLiteral("2.0"));
        QCOMPARE(QString::fromStdString(row[info.column("fps")]), QStringLiteral("50.0"));
        QCOMPARE(QString::fromStdString(row[info.column("resolution")]), QStringLiteral("456x256"));
    }

    void sameSeedSameBytes()
    {
        QTemporaryDir tmp;
        const fs::path a = hp::test::path(tmp, "a");
        const fs::path b = hp::test::path(tmp, "b");
        const fs::path c = hp::test::path(tmp, "c");
        Feedback feedback;
        generateWorld(tinyConfig(), a, feedback);
        generateWorld(tinyConfig(), b, feedback);
        generateWorld(tinyConfig(1, 2, 6), c, feedback);
        const std::vector<fs::path> files = filesUnder(a);
        QCOMPARE(filesUnder(b), files);
        for (const fs::path& f : files) {
            if (f.extension() == ".mp4")
                continue; // compared by frames below
            QVERIFY2(readFile(a / f) == readFile(b / f), f.c_str());
        }
        const fs::path video = "videos/P01/P01_01.mp4";
        auto ra = VideoReader::open(a / video);
        auto rb = VideoReader::open(b / video);
        auto rc = VideoReader::open(c / video);
        cv::Mat fa, fb, fc;
        bool differs = false;
        int frames = 0;
        while (ra->readNext(fa)) {
            QVERIFY(rb->readNext(fb));
            QVERIFY(rc->readNext(fc));
            QCOMPARE(cv::norm(fa, fb, cv::NORM_INF), 0.0);
            differs = differs || cv::norm(fa, fc, cv::NORM_INF) > 0;
            ++frames;
        }
        QCOMPARE(frames, 100);
        QVERIFY(differs);
        const fs::path pkl = "hand-objects/P01/P01_01.pkl";
        QVERIFY(readFile(a / pkl) != readFile(c / pkl));
    }

    void trueTracksOverlapTheirDetections()
    {
        QTemporaryDir tmp;
        const fs::path out = hp::test::path(tmp, "w");
        Feedback feedback;
        generateWorld(tinyConfig(1, 6, 9), out, feedback);
        const json gt = readJson(out / "ground_truth/P01_01.json");
        const std::vector<FrameDetections> d = readHoaPickle(out / "hand-objects/P01/P01_01.pkl");
        int frames = 0;
        int overlapping = 0;
        QVERIFY(!gt.at("object_tracks").empty());
        for (const json& t : gt.at("object_tracks")) {
            QVERIFY(t.at("length").get<int>() > 32);
            for (int f = t.at("start").get<int>(); f <= t.at("end").get<int>(); ++f) {
                Box truth;
                for (const json& o : gt.at("frames")[std::size_t(f)].at("objects"))
                    if (o.at("id") == t.at("object"))
                        truth = {o["box"][0], o["box"][1], o["box"][2], o["box"][3]};
                ++frames;
                for (const ObjectDetection& det : d[std::size_t(f)].objects)
                    if (det.score > 0.2f && iou(det.box, truth) > 0.5) {
                        ++overlapping;
                        break;
                    }
            }
        }
        QVERIFY2(overlapping * 100 >= frames * 85,
                 qPrintable(QStringLiteral("%1 of %2 frames").arg(overlapping).arg(frames)));
        QVERIFY2(overlapping < frames, "no missed frames at all");
    }

    void sizeAndFrameRate()
    {
        QTemporaryDir tmp;
        SynthConfig big = tinyConfig(1, 1);
        big.width = 1920;
        big.height = 1080;
        big.fps = parseFrameRate("59.94");
        SynthConfig small = big;
        small.width = 456;
        small.height = 256;
        Feedback feedback;
        generateWorld(big, hp::test::path(tmp, "big"), feedback);
        generateWorld(small, hp::test::path(tmp, "small"), feedback);
        const VideoInfo info = probeVideo(hp::test::path(tmp, "big/videos/P01/P01_01.mp4"));
        QCOMPARE(info.width, 1920);
        QCOMPARE(info.height, 1080);
        QCOMPARE(info.fpsNumerator, 60000);
        QCOMPARE(info.fpsDenominator, 1001);
        QCOMPARE(info.frameCount, std::int64_t(60));
        const std::string csv = readFile(hp::test::path(tmp, "big/EPIC_100_video_info.csv"));
        QVERIFY2(csv.find("P01_01,1.001,59.9400599400599,1920x1080\n") != std::string::npos,
                 csv.c_str());
        // The world does not depend on the frame size: same detections, same truth boxes.
        QVERIFY(readFile(hp::test::path(tmp, "big/hand-objects/P01/P01_01.pkl")) ==
                readFile(hp::test::path(tmp, "small/hand-objects/P01/P01_01.pkl")));
        const json gtBig = readJson(hp::test::path(tmp, "big/ground_truth/P01_01.json"));
        const json gtSmall = readJson(hp::test::path(tmp, "small/ground_truth/P01_01.json"));
        QCOMPARE(gtBig.at("frames").dump(), gtSmall.at("frames").dump());
        QCOMPARE(gtBig.at("width").get<int>(), 1920);
        for (const json& r : gtBig.at("roi").at("annotated_frames")) {
            const cv::Mat mask = cv::imread(hp::test::path(tmp, "big/ground_truth").string() + "/" +
                                                r.at("mask").get<std::string>(),
                                            cv::IMREAD_UNCHANGED);
            QCOMPARE(mask.cols, 1920);
            QCOMPARE(mask.rows, 1080);
        }
    }

    void roiStillsAtTheirOwnSize()
    {
        QTemporaryDir tmp;
        SynthConfig stills = tinyConfig(1, 6, 9);
        stills.roiWidth = 1920;
        stills.roiHeight = 1080;
        Feedback feedback;
        generateWorld(stills, hp::test::path(tmp, "stills"), feedback);
        generateWorld(tinyConfig(1, 6, 9), hp::test::path(tmp, "plain"), feedback);
        const fs::path withStills = hp::test::path(tmp, "stills");
        const fs::path plain = hp::test::path(tmp, "plain");
        // The same world: detections and truth do not depend on the stills.
        QVERIFY(readFile(withStills / "hand-objects/P01/P01_01.pkl") ==
                readFile(plain / "hand-objects/P01/P01_01.pkl"));
        const json gt = readJson(withStills / "ground_truth/P01_01.json");
        QCOMPARE(gt.at("frames").dump(),
                 readJson(plain / "ground_truth/P01_01.json").at("frames").dump());
        QCOMPARE(readJson(withStills / "manifest.json").at("roi_size").get<std::string>(),
                 std::string("1920x1080"));
        QVERIFY(!readJson(plain / "manifest.json").contains("roi_size"));
        for (const fs::path& f : filesUnder(plain))
            QVERIFY2(f.extension() != ".jpg", f.c_str());

        const json& frames = gt.at("roi").at("annotated_frames");
        QVERIFY(!frames.empty());
        auto video = VideoReader::open(withStills / "videos/P01/P01_01.mp4");
        for (const json& r : frames) {
            const fs::path dir = withStills / "ground_truth";
            const cv::Mat still = cv::imread((dir / r.at("image").get<std::string>()).string());
            const cv::Mat mask =
                cv::imread((dir / r.at("mask").get<std::string>()).string(), cv::IMREAD_UNCHANGED);
            QCOMPARE(still.cols, 1920);
            QCOMPARE(still.rows, 1080);
            QCOMPARE(mask.cols, 1920);
            QCOMPARE(mask.rows, 1080);
            for (const json& region : r.at("regions")) {
                const cv::Mat m = cv::imread((dir / region.at("mask").get<std::string>()).string(),
                                             cv::IMREAD_UNCHANGED);
                QCOMPARE(m.size(), mask.size());
            }
            // The still shows the video's picture, sharper: scaled down, it is the frame.
            cv::Mat small;
            cv::resize(still, small, cv::Size(456, 256), 0, 0, cv::INTER_AREA);
            const cv::Mat frame = video->frame(r.at("frame").get<std::int64_t>());
            const double difference = cv::norm(small, frame, cv::NORM_L1) / double(small.total());
            QVERIFY2(difference < 3 * 8.0, qPrintable(QString::number(difference)));
        }

        SynthConfig odd = tinyConfig();
        odd.roiWidth = 640;
        odd.roiHeight = 360;
        try {
            odd.validate();
            QFAIL("640x360 ROI stills accepted");
        } catch (const InvalidArgument& e) {
            QVERIFY2(std::string(e.what()).find("--roi-size") != std::string::npos, e.what());
        }
    }

    void roiRegionsAtEpicRoiExtent()
    {
        QTemporaryDir tmp;
        SynthConfig objects = tinyConfig(1, 6, 9);
        objects.roiExtent = RoiExtent::Objects;
        Feedback feedback;
        const fs::path whole = hp::test::path(tmp, "objects");
        const fs::path parts = hp::test::path(tmp, "parts");
        generateWorld(objects, whole, feedback);
        generateWorld(tinyConfig(1, 6, 9), parts, feedback);
        // Only the masks and the region lists differ.
        QVERIFY(readFile(whole / "hand-objects/P01/P01_01.pkl") ==
                readFile(parts / "hand-objects/P01/P01_01.pkl"));
        QVERIFY(readFile(whole / "videos/P01/P01_01.mp4") ==
                readFile(parts / "videos/P01/P01_01.mp4"));
        const json gtWhole = readJson(whole / "ground_truth/P01_01.json");
        const json gtParts = readJson(parts / "ground_truth/P01_01.json");
        QCOMPARE(gtWhole.at("frames").dump(), gtParts.at("frames").dump());
        QCOMPARE(readJson(whole / "manifest.json").at("roi_regions").get<std::string>(),
                 std::string("objects"));
        QVERIFY(!readJson(parts / "manifest.json").contains("roi_regions"));

        const json& framesWhole = gtWhole.at("roi").at("annotated_frames");
        const json& framesParts = gtParts.at("roi").at("annotated_frames");
        QCOMPARE(framesWhole.size(), framesParts.size());
        QVERIFY(!framesWhole.empty());
        const auto readMask = [](const fs::path& world, const json& entry) {
            return cv::imread(
                (world / "ground_truth" / entry.at("mask").get<std::string>()).string(),
                cv::IMREAD_UNCHANGED);
        };
        long long positivesWhole = 0, positivesParts = 0;
        bool bodyRegion = false;
        for (std::size_t i = 0; i < framesWhole.size(); ++i) {
            const cv::Mat w = readMask(whole, framesWhole[i]);
            const cv::Mat p = readMask(parts, framesParts[i]);
            QCOMPARE(cv::countNonZero((p == 255) & (w != 255)), 0);  // every part stays a region
            QCOMPARE(cv::countNonZero((w == 128) != (p == 128)), 0); // the same hands
            positivesWhole += cv::countNonZero(w == 255);
            positivesParts += cv::countNonZero(p == 255);
            for (const json& region : framesWhole[i].at("regions")) {
                const auto names = region.at("parts").get<std::vector<std::string>>();
                const bool body = std::find(names.begin(), names.end(), "body") != names.end();
                const std::string category = region.at("category").get<std::string>();
                // Fixtures keep their handles and knobs; carried things are regions whole.
                if (category == "drawer" || category == "cupboard" || category == "fridge")
                    QVERIFY2(!body, category.c_str());
                bodyRegion = bodyRegion || (body && (category == "jar" || category == "bottle" ||
                                                     category == "knife" || category == "spoon"));
            }
        }
        QVERIFY2(positivesWhole > positivesParts,
                 qPrintable(QString("%1 vs %2").arg(positivesWhole).arg(positivesParts)));
        QVERIFY(bodyRegion);

        try {
            parseRoiExtent("whole");
            QFAIL("--roi-regions whole accepted");
        } catch (const InvalidArgument& e) {
            QVERIFY2(std::string(e.what()).find("--roi-regions") != std::string::npos, e.what());
        }
    }

    void outputFolderRules()
    {
        QTemporaryDir tmp;
        Feedback feedback;
        const fs::path world = hp::test::path(tmp, "world");
        generateWorld(tinyConfig(), world, feedback);
        writeFileAtomic(world / "notes.txt", "mine");
        // An earlier world is replaced; other files stay.
        const SynthSummary again = generateWorld(tinyConfig(1, 2, 8), world, feedback);
        QCOMPARE(again.config.seed, std::uint64_t(8));
        QVERIFY(fs::exists(world / "notes.txt"));
        QCOMPARE(readJson(world / "manifest.json").at("seed").get<int>(), 8);
        // A folder with other content is refused, naming it.
        const fs::path foreign = hp::test::path(tmp, "foreign");
        fs::create_directories(foreign);
        writeFileAtomic(foreign / "thesis.tex", "x");
        try {
            generateWorld(tinyConfig(), foreign, feedback);
            QFAIL("wrote into a foreign folder");
        } catch (const FileError& e) {
            QVERIFY(std::string(e.what()).find("foreign") != std::string::npos);
        }
        QVERIFY(!fs::exists(foreign / "manifest.json"));
        // A bad config is refused before anything is written.
        SynthConfig bad = tinyConfig();
        bad.fps = {30, 1};
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 generateWorld(bad, hp::test::path(tmp, "bad"), feedback));
        QVERIFY(!fs::exists(hp::test::path(tmp, "bad")));
    }

    void cancellationStopsBeforeTheManifest()
    {
        QTemporaryDir tmp;
        CancelAtOnce feedback;
        const fs::path out = hp::test::path(tmp, "w");
        QVERIFY_THROWS_EXCEPTION(CanceledError, generateWorld(tinyConfig(2, 4), out, feedback));
        QVERIFY(!fs::exists(out / "manifest.json"));
    }
};

QTEST_GUILESS_MAIN(TestSynthWorld)
#include "tst_synthworld.moc"
