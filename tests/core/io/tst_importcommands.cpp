// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe import ...` end to end: the built executable on synthetic inputs (and the real
// EPIC-STATES and EPIC-ROI files when ../shared/data is there).
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/io/hoa.h"
#include "core/io/pickle.h"
#include "db/detectionrepository.h"
#include "db/narrationrepository.h"
#include "db/project.h"
#include "db/videorepository.h"

#include "iotestutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <limits>

using namespace hp;
namespace fs = std::filesystem;

namespace {

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

void makeFrameFolder(const fs::path& dir, int frames)
{
    fs::create_directories(dir);
    for (int k = 1; k <= frames; ++k) {
        cv::Mat image(24, 32, CV_8UC3, cv::Scalar(k * 10, 100, 200));
        cv::imwrite(
            (dir / core::str("frame_", std::string(10 - std::to_string(k).size(), '0'), k, ".jpg"))
                .string(),
            image);
    }
}

/// Detections whose coordinates are exact in float32, so they survive the protobuf round trip.
std::vector<core::FrameDetections> hoaFrames(const std::string& video, int frames)
{
    std::vector<core::FrameDetections> out;
    for (int k = 1; k <= frames; ++k) {
        core::FrameDetections f{video, k, {}, {}};
        if (k % 2)
            f.hands.push_back({{0.125, 0.25, 0.375, 0.5},
                               0.875f,
                               core::HandState::PortableObject,
                               {0.0625, 0.0},
                               core::HandSide::Right});
        f.objects.push_back({{0.25, 0.25, 0.5, 0.5}, 0.5f});
        out.push_back(f);
    }
    return out;
}

std::int64_t count(db::Project& project, const char* sql)
{
    return project.connection().queryInt(sql);
}

} // namespace

class TestImportCommands : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    fs::path m_project;

    fs::path dir(const char* name) const { return hp::test::path(m_dir, name); }

    test::ProcessResult run(QStringList args)
    {
        args << QStringLiteral("--project") << q(m_project) << QStringLiteral("--quiet");
        return test::runHandprobe(args);
    }

private Q_SLOTS:
    void initTestCase()
    {
        m_project = dir("kitchen.handprobe");
        const auto r = test::runHandprobe({"project", "create", q(m_project)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        makeFrameFolder(dir("videos") / "P01" / "P01_01", 12);
        makeFrameFolder(dir("videos") / "P01" / "P01_04", 6);
        fs::create_directories(dir("corrupt"));
        core::writeFileAtomic(dir("corrupt") / "P01_02.mp4", std::string(4096, '\x42'));
    }

    void importsVideos()
    {
        auto r = run({"import", "videos", "--keep-going", q(dir("videos")),
                      q(dir("corrupt") / "P01_02.mp4"), q(dir("missing.mp4"))});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.out.contains("2 added, 0 skipped, 2 rejected"), qPrintable(r.out));
        QVERIFY2(
            r.err.contains(QStringLiteral("rejected %1: ").arg(q(dir("corrupt") / "P01_02.mp4"))),
            qPrintable(r.err));
        QVERIFY(r.err.contains("missing.mp4: no such file or folder"));
        {
            db::Project p = db::Project::open(m_project);
            const auto v = db::VideoRepository(p.connection()).findByCode("P01_01");
            QVERIFY(v);
            QCOMPARE(v->participant, std::string("P01"));
            QCOMPARE(v->frameCount, std::int64_t(12));
            QCOMPARE(v->sourceKind, std::string("frames"));
            QCOMPARE(count(p, "SELECT COUNT(*) FROM videos"), std::int64_t(2));
        }
        r = run({"import", "videos", q(dir("videos")), "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject j = QJsonDocument::fromJson(r.out.toUtf8()).object();
        QCOMPARE(j["skipped"].toArray().size(), 2);
        QCOMPARE(j["added"].toArray().size(), 0);
    }

    void importsDetections()
    {
        const fs::path root = dir("detections");
        fs::create_directories(root / "P01");
        core::writeHoaPickle(root / "P01" / "P01_01.pkl", hoaFrames("P01_01", 12));
        core::writeHoaPickle(root / "P01" / "P01_03.pkl", hoaFrames("P01_03", 5));
        auto r = run({"import", "detections", "--format", "epic-hoa", q(root)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("video P01_03 is not in the project"), qPrintable(r.err));
        QVERIFY2(r.out.contains("1 added, 0 skipped, 1 rejected, 12 frames, 6 hands, 12 objects"),
                 qPrintable(r.out));
        {
            db::Project p = db::Project::open(m_project);
            const auto v = db::VideoRepository(p.connection()).findByCode("P01_01");
            db::DetectionRepository repo(p.connection());
            const auto source = repo.source(v->id);
            QVERIFY(source);
            QCOMPARE(source->frameCount, std::int64_t(12));
            QCOMPARE(source->handCount, std::int64_t(6));
            QVERIFY(repo.frames(v->id) == hoaFrames("P01_01", 12));
            // The stored bytes are the pickle's, verbatim.
            const auto raw = core::readHoaPickleRaw(root / "P01" / "P01_01.pkl");
            const auto rows = repo.rawFrames(v->id);
            QCOMPARE(rows.size(), raw.size());
            QCOMPARE(rows[4].data, raw[4]);
            QCOMPARE(p.info().detectionFrames, std::int64_t(12));
        }
        fs::remove(root / "P01" / "P01_03.pkl");
        r = run({"import", "detections", "--format", "epic-hoa", q(root)});
        QCOMPARE(r.exitCode, 1); // P01_04 is in the project, its pickle is not in P01/
        QVERIFY2(r.out.contains("P01_01 already has detections"), qPrintable(r.out));
        QVERIFY2(r.err.contains("video P01_04 has no detections and its pickle is missing"),
                 qPrintable(r.err));
        r = run({"import", "detections", "--format", "yolo", q(root)});
        QCOMPARE(r.exitCode, 2);
    }

    /// Each bad pickle for video P01_04 is rejected with its reason and stores nothing.
    void rejectsBadDetections_data()
    {
        QTest::addColumn<int>("variant");
        QTest::addColumn<QString>("reason");
        QTest::newRow("frame count disagrees")
            << 0 << "has 5 frames of detections but video P01_04 has 6 frames";
        QTest::newRow("NaN box") << 1 << "1 bad box (1 NaN/inf); first at frame index 2";
        QTest::newRow("inverted box") << 2 << "1 inverted";
        QTest::newRow("negative box") << 3 << "1 negative";
        QTest::newRow("truncated pickle") << 4 << "truncated pickle";
        QTest::newRow("os.system pickle") << 5 << "refused to load 'posix.system'";
        QTest::newRow("bad protobuf") << 6 << "frame 2 (index 1): truncated varint";
        QTest::newRow("wrong video id") << 7 << "belongs to video 'P09_09'";
        QTest::newRow("wrong frame number") << 8 << "says frame_number 7, expected 4";
    }
    void rejectsBadDetections()
    {
        QFETCH(int, variant);
        QFETCH(QString, reason);
        const fs::path root = dir("bad-detections") / std::to_string(variant) / "P01";
        fs::create_directories(root);
        const fs::path file = root / "P01_04.pkl";
        auto frames = hoaFrames("P01_04", 6);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        switch (variant) {
        case 0:
            frames.pop_back();
            break;
        case 1:
            frames[2].objects[0].box.left = nan;
            break;
        case 2:
            frames[2].objects[0].box = {0.5, 0.1, 0.2, 0.3};
            break;
        case 3:
            frames[2].hands[0].box.top = -0.25;
            break;
        case 7:
            frames[1].videoId = "P09_09";
            break;
        case 8:
            frames[3].frameNumber = 7;
            break;
        }
        core::writeHoaPickle(file, frames);
        if (variant == 4) {
            const std::string data = core::readFile(file);
            core::writeFileAtomic(file, data.substr(0, data.size() / 2));
        } else if (variant == 5) {
            core::writeFileAtomic(file, test::readFixture("exploit_os_system_p4.pkl"));
        } else if (variant == 6) {
            // Six frames (the count matches the video) whose second has a cut-off varint.
            core::PyValue::Items items;
            for (const core::FrameDetections& f : frames)
                items.push_back(core::PyValue::bytes(core::encodeDetections(f)));
            items[1] = core::PyValue::bytes("\x10\x80");
            core::writeFileAtomic(file, core::writePickle(core::PyValue::list(items)));
        }
        const auto r = run({"import", "detections", "--format", "epic-hoa", q(root.parent_path())});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(reason), qPrintable(r.err));
        QVERIFY2(r.err.contains(q(file)), qPrintable(r.err));
        db::Project p = db::Project::open(m_project);
        QCOMPARE(count(p,
                       "SELECT COUNT(*) FROM detection_frames f JOIN videos v ON v.id = f.video_id "
                       "WHERE v.code = 'P01_04'"),
                 std::int64_t(0));
        QCOMPARE(count(p, "SELECT COUNT(*) FROM detection_sources"), std::int64_t(1));
    }

    void importsNarrations()
    {
        const fs::path csv = dir("EPIC_100_validation.csv");
        core::writeFileAtomic(
            csv, "narration_id,participant_id,video_id,narration_timestamp,start_timestamp,"
                 "stop_timestamp,start_frame,stop_frame,narration,verb,verb_class,noun,noun_class,"
                 "all_nouns,all_noun_classes\n"
                 "P01_01_0,P01,P01_01,00:00:00.560,00:00:00.00,00:00:01.89,1,8,take plate,take,0,"
                 "plate,2,['plate'],[2]\n"
                 "P01_01_1,P01,P01_01,00:00:01.700,00:00:01.56,00:00:02.45,5,12,\"put down plate, "
                 "carefully\",put-down,1,plate,2,['plate'],[2]\n"
                 "P09_09_0,P09,P09_09,00:00:00.560,00:00:00.00,00:00:01.89,1,8,wash,wash,2,cup,3,"
                 "['cup'],[3]\n");
        auto r = run({"import", "narrations", q(csv)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("2 narrations"), qPrintable(r.out));
        QVERIFY2(r.out.contains("1 narrations of 1 videos not in the project"), qPrintable(r.out));
        {
            db::Project p = db::Project::open(m_project);
            const auto v = db::VideoRepository(p.connection()).findByCode("P01_01");
            const auto n = db::NarrationRepository(p.connection()).forVideo(v->id);
            QCOMPARE(n.size(), std::size_t(2));
            QCOMPARE(n[1].narration, std::string("put down plate, carefully"));
            QCOMPARE(n[1].nounClass, std::optional<std::int64_t>(2));
            QCOMPARE(db::NarrationRepository(p.connection()).overlapping(v->id, 9, 20).size(),
                     std::size_t(1));
        }
        r = run({"import", "narrations", q(csv)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("2 narrations already imported"), qPrintable(r.out));

        const fs::path bad = dir("bad_narrations.csv");
        core::writeFileAtomic(bad, "narration_id,video_id,start_frame,stop_frame\n"
                                   "P01_01_7,P01_01,1,4\nP01_01_8,P01_01,3,x\n");
        r = run({"import", "narrations", q(bad)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(q(bad) + ":3: stop_frame"), qPrintable(r.err));
        db::Project p = db::Project::open(m_project);
        QCOMPARE(count(p, "SELECT COUNT(*) FROM narrations"), std::int64_t(2));
    }

    void importsEpicStates()
    {
        const fs::path csv = dir("states.csv"), json = dir("states.json");
        core::writeFileAtomic(csv, ",object,state,file,split,pid\n"
                                   "0,jar,\"open,inhand\",00000001_P01_01_1_9_0_0_0.jpg,train,P01\n"
                                   "1,drawer,close,00000002_P01_01_3_9_0_0_0.jpg,train,P01\n"
                                   "2,jar,open,00000001_P01_01_1_9_0_0_0.jpg,train,P01\n");
        core::writeFileAtomic(json, R"({"00000001_P01_01_1_9_0_0_0.jpg": {"video_id": "P01_01",
            "frame": 5, "bb_epicstates": [10, 20, 110, 120], "noun": "jar"},
            "00000002_P01_01_3_9_0_0_0.jpg": {"video_id": "P01_01", "frame": 7,
            "bb_epicstates": [0, 0, 50, 50], "noun": "drawer"}})");
        auto r = run({"import", "epic-states", q(csv), q(json)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("2 crops, 3 labels"), qPrintable(r.out));
        r = run({"import", "epic-states", q(csv), q(json)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("3 labels already imported"), qPrintable(r.out));

        const fs::path badJson = dir("bad_states.json");
        core::writeFileAtomic(badJson, R"({"00000001_P01_01_1_9_0_0_0.jpg": {"video_id": "P01_01",
            "frame": 5, "bb_epicstates": [10, 20, 5, 120]}})");
        const fs::path csv2 = dir("states2.csv");
        core::writeFileAtomic(csv2, ",object,state,file,split,pid\n"
                                    "7,jar,cut,00000009_P01_01_1_9_0_0_0.jpg,test,P01\n");
        r = run({"import", "epic-states", q(csv2), q(badJson)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(q(csv2) + ":2: no entry for '00000009_P01_01_1_9_0_0_0.jpg'"),
                 qPrintable(r.err));
        db::Project p = db::Project::open(m_project);
        QCOMPARE(count(p, "SELECT COUNT(*) FROM state_labels"), std::int64_t(3));
        QCOMPARE(
            count(p, "SELECT box_r FROM state_crops WHERE file = '00000001_P01_01_1_9_0_0_0.jpg'"),
            std::int64_t(110));
    }

    /// The real EPIC-STATES files import whole, and the stored rows rebuild the CSV byte for byte
    /// (what `export states --format epic-states-csv` relies on).
    void realEpicStatesRoundTrip()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states.json");
        const fs::path states = test::sharedDataDir() / "epic-states";
        const fs::path project = dir("states.handprobe");
        QCOMPARE(test::runHandprobe({"project", "create", q(project)}).exitCode, 0);
        const auto r =
            test::runHandprobe({"import", "epic-states", q(states / "epic-states-annotations.csv"),
                                q(states / "epic-states.json"), "--project", q(project)},
                               300000);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("14325 crops, 14346 labels"), qPrintable(r.out));
        db::Project p = db::Project::open(project);
        db::Statement st = p.connection().prepare(
            "SELECT l.source_row, c.category, l.states, c.file, c.split, c.participant "
            "FROM state_labels l JOIN state_crops c ON c.id = l.crop_id ORDER BY l.source_row");
        std::string csv = ",object,state,file,split,pid\n";
        while (st.step()) {
            csv += std::to_string(st.columnInt(0));
            for (int k = 1; k <= 5; ++k)
                csv += "," + core::csvQuote(st.columnText(k));
            csv += "\n";
        }
        QVERIFY(csv == core::readFile(states / "epic-states-annotations.csv"));
    }

    void importsEpicRoi()
    {
        const fs::path root = dir("roi") / "roi-data";
        for (const char* layer : {"GT0_cat1", "GT0_cat1234", "GT20_cat1"}) {
            fs::create_directories(root / layer);
            cv::Mat mask(6, 8, CV_8UC1, cv::Scalar(0));
            mask.at<std::uint8_t>(1, 1) = 255;
            mask.at<std::uint8_t>(2, 2) = 64;
            mask.at<std::uint8_t>(3, 3) = 128;
            cv::imwrite((root / layer / "P01_11_frame_0000000010.png").string(), mask);
        }
        core::writeFileAtomic(
            dir("roi") / "annotated_frames.json",
            R"({"val_images": [], "test_images": ["P01_11_frame_0000000010.png"]})");
        auto r = run({"import", "epic-roi", q(root)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("1 added, 0 skipped, 0 rejected, 3 layers"), qPrintable(r.out));
        r = run({"import", "epic-roi", q(root)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains("0 added, 1 skipped"), qPrintable(r.out));

        cv::Mat bad(6, 8, CV_8UC1, cv::Scalar(7));
        cv::imwrite((root / "GT0_cat1" / "P02_01_frame_0000000004.png").string(), bad);
        core::writeFileAtomic(root / "GT0_cat1234" / "P02_01_frame_0000000005.png", "not a png");
        r = run({"import", "epic-roi", q(root)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("pixel (0, 0) has value 7"), qPrintable(r.err));
        QVERIFY2(r.err.contains("rejected P02_01_frame_0000000005"), qPrintable(r.err));
        db::Project p = db::Project::open(m_project);
        QCOMPARE(count(p, "SELECT COUNT(*) FROM roi_frames"), std::int64_t(1));
        QCOMPARE(count(p, "SELECT COUNT(*) FROM roi_rasters"), std::int64_t(3));
        QCOMPARE(p.connection().queryText("SELECT split FROM roi_frames"), std::string("test"));
    }

    void importsRealRoiFrame()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data/GT0_cat1/P01_11_frame_0000003280.png");
        const fs::path source = test::sharedDataDir() / "epic-roi" / "roi-data";
        const fs::path root = dir("real-roi");
        for (const char* slack : {"0", "20"})
            for (const char* cat : {"1", "2", "3", "4", "1234"}) {
                const std::string layer = core::str("GT", slack, "_cat", cat);
                fs::create_directories(root / layer);
                fs::copy_file(source / layer / "P01_11_frame_0000003280.png",
                              root / layer / "P01_11_frame_0000003280.png");
            }
        const fs::path project = dir("roi.handprobe");
        QCOMPARE(test::runHandprobe({"project", "create", q(project)}).exitCode, 0);
        const auto r = test::runHandprobe({"import", "epic-roi", q(root), "--project", q(project)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        db::Project p = db::Project::open(project);
        QCOMPARE(count(p, "SELECT COUNT(*) FROM roi_rasters"), std::int64_t(10));
        QCOMPARE(count(p, "SELECT width * 10000 + height FROM roi_frames"), std::int64_t(19201080));
    }
};

QTEST_GUILESS_MAIN(TestImportCommands)
#include "tst_importcommands.moc"
