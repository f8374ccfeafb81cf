// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe export crops|heatmaps|embeddings|metrics|tracks|states|roi` on a tiny project built
// here (one short clip, synthetic detections, mined with the built executable; tiny checkpoints
// trained for one step): file names, shapes and values, reruns that skip everything (and
// rewrite only what changed), hostile ids refused, and NumPy/json reading what was written.
#include "core/base/files.h"
#include "core/io/hoa.h"
#include "core/io/npy.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "widgets/heatmaps/colormap.h"

#include "detectionsynth.h"
#include "testsupport.h"

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include <fstream>

namespace fs = std::filesystem;
using namespace hp;
using nlohmann::json;

namespace {

constexpr int kFrames = 120;
constexpr int kWidth = 456;
constexpr int kHeight = 256;
const char* const kPython = "/usr/bin/python3";

void writeClip(const fs::path& file)
{
    core::VideoWriterOptions o;
    o.fpsNumerator = 50;
    o.gopSize = 25;
    o.preset = "ultrafast";
    core::VideoWriter writer(file, kWidth, kHeight, o);
    const core::TestPattern pattern(kWidth, kHeight);
    for (int f = 0; f < kFrames; ++f)
        writer.write(pattern.frame(f));
    writer.finish();
}

/// Video P01_01 with synthetic detections and two EPIC-ROI frames (4 and 9, 1-based).
void buildProject(const fs::path& file, const fs::path& media)
{
    db::Project project = db::Project::create(file, "export test");
    db::Connection& c = project.connection();
    bench::DetectionSynthOptions o;
    o.frames = kFrames;
    o.fps = 50;
    o.seed = 3;
    o.dropout = 0.02;
    o.handChance = 0.9;
    const std::vector<core::FrameDetections> detections = bench::synthesizeDetections(o);
    db::writeTransaction(c, [&] {
        db::VideoRecord v;
        v.code = "P01_01";
        v.participant = "P01";
        v.path = project.storePath(media);
        v.sourceKind = "file";
        v.fps = 50;
        v.frameCount = kFrames;
        v.width = kWidth;
        v.height = kHeight;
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
        db::RoiRepository roi(c);
        for (const int number : {4, 9}) {
            char name[64];
            std::snprintf(name, sizeof name, "P01_01_frame_%010d", number);
            db::RoiFrameRecord frame{0, name, "P01_01", number, kWidth, kHeight, "", "test"};
            roi.ensureFrame(frame);
        }
        const auto run = [&](const char* benchmark, const json& inputs, const json& result) {
            c.prepare(
                 "INSERT INTO eval_runs (benchmark, split, inputs, result) VALUES (?, ?, ?, ?)")
                .bindAll(std::string(benchmark), std::string("test"), inputs.dump(), result.dump())
                .run();
        };
        run("gao", {{"pred", "/maps/acp"}, {"chance", false}},
            {{"split", "test"}, {"mAP", 0.25}, {"ap", {{"G01", 0.5}, {"G02", 0.0}}}});
        run("states", {{"labels", "/l.csv"}, {"mode", "--scores"}, {"scores", "/s.csv"}},
            {{"split", "test"}, {"mAP", nullptr}, {"samples", 7}, {"ap", {{"open", 0.75}}}});
    });
}

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

/// Runs handprobe with --json; returns the parsed result (null on another exit code).
json runJson(const QStringList& args, int expectedExit = 0)
{
    const test::ProcessResult r = test::runHandprobe(args + QStringList{"--json"}, 300000);
    if (r.exitCode != expectedExit) {
        qWarning("exit %d (expected %d): %s", r.exitCode, expectedExit, qPrintable(r.err));
        return json();
    }
    return json::parse(r.out.toStdString(), nullptr, false);
}

/// Python's output for `script`, or a null string when /usr/bin/python3 or numpy is missing.
QString python(const QString& script)
{
    if (!QFile::exists(QString::fromLatin1(kPython)))
        return {};
    QProcess p;
    p.start(QString::fromLatin1(kPython), {QStringLiteral("-c"), script});
    if (!p.waitForFinished(60000) || p.exitCode() != 0) {
        qWarning("python: %s", p.readAllStandardError().constData());
        return {};
    }
    return QString::fromUtf8(p.readAllStandardOutput()).trimmed();
}

bool hasNumpy()
{
    static const bool has = python(QStringLiteral("import numpy; print(1)")) == QStringLiteral("1");
    return has;
}

std::vector<fs::path> filesUnder(const fs::path& dir, const std::string& ext)
{
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ext)
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

class TestExportCommands : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_root = fs::path(m_dir.path().toStdString());
        m_project = m_root / "export.handprobe";
        writeClip(m_root / "a.mp4");
        buildProject(m_project, m_root / "a.mp4");
        const json mined = runJson({"mine", "--project", q(m_project), "--threads", "1"});
        QVERIFY(!mined.is_null());
        QVERIFY(mined["strips"].get<int>() > 0);
        QVERIFY(mined["acp_frames"].get<int>() > 0);
    }

    void cropsAsStrips()
    {
        const fs::path out = m_root / "strips";
        const json r = runJson(
            {"export", "crops", "--project", q(m_project), "--out", q(out), "--kind", "both"});
        QVERIFY(!r.is_null());
        db::Project project = db::Project::open(m_project, true);
        long long expected = 0;
        for (const db::TrackSegmentRecord& s :
             db::TrackRepository(project.connection()).segments("object")) {
            const fs::path copy = out / "P01_01" / (s.name + ".jpg");
            QVERIFY2(fs::exists(copy), copy.c_str());
            QCOMPARE(core::readFile(copy), core::readFile(project.dataDir() / s.objectStrip));
            ++expected;
            if (!s.handStrip.empty()) {
                QVERIFY(fs::exists(out / "P01_01" / (s.name + "_hand.jpg")));
                ++expected;
            }
        }
        QVERIFY(expected > 0);
        QCOMPARE(r["exported"].get<long long>(), expected);
        QCOMPARE(r["skipped"].get<long long>(), 0LL);
        QVERIFY(r["failed"].empty());

        // A deleted file (a kill before its rename) comes back alone, a journal line cut by
        // the kill is ignored; then a rerun writes nothing (and says so).
        const QStringList args{"export", "crops", "--project", q(m_project),
                               "--out",  q(out),  "--kind",    "both"};
        fs::remove(filesUnder(out, ".jpg").front());
        std::ofstream(out / ".handprobe-export", std::ios::app) << "0123\t12"; // cut line
        const json resumed = runJson(args);
        QCOMPARE(resumed["exported"].get<long long>(), 1LL);
        QCOMPARE(resumed["skipped"].get<long long>(), expected - 1);
        const test::ProcessResult text = test::runHandprobe(args);
        QCOMPARE(text.exitCode, 0);
        QCOMPARE(text.out,
                 QStringLiteral("exported 0, skipped %1 already complete, 0 failed -> %2\n")
                     .arg(expected)
                     .arg(q(out)));
    }

    void cropsAsSingleImages()
    {
        const fs::path out = m_root / "crops";
        const json r = runJson(
            {"export", "crops", "--project", q(m_project), "--out", q(out), "--format", "png"});
        QVERIFY(!r.is_null());
        db::Project project = db::Project::open(m_project, true);
        const auto segments = db::TrackRepository(project.connection()).segments("object");
        long long crops = 0;
        for (const auto& s : segments)
            crops += s.range.count;
        QCOMPARE(r["exported"].get<long long>(), crops);
        QCOMPARE(std::int64_t(filesUnder(out, ".png").size()), crops);
        // Crop k is pixel for pixel square k of the decoded strip.
        const auto& s = segments.back();
        const int k = s.range.count - 1;
        const cv::Mat strip = cv::imread((project.dataDir() / s.objectStrip).string());
        const cv::Mat crop =
            cv::imread((out / "P01_01" / (s.name + "_" + std::to_string(k) + ".png")).string());
        QCOMPARE(crop.rows, 128);
        QCOMPARE(crop.cols, 128);
        QCOMPARE(cv::norm(crop, strip(cv::Rect(128 * k, 0, 128, 128)), cv::NORM_INF), 0.0);
    }

    void heatmaps()
    {
        trainAcp();
        const fs::path out = m_root / "maps";
        const QStringList args{
            "export",     "heatmaps", "--checkpoint", q(m_acp),          "--project",
            q(m_project), "--out",    q(out),         "--video",         "P01_01",
            "--frames",   "3,7",      "--formats",    "png,npy,overlay", "--scales",
            "64",         "--grid",   "3x2",          "--threads",       "1",
            "--colormap", "jet"};
        const json r = runJson(args);
        QVERIFY(!r.is_null());
        QCOMPARE(r["exported"].get<int>(), 6);
        QCOMPARE(r["computed"].get<int>(), 2);
        const fs::path npy = out / "final_P01_01_frame_0000000004.npy";
        const core::NdArray map = core::readNpy(npy);
        QCOMPARE(map.shape, (std::vector<std::int64_t>{kHeight, kWidth}));
        const cv::Mat png =
            cv::imread((out / "final_P01_01_frame_0000000004.png").string(), cv::IMREAD_UNCHANGED);
        QCOMPARE(png.type(), CV_8UC1);
        QCOMPARE(png.cols, kWidth);
        const cv::Mat overlay = cv::imread((out / "overlay_P01_01_frame_0000000008.png").string());
        QCOMPARE(overlay.cols, kWidth);
        QCOMPARE(overlay.rows, kHeight);
        QVERIFY(!fs::exists(out / "final_P01_01_frame_0000000005.png"));
        for (const auto& e : fs::directory_iterator(out)) // infer's work folder is gone
            QVERIFY2(!e.is_directory(), e.path().c_str());

        const json again = runJson(args);
        QCOMPARE(again["exported"].get<int>(), 0);
        QCOMPARE(again["skipped"].get<int>(), 6);
        QCOMPARE(again["computed"].get<int>(), 0);

        // Another overlay style rewrites the overlays only; at opacity 1 a pixel is the jet
        // colour of the 8-bit map.
        const json opaque = runJson(args + QStringList{"--opacity", "1"});
        QCOMPARE(opaque["exported"].get<int>(), 2);
        QCOMPARE(opaque["skipped"].get<int>(), 4);
        const cv::Mat full = cv::imread((out / "overlay_P01_01_frame_0000000004.png").string());
        const QRgb c = ui::colormapTable(ui::Colormap::Jet)[png.at<std::uint8_t>(100, 200)];
        QCOMPARE(full.at<cv::Vec3b>(100, 200), cv::Vec3b(qBlue(c), qGreen(c), qRed(c)));

        // Without --frames: the project's two EPIC-ROI frames, 4 (done above) and 9.
        const json roi = runJson({"export", "heatmaps", "--checkpoint", q(m_acp), "--project",
                                  q(m_project), "--out", q(out), "--formats", "png", "--scales",
                                  "64", "--grid", "3x2", "--threads", "1"});
        QCOMPARE(roi["exported"].get<int>(), 1);
        QCOMPARE(roi["skipped"].get<int>(), 1);
        QVERIFY(fs::exists(out / "final_P01_01_frame_0000000009.png"));

        if (!hasNumpy())
            QSKIP("/usr/bin/python3 with numpy is not available");
        const auto values = map.values<float>();
        const QString got = python(QStringLiteral("import numpy as np; a = np.load('%1'); "
                                                  "print(a.dtype, a.shape, repr(float(a[100, "
                                                  "200])), repr(float(a.sum(dtype=np.float64))))")
                                       .arg(q(npy)));
        double sum = 0;
        for (const float v : values)
            sum += v;
        const QStringList parts = got.split(QLatin1Char(' '));
        QCOMPARE(parts.size(), 5);
        QCOMPARE(parts[0], QStringLiteral("float32"));
        QCOMPARE(parts[1] + parts[2], QStringLiteral("(256,456)"));
        QCOMPARE(parts[3].toFloat(), values[100 * kWidth + 200]);
        QVERIFY(std::abs(parts[4].toDouble() - sum) < 1e-3 * std::max(1.0, sum));
    }

    void embeddings()
    {
        trainStates();
        const fs::path out = m_root / "emb" / "objects.npy";
        const QStringList args{"export",    "embeddings", "--checkpoint", q(m_states),
                               "--project", q(m_project), "--out",        q(out),
                               "--threads", "1",          "--image-size", "32"};
        const json r = runJson(args);
        QVERIFY(!r.is_null());
        QCOMPARE(r["exported"].get<int>(), 2);
        const core::NdArray e = core::readNpy(out);
        QCOMPARE(e.shape.size(), std::size_t(2));
        QCOMPARE(e.shape[0], r["rows"].get<std::int64_t>());
        QCOMPARE(e.shape[1], std::int64_t(512));
        const fs::path index = m_root / "emb" / "objects.index.csv";
        QVERIFY(fs::exists(index));

        const json again = runJson(args);
        QCOMPARE(again["exported"].get<int>(), 0);
        QCOMPARE(again["skipped"].get<int>(), 2);

        // Two shards into the same folder: X.shardKofN.npy parts that add up to the whole.
        std::int64_t rows = 0;
        for (const char* shard : {"1/2", "2/2"}) {
            const json part = runJson(args + QStringList{"--shard", shard});
            QCOMPARE(part["exported"].get<int>(), 2);
            const std::string k(1, shard[0]);
            const fs::path file = m_root / "emb" / ("objects.shard" + k + "of2.npy");
            QCOMPARE(part["embeddings"].get<std::string>(), file.string());
            rows += core::readNpy(file).shape[0];
        }
        QCOMPARE(rows, e.shape[0]);

        if (!hasNumpy())
            QSKIP("/usr/bin/python3 with numpy is not available");
        const auto values = e.values<float>();
        const QString got =
            python(QStringLiteral("import numpy as np, csv; a = np.load('%1'); rows = "
                                  "list(csv.DictReader(open('%2'))); print(a.shape[0], a.shape[1], "
                                  "len(rows), rows[0]['video'], repr(float(a[0, 0])), "
                                  "repr(float(a[-1, -1])))")
                       .arg(q(out), q(index)));
        const QStringList parts = got.split(QLatin1Char(' '));
        QCOMPARE(parts.size(), 6);
        QCOMPARE(parts[0].toLongLong(), e.shape[0]);
        QCOMPARE(parts[1].toLongLong(), e.shape[1]);
        QCOMPARE(parts[2].toLongLong(), e.shape[0]);
        QCOMPARE(parts[3], QStringLiteral("P01_01"));
        QCOMPARE(parts[4].toFloat(), values.front());
        QCOMPARE(parts[5].toFloat(), values.back());
    }

    void metrics()
    {
        const fs::path json_ = m_root / "metrics.json";
        const json r = runJson({"export", "metrics", "--project", q(m_project), "--out", q(json_)});
        QCOMPARE(r["runs"].get<int>(), 2);
        const json runs = json::parse(core::readFile(json_));
        QCOMPARE(runs.size(), std::size_t(2));
        QCOMPARE(runs[0]["kind"].get<std::string>(), std::string("gao"));
        QCOMPARE(runs[0]["source"].get<std::string>(), std::string("/maps/acp"));
        QCOMPARE(runs[0]["metrics"]["mAP"].get<double>(), 0.25);
        QCOMPARE(runs[0]["per_class"]["G01"].get<double>(), 0.5);
        QCOMPARE(runs[1]["source"].get<std::string>(), std::string("/s.csv"));
        QVERIFY(runs[1]["metrics"]["mAP"].is_null());
        QVERIFY(!runs[1]["created_at"].get<std::string>().empty());

        const fs::path csv = m_root / "metrics.csv";
        QCOMPARE(runJson({"export", "metrics", "--project", q(m_project), "--out", q(csv),
                          "--format", "csv"})["exported"]
                     .get<int>(),
                 1);
        const std::string text = core::readFile(csv);
        QVERIFY2(text.find("1,gao,test,/maps/acp,") != std::string::npos, text.c_str());
        QVERIFY2(text.find(",ap.G01,0.5\n") != std::string::npos, text.c_str());
        QVERIFY2(text.find(",mAP,\n") != std::string::npos, text.c_str()); // n/a stays empty
        QCOMPARE(runJson({"export", "metrics", "--project", q(m_project), "--out", q(csv),
                          "--format", "csv"})["skipped"]
                     .get<int>(),
                 1);

        if (!hasNumpy())
            QSKIP("/usr/bin/python3 is not available");
        QCOMPARE(python(QStringLiteral("import json; r = json.load(open('%1')); "
                                       "print(len(r), r[0]['metrics']['mAP'])")
                            .arg(q(json_))),
                 QStringLiteral("2 0.25"));
    }

    /// A video id from the data that would leave the output folder is refused, not followed.
    void hostileIdRefused()
    {
        const fs::path evil = m_root / "evil.handprobe";
        fs::copy_file(m_project, evil);
        {
            db::Project p = db::Project::open(evil);
            p.connection().exec("UPDATE videos SET code = '../../escape' WHERE code = 'P01_01'");
        }
        fs::create_directories(m_root / "evil.data");
        fs::copy(m_root / "export.data", m_root / "evil.data",
                 fs::copy_options::recursive | fs::copy_options::skip_existing);
        const fs::path out = m_root / "evil-out" / "a" / "b";
        const test::ProcessResult r =
            test::runHandprobe({"export", "crops", "--project", q(evil), "--out", q(out)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(QStringLiteral("../../escape")) &&
                     r.err.contains(QStringLiteral("outside the output folder")),
                 qPrintable(r.err));
        QVERIFY(!fs::exists(m_root / "evil-out" / "escape"));
        QVERIFY(filesUnder(m_root / "evil-out", ".jpg").empty());
    }

    /// `export tracks` writes one file: a rerun leaves it alone, a re-mined video (a new
    /// 'objects' run) rewrites it.
    void tracksRerunSkips()
    {
        const fs::path copy = m_root / "tracks.handprobe";
        fs::copy_file(m_project, copy);
        const fs::path out = m_root / "tracks-out" / "tracks.jsonl";
        const QStringList args{"export", "tracks", "--project", q(copy), "--out", q(out)};
        const json first = runJson(args);
        QCOMPARE(first["exported"].get<int>(), 1);
        QVERIFY(first["tracks"].get<int>() > 0);
        QCOMPARE(first["out"].get<std::string>(), out.string());
        const std::string bytes = core::readFile(out);
        const json again = runJson(args);
        QCOMPARE(again["exported"].get<int>(), 0);
        QCOMPARE(again["skipped"].get<int>(), 1);
        QCOMPARE(again["tracks"], first["tracks"]);
        {
            db::Project p = db::Project::open(copy);
            p.connection().exec("UPDATE mining_runs SET finished_at = '2030-01-01T00:00:00.000Z'");
        }
        const json remined = runJson(args);
        QCOMPARE(remined["exported"].get<int>(), 1);
        QVERIFY(core::readFile(out) == bytes);
    }

    /// `export states`: a rerun skips the file, a changed label rewrites it.
    void statesRerunSkipsChangedLabelRewrites()
    {
        const fs::path project = m_root / "states.handprobe";
        QCOMPARE(test::runHandprobe({"project", "create", q(project)}).exitCode, 0);
        const fs::path csv = m_root / "states.csv", entries = m_root / "states.json";
        core::writeFileAtomic(csv, ",object,state,file,split,pid\n"
                                   "0,jar,open,00000001_P01_01_1_9_0_0_0.jpg,train,P01\n"
                                   "1,drawer,close,00000002_P01_01_3_9_0_0_0.jpg,train,P01\n");
        core::writeFileAtomic(entries, R"({"00000001_P01_01_1_9_0_0_0.jpg": {"video_id": "P01_01",
            "frame": 5, "bb_epicstates": [10, 20, 110, 120], "noun": "jar"},
            "00000002_P01_01_3_9_0_0_0.jpg": {"video_id": "P01_01", "frame": 7,
            "bb_epicstates": [0, 0, 50, 50], "noun": "drawer"}})");
        QCOMPARE(test::runHandprobe(
                     {"import", "epic-states", "--project", q(project), q(csv), q(entries)})
                     .exitCode,
                 0);
        const fs::path out = m_root / "states-out" / "labels.csv";
        const QStringList args{"export",   "states",          "--project", q(project),
                               "--format", "epic-states-csv", "--out",     q(out)};
        const json first = runJson(args);
        QCOMPARE(first["exported"].get<int>(), 1);
        QCOMPARE(first["labels"].get<int>(), 2);
        QCOMPARE(core::readFile(out), core::readFile(csv));
        const json again = runJson(args);
        QCOMPARE(again["exported"].get<int>(), 0);
        QCOMPARE(again["skipped"].get<int>(), 1);
        {
            db::Project p = db::Project::open(project);
            p.connection().exec("UPDATE state_labels SET states = 'open,inhand' WHERE "
                                "source_row = 0");
        }
        const test::ProcessResult changed = test::runHandprobe(args);
        QCOMPARE(changed.exitCode, 0);
        QVERIFY2(changed.out.endsWith(
                     QStringLiteral("exported 1, skipped 0 already complete, 0 failed -> %1\n")
                         .arg(q(out.parent_path()))),
                 qPrintable(changed.out));
        QVERIFY(core::readFile(out).find("\"open,inhand\"") != std::string::npos);
    }

    /// `export roi`: a rerun skips every mask, an edited region rewrites only its frame's ten
    /// masks, and a frame name that would leave the output folder is refused.
    void roiRerunRewritesOnlyTheChangedFrame()
    {
        const fs::path copy = m_root / "roi.handprobe";
        fs::copy_file(m_project, copy);
        const auto frameId = [](db::RoiRepository& roi, int number) {
            char name[64];
            std::snprintf(name, sizeof name, "P01_01_frame_%010d", number);
            return roi.frameByName(name)->id;
        };
        {
            db::Project p = db::Project::open(copy);
            db::RoiRepository roi(p.connection());
            db::writeTransaction(p.connection(), [&] {
                for (const int number : {4, 9}) {
                    db::RoiRegionRecord r;
                    r.frameId = frameId(roi, number);
                    r.region.category = 1;
                    r.region.points = {{10, 10}, {100, 10}, {100, 80}, {10, 80}};
                    roi.insertRegion(r);
                }
            });
        }
        const fs::path out = m_root / "roi-out";
        const QStringList args{"export",   "roi",    "--project", q(copy),
                               "--format", "gt-png", "--out",     q(out)};
        const json first = runJson(args);
        QCOMPARE(first["exported"].get<int>(), 21); // 2 frames x 10 masks + annotated_frames.json
        QCOMPARE(first["files"].get<int>(), 20);
        QCOMPARE(first["out"].get<std::string>(), out.string());
        const json again = runJson(args);
        QCOMPARE(again["exported"].get<int>(), 0);
        QCOMPARE(again["skipped"].get<int>(), 21);
        {
            db::Project p = db::Project::open(copy);
            db::RoiRepository roi(p.connection());
            db::RoiRegionRecord r = roi.regions(frameId(roi, 9)).front();
            r.region.points[2] = {200, 120};
            db::writeTransaction(p.connection(), [&] { roi.updateRegion(r); });
        }
        const json edited = runJson(args);
        QCOMPARE(edited["exported"].get<int>(), 10);
        QCOMPARE(edited["skipped"].get<int>(), 11);

        const fs::path coco = m_root / "roi-coco" / "roi.json";
        const QStringList cocoArgs{"export",   "roi",  "--project", q(copy),
                                   "--format", "coco", "--out",     q(coco)};
        QCOMPARE(runJson(cocoArgs)["exported"].get<int>(), 1);
        QCOMPARE(runJson(cocoArgs)["skipped"].get<int>(), 1);

        {
            db::Project p = db::Project::open(copy);
            p.connection().exec("UPDATE roi_frames SET name = '../x' WHERE frame_number = 4");
        }
        const json hostile = runJson(args, 1);
        QCOMPARE(hostile["failed"].size(), std::size_t(1));
        QCOMPARE(hostile["failed"][0]["item"].get<std::string>(), std::string("../x"));
        QVERIFY(hostile["failed"][0]["error"].get<std::string>().find(
                    "outside the output folder") != std::string::npos);
        QCOMPARE(hostile["skipped"].get<int>(), 10);
        QCOMPARE(hostile["exported"].get<int>(), 1); // annotated_frames.json without the frame
        QVERIFY(!fs::exists(out / "x.png") && !fs::exists(m_root / "x.png"));
    }

private:
    void trainAcp()
    {
        if (!m_acp.empty())
            return;
        m_acp = m_root / "acp.pth";
        const json r = runJson({"train",
                                "acp",
                                "--project",
                                q(m_project),
                                "--out",
                                q(m_acp),
                                "--backbone",
                                "resnet18",
                                "--epochs",
                                "1",
                                "--iters-per-epoch",
                                "1",
                                "--batch",
                                "2",
                                "--threads",
                                "1",
                                "--val-fraction",
                                "0",
                                "--checkpoint-every",
                                "0",
                                "--validation-every",
                                "0",
                                "--max-frames",
                                "40"});
        QVERIFY(!r.is_null());
    }

    void trainStates()
    {
        if (!m_states.empty())
            return;
        m_states = m_root / "tsc.pt";
        const json r = runJson({"train",
                                "states",
                                "--method",
                                "tsc",
                                "--project",
                                q(m_project),
                                "--out",
                                q(m_states),
                                "--epochs",
                                "1",
                                "--batch",
                                "4",
                                "--image-size",
                                "32",
                                "--max-batches",
                                "1",
                                "--threads",
                                "1",
                                "--checkpoint-every",
                                "1",
                                "--keep-every",
                                "0"});
        QVERIFY(!r.is_null());
    }

    QTemporaryDir m_dir;
    fs::path m_root;
    fs::path m_project;
    fs::path m_acp;
    fs::path m_states;
};

QTEST_GUILESS_MAIN(TestExportCommands)
#include "tst_exportcommands.moc"
