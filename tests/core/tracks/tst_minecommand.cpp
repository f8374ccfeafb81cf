// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe mine` and `handprobe export tracks` on a small project built here: a clip written
// with VideoWriter, its detections from the synthetic generator of bench/tracks.
#include "core/base/text.h"
#include "core/io/hoa.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"

#include "detectionsynth.h"
#include "testsupport.h"

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <fstream>
#include <memory>

namespace fs = std::filesystem;
using namespace hp;
using nlohmann::json;

namespace {

constexpr int kFrames = 240;

void writeClip(const fs::path& file, int frames)
{
    core::VideoWriterOptions o;
    o.fpsNumerator = 50;
    o.gopSize = 25;
    o.preset = "ultrafast";
    core::VideoWriter writer(file, 456, 256, o);
    const core::TestPattern pattern(456, 256);
    for (int f = 0; f < frames; ++f)
        writer.write(pattern.frame(f));
    writer.finish();
}

/// Adds video `code` (file `media`, `videoFrames` frames) with `detections`.
void addVideo(db::Project& project, const std::string& code, const fs::path& media, int videoFrames,
              const std::vector<core::FrameDetections>& detections)
{
    db::Connection& c = project.connection();
    db::writeTransaction(c, [&] {
        db::VideoRecord v;
        v.code = code;
        v.participant = code.substr(0, 3);
        v.path = project.storePath(media);
        v.sourceKind = "file";
        v.fps = 50;
        v.frameCount = videoFrames;
        v.width = 456;
        v.height = 256;
        const std::int64_t id = db::VideoRepository(c).add(v);
        std::vector<db::DetectionFrameRow> rows;
        long long hands = 0, objects = 0;
        for (std::size_t f = 0; f < detections.size(); ++f) {
            rows.push_back({std::int64_t(f), int(detections[f].hands.size()),
                            int(detections[f].objects.size()),
                            core::encodeDetections(detections[f])});
            hands += (long long)detections[f].hands.size();
            objects += (long long)detections[f].objects.size();
        }
        db::DetectionRepository(c).addVideo(
            {id, "epic-hoa", "synthetic", std::int64_t(detections.size()), hands, objects, ""},
            rows);
    });
}

std::vector<core::FrameDetections> detections(int frames, std::uint64_t seed)
{
    bench::DetectionSynthOptions o;
    o.frames = frames;
    o.fps = 50;
    o.seed = seed;
    o.dropout = 0.02;
    return bench::synthesizeDetections(o);
}

json runJson(const QStringList& args, int expectedExit = 0)
{
    const test::ProcessResult r = test::runHandprobe(args + QStringList{"--json"}, 300000);
    if (r.exitCode != expectedExit)
        qWarning("exit %d: %s", r.exitCode, qPrintable(r.err));
    if (r.exitCode != expectedExit)
        return json();
    return json::parse(r.out.toStdString());
}

long long count(db::Project& p, const char* sql)
{
    return p.connection().queryInt(sql);
}

} // namespace

class TestMineCommand : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_file = test::path(m_dir, "mine.handprobe");
        db::Project project = db::Project::create(m_file, "mine test");
        writeClip(test::path(m_dir, "a.mp4"), kFrames);
        addVideo(project, "P01_01", test::path(m_dir, "a.mp4"), kFrames, detections(kFrames, 5));
        // P01_02: 20 more detection frames than the video has, and bad boxes.
        writeClip(test::path(m_dir, "b.mp4"), kFrames);
        auto b = detections(kFrames + 20, 6);
        b[3].objects.push_back({{0.5, 0.5, 0.4, 0.6}, 0.9f});  // inverted: rejected
        b[4].objects.push_back({{-0.2, 0.1, 0.3, 1.4}, 0.1f}); // outside: clipped
        addVideo(project, "P01_02", test::path(m_dir, "b.mp4"), kFrames, b);
        // P02_01: not a video at all.
        std::ofstream(test::path(m_dir, "broken.mp4")) << "not a video";
        addVideo(project, "P02_01", test::path(m_dir, "broken.mp4"), kFrames,
                 detections(kFrames, 7));
    }

    void minesWithCropsAndListsTheBrokenVideo()
    {
        const json s = runJson({"mine", "--project", QString::fromStdString(m_file.string())}, 1);
        QVERIFY(!s.is_null());
        QCOMPARE(s["videos"].get<int>(), 3);
        QCOMPARE(s["mined"].get<int>(), 2);
        QCOMPARE(s["failed"].size(), std::size_t(1));
        QCOMPARE(s["failed"][0]["video"].get<std::string>(), std::string("P02_01"));
        QVERIFY(s["object_tracks"].get<int>() > 0);
        QVERIFY(s["crops"].get<int>() > 0);
        QVERIFY(s["boxes_rejected"].get<int>() >= 1);
        QVERIFY(s["boxes_clipped"].get<int>() >= 1);
        bool mismatchWarned = false;
        for (const auto& w : s["warnings"])
            mismatchWarned =
                mismatchWarned || (w.get<std::string>().find("P01_02: 260 detection "
                                                             "frames but the video has 240") == 0);
        QVERIFY(mismatchWarned);

        db::Project project = db::Project::open(m_file);
        QCOMPARE(count(project, "SELECT count(*) FROM tracks WHERE kind = 'object'"),
                 s["object_tracks"].get<long long>());
        QCOMPARE(count(project, "SELECT count(*) FROM tracks t JOIN videos v ON v.id = t.video_id "
                                "WHERE v.code = 'P02_01'"),
                 0LL);
        // Every segment has its object strip on disk, 128 high and 128 per sample.
        db::TrackRepository tracks(project.connection());
        int strips = 0;
        for (const db::TrackSegmentRecord& s : tracks.segments("object")) {
            const cv::Mat strip = cv::imread((project.dataDir() / s.objectStrip).string());
            QVERIFY2(!strip.empty(), s.objectStrip.c_str());
            QCOMPARE(strip.rows, 128);
            QCOMPARE(strip.cols, 128 * s.range.count);
            if (!s.handStrip.empty())
                QVERIFY(fs::exists(project.dataDir() / s.handStrip));
            ++strips;
        }
        QVERIFY(strips > 0);
        QVERIFY(count(project, "SELECT count(*) FROM acp_frames") > 0);
        QVERIFY(count(project, "SELECT count(*) FROM tracks WHERE kind = 'hand'") > 0);
        // Frames past the video's end were not mined.
        QVERIFY(count(project, "SELECT max(end_frame) FROM tracks") < kFrames);
    }

    void resumesAndReplaces()
    {
        const QString file = QString::fromStdString(m_file.string());
        const json again = runJson({"mine", "--project", file, "--kind", "objects"}, 1);
        // The two good videos are current; the broken one is tried again and fails again.
        QCOMPARE(again["mined"].get<int>(), 0);
        QCOMPARE(again["skipped"].size(), std::size_t(2));

        db::Project before = db::Project::open(m_file);
        db::TrackRepository repo(before.connection());
        const auto video = db::VideoRepository(before.connection()).findByCode("P01_01");
        const std::string oldDir = repo.run(video->id, "objects")->stripDir;
        const long long tracks = count(before, "SELECT count(*) FROM tracks WHERE kind = 'object'");

        const json redo =
            runJson({"mine", "--project", file, "--video", "P01_01", "--kind", "objects"});
        QCOMPARE(redo["mined"].get<int>(), 1);
        db::Project after = db::Project::open(m_file);
        QCOMPARE(count(after, "SELECT count(*) FROM tracks WHERE kind = 'object'"), tracks);
        const std::string newDir =
            db::TrackRepository(after.connection()).run(video->id, "objects")->stripDir;
        QVERIFY(newDir != oldDir);
        QVERIFY(fs::exists(after.dataDir() / newDir));
        // The old folder is still used by the hand tracks of the first run.
        QVERIFY(fs::exists(after.dataDir() / oldDir));

        // --fix-quirks changes the settings, so everything is mined again.
        const json fixed = runJson({"mine", "--project", file, "--kind", "objects", "--video",
                                    "P01_01", "--video", "P01_02", "--fix-quirks", "--no-crops"});
        QCOMPARE(fixed["mined"].get<int>(), 2);
        QCOMPARE(fixed["crops"].get<int>(), 0);
    }

    void exportsOneLinePerTrack()
    {
        const QString out = m_dir.filePath("tracks.jsonl");
        const json e =
            runJson({"export", "tracks", "--project", QString::fromStdString(m_file.string()),
                     "--format", "jsonl", "--out", out});
        std::ifstream in(out.toStdString());
        std::string line;
        int lines = 0;
        int previousIndex = -1;
        std::string previousVideo;
        while (std::getline(in, line)) {
            const json t = json::parse(line);
            ++lines;
            QVERIFY(t.contains("entries") && t.contains("samples") && t.contains("segments"));
            QCOMPARE(t["len"].get<std::size_t>(), t["entries"].size());
            const std::string video = t["video_id"].get<std::string>();
            const int index = t["track_index"].get<int>();
            if (video == previousVideo)
                QCOMPARE(index, previousIndex + 1); // completion order
            previousVideo = video;
            previousIndex = index;
            const json& first = t["samples"][0];
            QCOMPARE(first["frame_index"], t["entries"][0][0]);
            QCOMPARE(first["object_index"], t["entries"][0][1]);
            for (const json& s : t["samples"])
                QCOMPARE(s["hand"].is_null(), s["hand_motion"].is_null());
        }
        QCOMPARE(lines, e["tracks"].get<int>());
        QVERIFY(lines > 0);

        const test::ProcessResult bad = test::runHandprobe({"export", "tracks", "--project",
                                                            QString::fromStdString(m_file.string()),
                                                            "--format", "csv", "--out", out});
        QCOMPARE(bad.exitCode, 2);
    }

    void unknownVideoIsAnError()
    {
        const test::ProcessResult r = test::runHandprobe(
            {"mine", "--project", QString::fromStdString(m_file.string()), "--video", "P99_99"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("P99_99"), qPrintable(r.err));
    }

    /// Four `mine --shard K/4` processes at once on one project give exactly the unsharded
    /// result, and four sharded exports together are the whole export.
    void shardsCoverTheVideosExactlyOnce()
    {
        const auto makeProject = [&](const char* name) {
            const fs::path file = test::path(m_dir, name);
            db::Project project = db::Project::create(file, name);
            for (int v = 0; v < 6; ++v) {
                const std::string code = core::str("P0", 3 + v / 3, "_0", 1 + v % 3);
                addVideo(project, code, test::path(m_dir, "a.mp4"), kFrames,
                         detections(kFrames, 20 + v));
            }
            return QString::fromStdString(file.string());
        };
        const QString whole = makeProject("whole.handprobe");
        const QString sharded = makeProject("sharded.handprobe");
        const QStringList options{"--kind", "objects", "--no-crops"};
        const json all = runJson(QStringList{"mine", "--project", whole} + options);
        QCOMPARE(all["mined"].get<int>(), 6);

        std::vector<std::unique_ptr<QProcess>> shards;
        for (int k = 1; k <= 4; ++k) {
            auto p = std::make_unique<QProcess>();
            p->start(QStringLiteral(HP_EXECUTABLE),
                     QStringList{"mine", "--project", sharded, "--shard",
                                 QStringLiteral("%1/4").arg(k), "--quiet", "--json"} +
                         options);
            shards.push_back(std::move(p));
        }
        int mined = 0;
        for (auto& p : shards) {
            QVERIFY(p->waitForFinished(300000));
            QVERIFY2(p->exitCode() == 0, p->readAllStandardError().constData());
            mined += json::parse(p->readAllStandardOutput().toStdString())["mined"].get<int>();
        }
        QCOMPARE(mined, 6); // each video once

        const auto exportLines = [&](const QString& project, const QString& shard) {
            const QString out = m_dir.filePath(
                QStringLiteral("export-%1.jsonl").arg(QString(shard).replace('/', '-')));
            runJson({"export", "tracks", "--project", project, "--out", out, "--shard", shard});
            std::ifstream in(out.toStdString());
            std::vector<std::string> lines;
            for (std::string line; std::getline(in, line);)
                lines.push_back(line);
            return lines;
        };
        const std::vector<std::string> reference = exportLines(whole, "1/1");
        QVERIFY(!reference.empty());
        QVERIFY(exportLines(sharded, "1/1") == reference);
        std::vector<std::string> pieces;
        for (int k = 1; k <= 4; ++k)
            for (std::string& line : exportLines(whole, QStringLiteral("%1/4").arg(k)))
                pieces.push_back(std::move(line));
        std::vector<std::string> sortedReference = reference;
        std::sort(pieces.begin(), pieces.end());
        std::sort(sortedReference.begin(), sortedReference.end());
        QVERIFY(pieces == sortedReference);

        const test::ProcessResult bad =
            test::runHandprobe({"mine", "--project", whole, "--shard", "5/4"});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY2(bad.err.contains("5/4"), qPrintable(bad.err));
    }

private:
    QTemporaryDir m_dir;
    fs::path m_file;
};

QTEST_GUILESS_MAIN(TestMineCommand)
#include "tst_minecommand.moc"
