// SPDX-License-Identifier: GPL-3.0-or-later
// Sharded batch runs (`--shard K/N` + `handprobe merge-shards`) and resumable inference, on a
// tiny synthetic world (4 videos of 3 s) with tiny, barely trained checkpoints: the shard
// partition, 4-shard mining + embedding merged == unsharded, 4-shard EPIC-ROI evaluation
// merged == unsharded, 3-shard GAO evaluation merged == unsharded (on the shared GAO data),
// completeness checks, `infer --project` killed and resumed, `--keep-going`, and
// `--project-hands`.
#include "core/base/files.h"
#include "core/base/shard.h"
#include "core/base/text.h"
#include "core/io/npy.h"
#include "core/roi/greypng.h"
#include "core/roi/roiregion.h"
#include "db/connection.h"
#include "db/handmask.h"
#include "db/project.h"
#include "db/videorepository.h"

#include "testsupport.h"

#include <QElapsedTimer>
#include <QThread>

#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>

namespace fs = std::filesystem;
using namespace hp;
using nlohmann::json;

namespace {

/// Runs handprobe with --json and returns its parsed output (null on another exit code).
json runJson(const QStringList& args, int expectedExit = 0)
{
    const test::ProcessResult r = test::runHandprobe(args + QStringList{"--json"}, 300000);
    if (r.exitCode != expectedExit) {
        qWarning("handprobe %s: exit %d: %s", qPrintable(args.join(' ')), r.exitCode,
                 qPrintable(r.err));
        return json();
    }
    return r.out.isEmpty() ? json::object() : json::parse(r.out.toStdString());
}

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

std::string bytes(const fs::path& file)
{
    return core::readFile(file);
}

/// Starts `handprobe args` in the background.
std::unique_ptr<QProcess> start(const QStringList& args)
{
    auto p = std::make_unique<QProcess>();
    p->start(QStringLiteral(HP_EXECUTABLE), args);
    return p;
}

/// Runs the commands at the same time (independent shards, as a job array would) and returns
/// their results in order.
std::vector<test::ProcessResult> runAll(const std::vector<QStringList>& commands)
{
    std::vector<std::unique_ptr<QProcess>> processes;
    for (const QStringList& args : commands)
        processes.push_back(start(args));
    std::vector<test::ProcessResult> results;
    for (auto& p : processes) {
        test::ProcessResult r;
        if (p->waitForFinished(300000) && p->exitStatus() == QProcess::NormalExit)
            r.exitCode = p->exitCode();
        r.out = QString::fromUtf8(p->readAllStandardOutput());
        r.err = QString::fromUtf8(p->readAllStandardError());
        results.push_back(std::move(r));
    }
    return results;
}

std::set<std::string> filesIn(const fs::path& dir, const std::string& extension)
{
    std::set<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == extension)
            out.insert(e.path().filename().string());
    return out;
}

} // namespace

class TestShards : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_world = test::path(m_dir, "world");
        QVERIFY(!runJson({"synth", "--out", q(m_world), "--participants", "2",
                          "--videos-per-participant", "2", "--seconds", "3"})
                     .is_null());
        m_whole = importedProject("whole.handprobe");
        m_sharded = test::path(m_dir, "sharded.handprobe");
        fs::copy_file(m_whole, m_sharded); // the importer has closed it: no WAL left
        QVERIFY(!fs::exists(q(m_whole).toStdString() + "-wal"));

        // The whole project mined at once, and three of four shards at the same time.
        const QStringList mine{"mine", "--threads", "1", "--quiet", "--project"};
        std::vector<QStringList> runs{mine + QStringList{q(m_whole)}};
        for (int k = 1; k <= 3; ++k)
            runs.push_back(mine +
                           QStringList{q(m_sharded), "--shard", QStringLiteral("%1/4").arg(k)});
        for (const test::ProcessResult& r : runAll(runs))
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        m_mineWithoutPart4 = test::runHandprobe(
            {"merge-shards", "--kind", "mine", "--project", q(m_sharded), "--shards", "4"});

        // The last shard, and tiny checkpoints: one training step each.
        m_states = test::path(m_dir, "tsc.pt");
        m_acp = test::path(m_dir, "acp.pth");
        const std::vector<QStringList> last{mine + QStringList{q(m_sharded), "--shard", "4/4"},
                                            {"train",
                                             "states",
                                             "--method",
                                             "tsc",
                                             "--project",
                                             q(m_whole),
                                             "--out",
                                             q(m_states),
                                             "--epochs",
                                             "1",
                                             "--max-batches",
                                             "1",
                                             "--batch",
                                             "4",
                                             "--image-size",
                                             "64",
                                             "--checkpoint-every",
                                             "1",
                                             "--keep-every",
                                             "0",
                                             "--threads",
                                             "1",
                                             "--quiet"},
                                            {"train",
                                             "acp",
                                             "--project",
                                             q(m_whole),
                                             "--out",
                                             q(m_acp),
                                             "--epochs",
                                             "1",
                                             "--iters-per-epoch",
                                             "1",
                                             "--batch",
                                             "2",
                                             "--backbone",
                                             "resnet18",
                                             "--val-fraction",
                                             "0",
                                             "--max-frames",
                                             "20",
                                             "--checkpoint-every",
                                             "0",
                                             "--threads",
                                             "1",
                                             "--quiet"}};
        for (const test::ProcessResult& r : runAll(last))
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    }

    /// For the keys each command shards by (video ids, EPIC frame names, image files), the N
    /// parts are pairwise disjoint and their union is every key.
    void partitionCoversEveryKeyOnce_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::addColumn<int>("parts");
        for (const char* kind : {"video", "frame", "image"})
            for (int n : {1, 2, 4, 7, 64})
                QTest::newRow(core::str(kind, " keys in ", n, " parts").c_str()) << kind << n;
    }
    void partitionCoversEveryKeyOnce()
    {
        QFETCH(QString, kind);
        QFETCH(int, parts);
        std::vector<std::string> keys;
        for (int p = 1; p <= 40; ++p)
            for (int v = 1; v <= 12; ++v) {
                const std::string video = core::str(p < 10 ? "P0" : "P", p, v < 10 ? "_0" : "_", v);
                if (kind == "video")
                    keys.push_back(video);
                else if (kind == "frame")
                    keys.push_back(core::str(video, "_frame_", 1000000000 + p * 977 + v * 13));
                else
                    keys.push_back(core::str("crop_", p, "_", v, ".jpg"));
            }
        std::vector<int> owners(keys.size(), 0);
        std::vector<int> sizes(std::size_t(parts), 0);
        for (int k = 1; k <= parts; ++k)
            for (std::size_t i = 0; i < keys.size(); ++i)
                if (core::Shard{k, parts}.contains(keys[i])) {
                    ++owners[i];
                    ++sizes[std::size_t(k - 1)];
                }
        for (std::size_t i = 0; i < keys.size(); ++i)
            QVERIFY2(owners[i] == 1, keys[i].c_str());
        // Roughly balanced: every part of up to 7 gets some of the 480 keys.
        if (parts <= 7)
            for (int size : sizes)
                QVERIFY(size > 0);
    }

    /// merge-shards --kind mine names the videos of a shard that has not run, and accepts
    /// the 4-shard mining once it has.
    void mineShardsAreCheckedForCompleteness()
    {
        QCOMPARE(m_mineWithoutPart4.exitCode, 1);
        // P01_02 and P02_01 hash to part 4 of 4.
        QVERIFY2(m_mineWithoutPart4.err.contains("P01_02 objects: not mined (part 4/4)") &&
                     m_mineWithoutPart4.err.contains("P02_01 hands: not mined (part 4/4)") &&
                     !m_mineWithoutPart4.err.contains("P01_01"),
                 qPrintable(m_mineWithoutPart4.err));
        const json ok =
            runJson({"merge-shards", "--kind", "mine", "--project", q(m_sharded), "--shards", "4"});
        QVERIFY(!ok.is_null());
        QCOMPARE(ok["complete"].get<bool>(), true);
        QCOMPARE(ok["mined"].get<int>(), 4);
    }

    /// Four `embed --shard K/4` runs on the 4-shard mined project, merged, are byte-identical
    /// to one unsharded `embed` of the unsharded project; broken part sets are refused.
    void embedShardsMergeToTheUnshardedFile()
    {
        const QStringList common{"embed", "--checkpoint", q(m_states), "--batch",
                                 "16",    "--threads",    "1"};
        const fs::path whole = test::path(m_dir, "whole-emb.npy");
        const fs::path merged = test::path(m_dir, "emb.npy");
        std::vector<QStringList> runs{
            common + QStringList{"--project", q(m_whole), "--out", q(whole), "--json"}};
        for (int k = 1; k <= 4; ++k)
            runs.push_back(common + QStringList{"--project", q(m_sharded), "--out", q(merged),
                                                "--shard", QStringLiteral("%1/4").arg(k),
                                                "--json"});
        const std::vector<test::ProcessResult> results = runAll(runs);
        for (const test::ProcessResult& r : results)
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const json w = json::parse(results[0].out.toStdString());
        QVERIFY(w["rows"].get<int>() > 0);
        int rows = 0;
        for (int k = 1; k <= 4; ++k) {
            const json part = json::parse(results[std::size_t(k)].out.toStdString());
            QCOMPARE(part["embeddings"].get<std::string>(),
                     test::path(m_dir, core::str("emb.shard", k, "of4.npy").c_str()).string());
            rows += part["rows"].get<int>();
        }
        QCOMPARE(rows, w["rows"].get<int>());
        const json m = runJson({"merge-shards", "--kind", "embed", "--out", q(merged), "--shards",
                                "4", "--project", q(m_sharded)});
        QVERIFY(!m.is_null());
        QCOMPARE(m["rows"].get<int>(), rows);
        QVERIFY(bytes(merged) == bytes(whole));
        QVERIFY(bytes(test::path(m_dir, "emb.index.csv")) ==
                bytes(test::path(m_dir, "whole-emb.index.csv")));

        const auto part = [&](int k) {
            return q(test::path(m_dir, core::str("emb.shard", k, "of4.npy").c_str()));
        };
        const auto refused = [&](const QStringList& parts, const QString& why) {
            const test::ProcessResult r =
                test::runHandprobe(QStringList{"merge-shards", "--kind", "embed", "--out",
                                               q(test::path(m_dir, "x.npy"))} +
                                   parts);
            QCOMPARE(r.exitCode, 1);
            QVERIFY2(r.err.contains(why), qPrintable(r.err));
            QVERIFY(!fs::exists(test::path(m_dir, "x.npy")));
        };
        refused({part(1), part(2), part(3)}, "missing part(s) 4/4");
        refused({part(1), part(2), part(3), part(4), part(2)}, "is part 2/4 again");

        // A part of another job: a copy of part 4 whose manifest names another checkpoint.
        for (const char* ext : {".npy", ".index.csv"})
            fs::copy_file(test::path(m_dir, core::str("emb.shard4of4", ext).c_str()),
                          test::path(m_dir, core::str("other.shard4of4", ext).c_str()));
        json manifest = json::parse(bytes(test::path(m_dir, "emb.shard4of4.part.json")));
        manifest["checkpoint"] = "/elsewhere/other.pt";
        core::writeFileAtomic(test::path(m_dir, "other.shard4of4.part.json"), manifest.dump());
        refused({part(1), part(2), part(3), q(test::path(m_dir, "other.shard4of4.npy"))},
                "other embedding settings or checkpoint");
        manifest["shard"] = "4/5";
        core::writeFileAtomic(test::path(m_dir, "other.shard4of4.part.json"), manifest.dump());
        refused({part(1), part(2), part(3), q(test::path(m_dir, "other.shard4of4.npy"))},
                "not of 4 parts");
    }

    /// Four `eval roi --shard K/4` parts merge into exactly the unsharded report, stored in
    /// the project like an unsharded run.
    void evalShardsMergeToTheUnshardedMetric()
    {
        const fs::path root = test::path(m_dir, "roi");
        writeRoiBenchmark(root, 13);
        const QStringList common{"eval",      "roi",
                                 "--gt",      q(root / "roi-data"),
                                 "--frames",  q(root / "annotated_frames.json"),
                                 "--pred",    q(root / "pred"),
                                 "--split",   "test",
                                 "--blur",    "25",
                                 "--threads", "1"};
        const fs::path partial = root / "part.json";
        std::vector<QStringList> runs{common + QStringList{"--json"}};
        for (int k = 1; k <= 4; ++k)
            runs.push_back(common + QStringList{"--shard", QStringLiteral("%1/4").arg(k),
                                                "--partial", q(partial)});
        const std::vector<test::ProcessResult> results = runAll(runs);
        for (const test::ProcessResult& r : results)
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const json whole = json::parse(results[0].out.toStdString());
        const json merged = runJson({"merge-shards", "--kind", "eval", "--base", q(partial),
                                     "--shards", "4", "--project", q(m_whole)});
        QVERIFY(!merged.is_null());
        QCOMPARE(merged.dump(), whole.dump());
        {
            db::Project project = db::Project::open(m_whole, /*readOnly=*/true);
            db::Statement st = project.connection().prepare(
                "SELECT benchmark, split, result FROM eval_runs ORDER BY id DESC LIMIT 1");
            QVERIFY(st.step());
            QCOMPARE(st.columnText(0), std::string("roi"));
            QCOMPARE(st.columnText(1), std::string("test"));
            QCOMPARE(json::parse(st.columnText(2)).dump(), whole.dump());
        }

        const auto part = [&](int k) { return q(root / core::str("part.shard", k, "of4.json")); };
        test::ProcessResult r = test::runHandprobe(
            {"merge-shards", "--kind", "eval", part(1), part(2), part(3), part(3)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("is part 3/4 again"), qPrintable(r.err));
        r = test::runHandprobe(common + QStringList{"--shard", "2/4"});
        QCOMPARE(r.exitCode, 2); // a shard without --partial
    }

    /// Three `eval gao --shard K/3` parts (per-object scores) merge into exactly the
    /// unsharded GAO report; a missing part is named.
    void gaoShardsMergeToTheUnshardedMetric()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        const fs::path gao = test::sharedDataDir() / "gao";
        const fs::path pred = test::path(m_dir, "gao-pred");
        fs::create_directories(pred);
        const json split = json::parse(core::readFile(gao / "annotated_frames.json"));
        std::mt19937 random(5);
        std::uniform_real_distribution<float> score(0.f, 1.f);
        for (const json& name : split.at("val_images")) {
            std::vector<float> values(12 * 20 * 33);
            for (float& v : values)
                v = score(random);
            const std::string stem = fs::path(name.get<std::string>()).stem().string();
            core::writeNpy(pred / ("final_" + stem + ".npy"),
                           core::NdArray::from<float>({12, 20, 33}, values));
        }
        const QStringList common{"eval",  "gao",     "--dataset", q(gao),      "--pred",
                                 q(pred), "--split", "val",       "--threads", "1"};
        const fs::path partial = test::path(m_dir, "gao-part.json");
        std::vector<QStringList> runs{common + QStringList{"--json"}};
        for (int k = 1; k <= 3; ++k)
            runs.push_back(common + QStringList{"--shard", QStringLiteral("%1/3").arg(k),
                                                "--partial", q(partial)});
        const std::vector<test::ProcessResult> results = runAll(runs);
        for (const test::ProcessResult& r : results)
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const json whole = json::parse(results[0].out.toStdString());
        const json merged =
            runJson({"merge-shards", "--kind", "eval", "--base", q(partial), "--shards", "3"});
        QVERIFY(!merged.is_null());
        QCOMPARE(merged.dump(), whole.dump());

        const auto part = [&](int k) {
            return q(test::path(m_dir, core::str("gao-part.shard", k, "of3.json").c_str()));
        };
        const test::ProcessResult r =
            test::runHandprobe({"merge-shards", "--kind", "eval", part(1), part(2)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("missing part(s) 3/3"), qPrintable(r.err));
    }

    /// `infer roi --project` killed mid-run and run again ends with files byte-equal to an
    /// uninterrupted run, computing only what was missing.
    void inferResumesAfterAKill()
    {
        const QStringList common{"infer",     "roi",     "--checkpoint", q(m_acp),   "--project",
                                 q(m_whole),  "--video", "P01_01",       "--frames", "0-7",
                                 "--scales",  "64",      "--grid",       "3x2",      "--no-cache",
                                 "--threads", "1",       "--quiet"};
        // The uninterrupted run goes on beside the one that is killed.
        const fs::path reference = test::path(m_dir, "maps-reference");
        auto whole = start(common + QStringList{"--out", q(reference)});
        const fs::path resumed = test::path(m_dir, "maps-resumed");
        auto p = start(common + QStringList{"--out", q(resumed)});
        QElapsedTimer timer;
        timer.start();
        while (filesIn(resumed, ".png").size() < 2 && timer.elapsed() < 120000 &&
               p->state() != QProcess::NotRunning)
            QThread::msleep(5);
        p->kill(); // SIGKILL
        p->waitForFinished();
        QVERIFY(whole->waitForFinished(300000));
        QVERIFY2(whole->exitCode() == 0, whole->readAllStandardError().constData());
        QCOMPARE(filesIn(reference, ".png").size(), std::size_t(8));
        const std::size_t before = filesIn(resumed, ".png").size();
        if (before == 8)
            QSKIP("the run finished before it could be killed");
        QVERIFY(before >= 2);

        const json r = runJson(common + QStringList{"--out", q(resumed)});
        QVERIFY(!r.is_null());
        QCOMPARE(r["skipped"].get<std::size_t>(), before);
        QCOMPARE(filesIn(resumed, ".png"), filesIn(reference, ".png"));
        for (const std::string& f : filesIn(reference, ".png"))
            QVERIFY2(bytes(resumed / f) == bytes(reference / f), f.c_str());
        // No temporary file of the killed write is left behind as a map.
        QCOMPARE(filesIn(resumed, ".png").size(), std::size_t(8));
    }

    /// `infer roi --project-hands` filters each frame with the hands the project stores
    /// (db::storedHandMask, as the heatmap view does): its maps are byte-equal to a run given
    /// those masks as files, and differ from an unmasked run. It needs --project.
    void inferFiltersTheProjectsHands()
    {
        const fs::path masks = test::path(m_dir, "hand-masks");
        fs::create_directories(masks);
        const std::vector<std::int64_t> frames{10, 40, 70};
        {
            db::Project project = db::Project::open(m_whole);
            const db::VideoRecord video =
                *db::VideoRepository(project.connection()).findByCode("P01_01");
            int withHands = 0;
            for (const std::int64_t index : frames) {
                const cv::Mat mask = db::storedHandMask(project.connection(), "P01_01", index,
                                                        {video.width, video.height});
                if (mask.empty())
                    continue;
                ++withHands;
                core::writeFileAtomic(masks / (core::roiFrameName("P01_01", index) + ".png"),
                                      core::encodeGreyPng(mask));
            }
            QVERIFY2(withHands > 0, "the synth video has confident hands in these frames");
        }
        const QStringList common{"infer",     "roi",      "--checkpoint", q(m_acp),
                                 "--project", q(m_whole), "--video",      "P01_01",
                                 "--frames",  "10,40,70", "--scales",     "64",
                                 "--grid",    "3x2",      "--no-cache",   "--npy",
                                 "--threads", "1",        "--quiet"};
        const fs::path hands = test::path(m_dir, "maps-hands");
        const fs::path files = test::path(m_dir, "maps-hand-files");
        const fs::path plain = test::path(m_dir, "maps-plain");
        QVERIFY(!runJson(common + QStringList{"--project-hands", "--out", q(hands)}).is_null());
        QVERIFY(
            !runJson(common + QStringList{"--hand-mask", q(masks), "--out", q(files)}).is_null());
        QVERIFY(!runJson(common + QStringList{"--out", q(plain)}).is_null());
        QCOMPARE(filesIn(hands, ".npy").size(), frames.size());
        QCOMPARE(filesIn(hands, ".npy"), filesIn(files, ".npy"));
        int changed = 0;
        for (const std::string& f : filesIn(hands, ".npy")) {
            QVERIFY2(bytes(hands / f) == bytes(files / f), f.c_str());
            changed += bytes(hands / f) != bytes(plain / f);
        }
        QVERIFY(changed > 0);
        const json manifest = json::parse(bytes(hands / "handprobe-infer.json"));
        QCOMPARE(manifest["settings"]["hand_mask"].get<std::string>(),
                 std::string("<project hands>"));

        const test::ProcessResult r = test::runHandprobe(
            {"infer", "roi", "--checkpoint", q(m_acp), "--image", q(masks / "x.png"),
             "--project-hands", "--out", q(test::path(m_dir, "maps-image"))});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("--project-hands: needs --project"), qPrintable(r.err));
    }

    /// Sharded inference over every video (2 parts): merge-shards lists missing parts and
    /// files.
    void inferShardsAreCheckedForCompleteness()
    {
        const fs::path out = test::path(m_dir, "maps-sharded");
        const QStringList common{"infer",    "roi",      "--checkpoint", q(m_acp),    "--project",
                                 q(m_whole), "--frames", "0-2",          "--scales",  "64",
                                 "--grid",   "3x2",      "--no-cache",   "--threads", "1",
                                 "--out",    q(out)};
        const QStringList merge{"merge-shards", "--kind", "infer", "--project",
                                q(m_whole),     "--out",  q(out)};
        const json first = runJson(common + QStringList{"--shard", "1/2"});
        QVERIFY(!first.is_null());
        test::ProcessResult m = test::runHandprobe(merge);
        QCOMPARE(m.exitCode, 1);
        QVERIFY2(m.err.contains("missing part(s) 2/2"), qPrintable(m.err));
        const json second = runJson(common + QStringList{"--shard", "2/2"});
        QVERIFY(!second.is_null());
        QCOMPARE(first["frames"].size() + second["frames"].size(), std::size_t(12)); // 4 x 3
        const json ok = runJson(merge);
        QVERIFY(!ok.is_null());
        QCOMPARE(ok["done"].get<int>(), 12);

        const std::string gone = *filesIn(out, ".png").begin();
        fs::remove(out / gone);
        m = test::runHandprobe(merge);
        QCOMPARE(m.exitCode, 1);
        QVERIFY2(m.err.contains(QString::fromStdString("missing " + gone)), qPrintable(m.err));
    }

    /// A video whose file is gone: the run stops at its first frame with an error naming it,
    /// or with --keep-going reports each of its frames and finishes the others (exit 1).
    void keepGoingReportsTheFailedFrames()
    {
        const fs::path media = test::path(m_dir, "media");
        fs::create_directories(media / "P01");
        for (const char* v : {"P01_01", "P01_02"})
            fs::copy_file(m_world / "videos" / "P01" / core::str(v, ".mp4"),
                          media / "P01" / core::str(v, ".mp4"));
        const fs::path project = test::path(m_dir, "broken.handprobe");
        QVERIFY(!runJson({"project", "create", q(project)}).is_null());
        QVERIFY(!runJson({"import", "videos", "--project", q(project), q(media)}).is_null());
        fs::remove(media / "P01" / "P01_01.mp4");

        const QStringList common{"infer",    "roi",      "--checkpoint", q(m_acp),    "--project",
                                 q(project), "--frames", "0-1",          "--scales",  "64",
                                 "--grid",   "3x2",      "--no-cache",   "--threads", "1"};
        const fs::path stopped = test::path(m_dir, "maps-stopped");
        test::ProcessResult r = test::runHandprobe(common + QStringList{"--out", q(stopped)});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("P01_01_frame_0000000001") && r.err.contains("P01_01.mp4"),
                 qPrintable(r.err));
        QCOMPARE(r.err.trimmed().count('\n'), 0);
        QVERIFY(filesIn(stopped, ".png").empty());

        const fs::path kept = test::path(m_dir, "maps-kept");
        r = test::runHandprobe(common + QStringList{"--out", q(kept), "--keep-going"});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("failed P01_01_frame_0000000001") &&
                     r.err.contains("failed P01_01_frame_0000000002"),
                 qPrintable(r.err));
        QCOMPARE(filesIn(kept, ".png"),
                 (std::set<std::string>{"final_P01_02_frame_0000000001.png",
                                        "final_P01_02_frame_0000000002.png"}));
    }

private:
    /// A new project with the world's videos and detections imported.
    fs::path importedProject(const char* name)
    {
        const fs::path file = test::path(m_dir, name);
        if (runJson({"project", "create", q(file)}).is_null() ||
            runJson({"import", "videos", "--project", q(file), q(m_world / "videos")}).is_null() ||
            runJson({"import", "detections", "--format", "epic-hoa", "--project", q(file),
                     q(m_world / "hand-objects")})
                .is_null())
            qFatal("could not import the synthetic world into %s", file.c_str());
        return file;
    }

    /// A small EPIC-ROI layout under `root`: `frames` test frames of 384x216 with random
    /// masks (every GT value) and random predictions.
    static void writeRoiBenchmark(const fs::path& root, int frames)
    {
        std::mt19937 random(7);
        json names = json::array();
        for (int f = 0; f < frames; ++f) {
            const std::string name = core::str("P0", 1 + f % 3, "_1", f, "_frame_00000", 100 + f);
            names.push_back(name + ".png");
            cv::Mat gt(216, 384, CV_8UC1);
            const unsigned char values[] = {0, 0, 0, 64, 128, 255, 255};
            for (int y = 0; y < gt.rows; ++y)
                for (int x = 0; x < gt.cols; ++x)
                    gt.at<unsigned char>(y, x) = values[(x / 24 + y / 24 + f + random() % 2) % 7];
            cv::Mat pred(216, 384, CV_8UC1);
            cv::randu(pred, 0, 256);
            pred.setTo(255, (gt == 255) & (pred > 100));
            for (const char* cat : {"1", "2", "3", "4", "1234"})
                for (const char* slack : {"0", "20"}) {
                    const fs::path dir = root / "roi-data" / core::str("GT", slack, "_cat", cat);
                    fs::create_directories(dir);
                    core::writeFileAtomic(dir / (name + ".png"), core::encodeGreyPng(gt));
                }
            fs::create_directories(root / "pred");
            core::writeFileAtomic(root / "pred" / ("final_" + name + ".png"),
                                  core::encodeGreyPng(pred));
        }
        core::writeFileAtomic(root / "annotated_frames.json",
                              json{{"val_images", json::array()}, {"test_images", names}}.dump());
    }

    QTemporaryDir m_dir;
    fs::path m_world;
    fs::path m_whole;   ///< mined unsharded
    fs::path m_sharded; ///< a copy of the imported project, mined by `mine --shard K/4`
    test::ProcessResult m_mineWithoutPart4; ///< merge-shards --kind mine before part 4 ran
    fs::path m_states;                      ///< a `train states` checkpoint after one step
    fs::path m_acp;                         ///< a `train acp` checkpoint after one step
};

QTEST_GUILESS_MAIN(TestShards)
#include "tst_shards.moc"
