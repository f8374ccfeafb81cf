// SPDX-License-Identifier: GPL-3.0-or-later
// Long jobs under faults, through the real `handprobe` process: `train states`, `train acp`
// and `train grasp` SIGKILLed after their first checkpoint and resumed end with the weights and
// loss curve of an uninterrupted run; `mine` and `import detections` report the item that failed (a
// video cut off in the middle, a missing pickle, a full disk while writing strips) and stop cleanly
// or, with --keep-going, go on with the others. docs/reliability.md lists the figures.
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/video/videoreader.h"
#include "core/video/videowriter.h"
#include "db/connection.h"
#include "db/project.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/states/detail/checkpoint.h"

#include "gun71fixture.h"
#include "testsupport.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/core/mat.hpp>

#include <csignal>
#include <sys/resource.h>

#include <algorithm>
#include <functional>
#include <map>

using namespace hp;
namespace fs = std::filesystem;

namespace {

/// Weights may differ by this much (absolute, per element) between a resumed and an
/// uninterrupted run, losses by this much relative. Training on one CPU thread with the same
/// seed is deterministic, so the runs are in fact identical; the tolerance only leaves room for
/// a BLAS that reorders sums between processes.
constexpr double kWeightTolerance = 1e-6;
constexpr double kLossTolerance = 1e-6;

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

QJsonObject jsonOf(const test::ProcessResult& r)
{
    return QJsonDocument::fromJson(r.out.toUtf8()).object();
}

/// Runs handprobe and fails the test (from the calling test function) unless it exits `code`.
#define RUN_EXPECT(result, code, ...)                                                              \
    const test::ProcessResult result = test::runHandprobe(__VA_ARGS__);                            \
    QVERIFY2(result.exitCode == (code),                                                            \
             qPrintable(QStringLiteral("exit %1: %2").arg(result.exitCode).arg(result.err)))

/// Starts handprobe with `args`, waits until one of `files` exists (polled every 2 ms, so the
/// kill lands right after the checkpoint, not after a fixed sleep) and SIGKILLs it. Returns the
/// milliseconds from start to kill, or -1 when the process ended before any file appeared.
qint64 killAfterFile(const QStringList& args, const std::vector<fs::path>& files)
{
    QProcess child;
    child.start(QStringLiteral(HP_EXECUTABLE), args);
    if (!child.waitForStarted())
        return -1;
    QElapsedTimer timer;
    timer.start();
    const auto anyExists = [&] {
        return std::any_of(files.begin(), files.end(), [](const fs::path& f) {
            std::error_code ec;
            return fs::exists(f, ec);
        });
    };
    while (!anyExists()) {
        if (child.waitForFinished(2) || timer.elapsed() > 120000) {
            child.kill();
            child.waitForFinished();
            return -1;
        }
    }
    const qint64 at = timer.elapsed();
    ::kill(pid_t(child.processId()), SIGKILL);
    child.waitForFinished();
    return child.exitStatus() == QProcess::CrashExit ? at : -1;
}

/// The "loss" series of every job of `kind`, step -> value (the jobs in order of creation).
std::vector<std::map<std::int64_t, double>> lossCurves(const fs::path& project,
                                                       const std::string& kind)
{
    db::Project p = db::Project::open(project, /*readOnly=*/true);
    db::Statement st =
        p.connection().prepare("SELECT m.job_id, m.step, m.value FROM job_metrics m JOIN jobs j "
                               "ON j.id = m.job_id WHERE j.kind = ? AND m.series = 'loss' "
                               "ORDER BY m.job_id, m.step");
    st.bind(1, kind);
    std::vector<std::map<std::int64_t, double>> out;
    std::int64_t job = -1;
    while (st.step()) {
        if (st.columnInt(0) != job) {
            job = st.columnInt(0);
            out.emplace_back();
        }
        out.back()[st.columnInt(1)] = st.columnDouble(2);
    }
    return out;
}

/// The stored config (jobs.config) of every job of `kind`, in order of creation.
std::vector<QJsonObject> jobConfigs(const fs::path& project, const std::string& kind)
{
    db::Project p = db::Project::open(project, /*readOnly=*/true);
    db::Statement st = p.connection().prepare("SELECT config FROM jobs WHERE kind = ? ORDER BY id");
    st.bind(1, kind);
    std::vector<QJsonObject> out;
    while (st.step())
        out.push_back(
            QJsonDocument::fromJson(QByteArray::fromStdString(st.columnText(0))).object());
    return out;
}

/// The largest relative difference between the uninterrupted curve and the interrupted runs'
/// curves at the same steps; -1 when a step of `straight` is in none of `pieces` or a piece
/// has a step `straight` lacks.
double lossDifference(const std::map<std::int64_t, double>& straight,
                      const std::vector<std::map<std::int64_t, double>>& pieces)
{
    double worst = 0;
    std::map<std::int64_t, int> seen;
    for (const auto& piece : pieces)
        for (const auto& [step, value] : piece) {
            const auto it = straight.find(step);
            if (it == straight.end())
                return -1;
            worst = std::max(worst,
                             std::abs(value - it->second) / std::max(1e-12, std::abs(it->second)));
            ++seen[step];
        }
    return seen.size() == straight.size() ? worst : -1;
}

/// The largest absolute difference between same-named tensors; -1 when names or shapes differ.
double weightDifference(const ml::detail::NamedTensors& x, const ml::detail::NamedTensors& y)
{
    if (x.size() != y.size())
        return -1;
    double worst = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (x[i].first != y[i].first || !x[i].second.sizes().equals(y[i].second.sizes()))
            return -1;
        if (x[i].second.numel() == 0)
            continue;
        const torch::Tensor a = x[i].second.to(torch::kDouble);
        const torch::Tensor b = y[i].second.to(torch::kDouble);
        worst = std::max(worst, (a - b).abs().max().item<double>());
    }
    return worst;
}

/// Rows of `sql` (an integer) in `project`.
std::int64_t count(const fs::path& project, const std::string& sql)
{
    db::Project p = db::Project::open(project, /*readOnly=*/true);
    return p.connection().queryInt(sql);
}

std::int64_t filesUnder(const fs::path& dir)
{
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return 0;
    std::int64_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        n += e.is_regular_file() ? 1 : 0;
    return n;
}

/// Re-encodes `mp4` as Matroska, whose frames stay readable up to a cut (an mp4 written here
/// has its index at the end, so a cut one does not open at all).
void writeMkv(const fs::path& mp4, const fs::path& mkv)
{
    const auto reader = core::VideoReader::open(mp4);
    core::VideoWriterOptions options;
    options.fpsNumerator = reader->info().fpsNumerator;
    options.fpsDenominator = reader->info().fpsDenominator;
    core::VideoWriter writer(mkv, reader->info().width, reader->info().height, options);
    cv::Mat frame;
    while (reader->readNext(frame))
        writer.write(frame);
    writer.finish();
}

} // namespace

class TestJobFaults : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    fs::path m_world;   ///< the synthetic world: videos/P01/P01_0k.mp4, hand-objects/P01/...
    fs::path m_trained; ///< a project with the world imported and mined, to train on

    fs::path path(const std::string& name) const { return test::path(m_dir, name.c_str()); }

    /// A new project with the world's videos of `videos` and the detections of `detections`
    /// imported (folders; the defaults are the world's).
    fs::path makeProject(const std::string& name, const fs::path& videos = {},
                         const fs::path& detections = {})
    {
        const fs::path file = path(name + ".handprobe");
        const auto create = test::runHandprobe({"project", "create", q(file)});
        if (create.exitCode != 0)
            return {};
        const auto v = test::runHandprobe({"import", "videos", "--project", q(file),
                                           q(videos.empty() ? m_world / "videos" : videos)});
        const auto d = test::runHandprobe(
            {"import", "detections", "--format", "epic-hoa", "--project", q(file),
             q(detections.empty() ? m_world / "hand-objects" : detections)});
        return v.exitCode == 0 && d.exitCode == 0 ? file : fs::path();
    }

    /// The ACP / GUN-71 kill test: `args(out, snapshotEvery)` runs 2 epochs once straight
    /// (no snapshots, into straight-NAME.pth), once SIGKILLed right after its first
    /// .resume file and resumed from it (split-NAME.pth). The resumed run must report
    /// resumed_from_epoch 1 and end with the straight run's weights, steps and per-step losses
    /// (jobs of `jobKind`: straight, killed, resumed). `killedJob` receives the killed job's
    /// stored config. Failures are reported through QTest: check QTest::currentTestFailed().
    void killResumeAndCompare(const std::function<QStringList(const fs::path&, int)>& args,
                              const std::string& name, ml::CheckpointKind kind,
                              const std::string& jobKind, QJsonObject& killedJob)
    {
        const fs::path straight = path("straight-" + name + ".pth");
        QElapsedTimer timer;
        timer.start();
        RUN_EXPECT(full, 0, args(straight, 0));
        const qint64 fullMs = timer.elapsed();

        const fs::path split = path("split-" + name + ".pth");
        const qint64 killedAt = killAfterFile(args(split, 1), {ml::resumePath(split)});
        QVERIFY2(killedAt >= 0, "the run ended before its first resume file could be seen");
        QVERIFY2(!fs::exists(split), "killed after the run had finished");
        const int keptEpochs = ml::readModelCheckpointInfo(ml::resumePath(split)).epoch;
        QCOMPARE(keptEpochs, 1);

        RUN_EXPECT(resumed, 0,
                   QStringList(args(split, 1))
                       << QStringLiteral("--resume") << q(ml::resumePath(split)));
        QCOMPARE(jsonOf(resumed)[QStringLiteral("resumed_from_epoch")].toInt(), keptEpochs);
        QCOMPARE(jsonOf(resumed)[QStringLiteral("epochs")].toInt(), 2);

        const auto x = ml::detail::readModelCheckpoint(straight, kind);
        const auto y = ml::detail::readModelCheckpoint(split, kind);
        const double weights = weightDifference(x.model, y.model);
        QVERIFY2(weights >= 0 && weights <= kWeightTolerance, qPrintable(QString::number(weights)));
        QCOMPARE(y.info.epoch, 2);
        QCOMPARE(y.info.step, x.info.step);

        const auto curves = lossCurves(m_trained, jobKind);
        QCOMPARE(curves.size(), std::size_t(3));
        const double loss = lossDifference(curves[0], {curves[1], curves[2]});
        QVERIFY2(loss >= 0 && loss <= kLossTolerance, qPrintable(QString::number(loss)));
        killedJob = jobConfigs(m_trained, jobKind)[1];
        qInfo("%s: %lld steps, uninterrupted %lld ms; killed at %lld ms after %d of 2 epochs, "
              "resumed: max weight difference %g, max loss difference %g",
              jobKind.c_str(), qlonglong(x.info.step), fullMs, killedAt, keptEpochs, weights, loss);
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_world = path("world");
        RUN_EXPECT(synth, 0,
                   {"synth", "--out", q(m_world), "--participants", "1", "--videos-per-participant",
                    "3", "--seconds", "3", "--seed", "5"});
        m_trained = makeProject("trained");
        QVERIFY(!m_trained.empty());
        RUN_EXPECT(mine, 0, {"mine", "--project", q(m_trained), "--json"});
        QVERIFY2(jsonOf(mine)[QStringLiteral("object_tracks")].toInt() > 0, qPrintable(mine.out));
    }

    /// `train states` SIGKILLed right after its first interval checkpoint, then --resume:
    /// the final weights and the per-step loss curve equal those of an uninterrupted run that
    /// wrote no checkpoint before its end (so saving and loading change nothing either).
    void trainStatesResumesAfterSigkill()
    {
        const auto args = [&](const fs::path& out, int checkpointEvery = 1) {
            return QStringLiteral("train states --method tsc --epochs 3 --batch 4 --image-size 32 "
                                  "--max-batches 2 --keep-every 0 "
                                  "--threads 1 --workers 1 --seed 11 --json")
                       .split(QLatin1Char(' '))
                   << "--project" << q(m_trained) << "--out" << q(out) << "--checkpoint-every"
                   << QString::number(checkpointEvery);
        };
        const fs::path straight = path("straight-states.pt");
        QElapsedTimer timer;
        timer.start();
        RUN_EXPECT(full, 0, args(straight, 0)); // no checkpoint until the end
        const qint64 fullMs = timer.elapsed();

        const fs::path split = path("split-states.pt");
        const qint64 killedAt = killAfterFile(args(split), {ml::intervalCheckpointPath(split, 0),
                                                            ml::intervalCheckpointPath(split, 1)});
        QVERIFY2(killedAt >= 0, "the run ended before its first checkpoint could be seen");
        QVERIFY2(!fs::exists(split), "killed after the run had finished");
        const std::optional<fs::path> last = ml::latestCheckpoint(split);
        QVERIFY(last);
        const int keptEpochs = ml::readCheckpointInfo(*last).epoch;
        QVERIFY(keptEpochs >= 1 && keptEpochs < 3);

        QStringList resume = args(split);
        resume << QStringLiteral("--resume");
        RUN_EXPECT(resumed, 0, resume);
        QCOMPARE(jsonOf(resumed)[QStringLiteral("resumed_from_epoch")].toInt(), keptEpochs);

        const ml::detail::CheckpointData x = ml::detail::readCheckpoint(straight);
        const ml::detail::CheckpointData y = ml::detail::readCheckpoint(split);
        const double object = weightDifference(x.object, y.object);
        QVERIFY2(object >= 0 && object <= kWeightTolerance, qPrintable(QString::number(object)));
        QCOMPARE(y.info.epoch, 3);
        QCOMPARE(y.info.step, x.info.step);
        QCOMPARE(y.info.trainLoss.size(), x.info.trainLoss.size());
        for (std::size_t e = 0; e < x.info.trainLoss.size(); ++e)
            QVERIFY(std::abs(y.info.trainLoss[e] - x.info.trainLoss[e]) <=
                    kLossTolerance * std::abs(x.info.trainLoss[e]));

        // Job 1 is the straight run, 2 the killed one, 3 the resumed one.
        const auto curves = lossCurves(m_trained, "train-states");
        QCOMPARE(curves.size(), std::size_t(3));
        const double loss = lossDifference(curves[0], {curves[1], curves[2]});
        QVERIFY2(loss >= 0 && loss <= kLossTolerance, qPrintable(QString::number(loss)));
        qInfo("train states: %lld steps, uninterrupted %lld ms; killed at %lld ms after %d of 3 "
              "epochs, resumed: max weight difference %g, max loss difference %g",
              qlonglong(x.info.step), fullMs, killedAt, keptEpochs, object, loss);
    }

    /// `train acp` SIGKILLed right after its first resume file, then --resume that file: the
    /// final model and the per-step loss curve equal an uninterrupted run's (one that wrote
    /// no snapshot or resume file). Two epochs, not three: each epoch writes a 190 MB resume
    /// file and a 60 MB snapshot of the ResNet-18.
    void trainAcpResumesAfterSigkill()
    {
        const auto args = [&](const fs::path& out, int checkpointEvery) {
            return QStringLiteral("train acp --epochs 2 --iters-per-epoch 2 --batch 4 "
                                  "--backbone resnet18 --threads 1 --seed 11 --no-hand-hiding "
                                  "--validation-every 0 --val-fraction 0 --max-frames 40 --json")
                       .split(QLatin1Char(' '))
                   << "--project" << q(m_trained) << "--out" << q(out) << "--checkpoint-every"
                   << QString::number(checkpointEvery);
        };
        QJsonObject killedJob;
        killResumeAndCompare(args, "acp", ml::CheckpointKind::Acp, "train-acp", killedJob);
        if (QTest::currentTestFailed())
            return;
        // The killed job's row names its output, which the GUI's Resume continues from, and
        // its ablation as the flag that asks for it again.
        QCOMPARE(killedJob[QStringLiteral("out")].toString(), q(path("split-acp.pth")));
        QVERIFY(killedJob[QStringLiteral("no_hand_hiding")].toBool());
    }

    /// `train grasp` the same way (GUN-71 crops of three classes and two subjects, L_t on the
    /// project's hand tracks); the finished file then has no epochs left to resume.
    void trainGraspResumesAfterSigkill()
    {
        const fs::path gun = path("gun71");
        QVERIFY(test::writeSyntheticGun71(gun));
        const auto args = [&](const fs::path& out, int snapshotEvery) {
            return QStringLiteral("train grasp --epochs 2 --batches-per-epoch 2 --batch 4 "
                                  "--threads 1 --seed 11 --val-subject S2 --json")
                       .split(QLatin1Char(' '))
                   << "--gun71" << q(gun) << "--hand-tracks" << q(m_trained) << "--out" << q(out)
                   << "--snapshot-every" << QString::number(snapshotEvery);
        };
        QJsonObject killedJob;
        killResumeAndCompare(args, "grasp", ml::CheckpointKind::Grasp, "train-grasp", killedJob);
        if (QTest::currentTestFailed())
            return;
        const fs::path split = path("split-grasp.pth");
        QCOMPARE(killedJob[QStringLiteral("out")].toString(), q(split));
        QCOMPARE(killedJob[QStringLiteral("gun71")].toString(), q(gun));
        QCOMPARE(killedJob[QStringLiteral("no_adaptation")].toBool(), false);
        QVERIFY(killedJob[QStringLiteral("adaptation")].toBool()); // L_t was on

        RUN_EXPECT(done, 1, QStringList(args(split, 1)) << "--resume" << q(split));
        QVERIFY2(done.err.contains(QStringLiteral("--epochs")), qPrintable(done.err));
    }

    /// P01_02 is cut off in the middle. Without --keep-going, mining stops there: P01_01 is
    /// mined, P01_02 is reported with the frame where decoding failed and has no tracks or
    /// strips, P01_03 is untouched. With --keep-going, P01_03 is mined as well.
    void mineReportsATruncatedVideo()
    {
        const fs::path videos = path("cut-videos");
        fs::create_directories(videos / "P01");
        for (const char* code : {"P01_01", "P01_03"})
            fs::copy_file(m_world / "videos" / "P01" / (std::string(code) + ".mp4"),
                          videos / "P01" / (std::string(code) + ".mp4"));
        const fs::path cut = videos / "P01" / "P01_02.mkv";
        writeMkv(m_world / "videos" / "P01" / "P01_02.mp4", cut);
        const fs::path project = makeProject("cut", videos);
        QVERIFY(!project.empty());
        // Cut in half after the import, as a failing disk or copy would leave it.
        const std::string bytes = core::readFile(cut);
        core::writeFileAtomic(cut, bytes.substr(0, bytes.size() / 2));

        const auto minedVideo = [&](const char* code) {
            return count(project, std::string("SELECT count(*) FROM mining_runs r JOIN videos v "
                                              "ON v.id = r.video_id WHERE v.code = '") +
                                      code + "'");
        };
        const fs::path strips = fs::path(project).replace_extension(".data") / "strips";
        RUN_EXPECT(stop, 1, {"mine", "--project", q(project), "--threads", "1"});
        QVERIFY2(stop.err.contains(QStringLiteral("failed P01_02: ")) &&
                     stop.err.contains(q(cut)) && stop.err.contains(QStringLiteral("frame")),
                 qPrintable(stop.err));
        QVERIFY2(stop.err.contains(QStringLiteral("1 videos not mined")), qPrintable(stop.err));
        QVERIFY(minedVideo("P01_01") > 0);
        QCOMPARE(minedVideo("P01_02"), 0);
        QCOMPARE(minedVideo("P01_03"), 0);
        QCOMPARE(filesUnder(strips / "P01_02"), 0);
        QCOMPARE(filesUnder(strips / "P01_03"), 0);
        QVERIFY(filesUnder(strips / "P01_01") > 0);

        RUN_EXPECT(go, 1, {"mine", "--project", q(project), "--keep-going", "--json"});
        const QJsonObject s = jsonOf(go);
        QCOMPARE(s[QStringLiteral("mined")].toInt(), 1);
        QCOMPARE(s[QStringLiteral("not_mined")].toInt(), 0);
        const QJsonArray failed = s[QStringLiteral("failed")].toArray();
        QCOMPARE(failed.size(), 1);
        QCOMPARE(failed[0].toObject()[QStringLiteral("video")].toString(),
                 QStringLiteral("P01_02"));
        QVERIFY(minedVideo("P01_03") > 0);
        QCOMPARE(minedVideo("P01_02"), 0);
        QCOMPARE(count(project, "SELECT count(*) FROM tracks t JOIN videos v ON v.id = t.video_id "
                                "WHERE v.code = 'P01_02'"),
                 0);
        QCOMPARE(filesUnder(strips / "P01_02"), 0);
        qInfo("truncated video: %s",
              qPrintable(failed[0].toObject()[QStringLiteral("error")].toString()));
    }

    /// The pickle of P01_02 is missing from the detections folder: it is reported by name;
    /// without --keep-going the import stops there (P01_01 imported, P01_03 not tried), with
    /// it P01_03 is imported too.
    void importDetectionsReportsAMissingFile()
    {
        const fs::path detections = path("some-detections");
        fs::create_directories(detections / "P01");
        for (const char* code : {"P01_01", "P01_03"})
            fs::copy_file(m_world / "hand-objects" / "P01" / (std::string(code) + ".pkl"),
                          detections / "P01" / (std::string(code) + ".pkl"));
        const fs::path project = path("missing.handprobe");
        RUN_EXPECT(create, 0, {"project", "create", q(project)});
        RUN_EXPECT(videos, 0, {"import", "videos", "--project", q(project), q(m_world / "videos")});
        const auto withDetections = [&] {
            return count(project, "SELECT count(*) FROM detection_sources");
        };
        const QStringList import{"import",    "detections", "--format",   "epic-hoa",
                                 "--project", q(project),   q(detections)};
        const QString missing = q(detections / "P01" / "P01_02.pkl");
        RUN_EXPECT(stop, 1, import);
        QVERIFY2(stop.err.contains(QStringLiteral("rejected %1: ").arg(missing)) &&
                     stop.err.contains(QStringLiteral("P01_02")),
                 qPrintable(stop.err));
        QVERIFY2(stop.out.contains(QStringLiteral("1 added, 0 skipped, 1 rejected")) &&
                     stop.out.contains(QStringLiteral("1 inputs not tried")),
                 qPrintable(stop.out));
        QCOMPARE(withDetections(), 1);

        RUN_EXPECT(go, 1,
                   QStringList(import) << "--keep-going"
                                       << "--json");
        const QJsonObject s = jsonOf(go);
        QCOMPARE(s[QStringLiteral("added")].toArray().size(), 1);
        QCOMPARE(s[QStringLiteral("skipped")].toArray().size(), 1);
        QCOMPARE(s[QStringLiteral("rejected")].toArray().size(), 1);
        QCOMPARE(s[QStringLiteral("not_tried")].toInt(), 0);
        QCOMPARE(s[QStringLiteral("rejected")][0][QStringLiteral("input")].toString(), missing);
        QCOMPARE(withDetections(), 2);
    }

    /// `mine` runs with RLIMIT_FSIZE below the size of a strip (write() then fails with EFBIG
    /// as it fails with ENOSPC on a full disk): one clear error naming the strip file, no
    /// strip left behind, the project opens and passes integrity_check; with space again the
    /// same command completes.
    void fullDiskWhileWritingStrips()
    {
        const fs::path project = makeProject("full");
        QVERIFY(!project.empty());
        const fs::path strips = fs::path(project).replace_extension(".data") / "strips";
        // The smallest strip the same mining writes in the trained project.
        std::uintmax_t smallest = UINTMAX_MAX;
        for (const auto& e : fs::recursive_directory_iterator(
                 fs::path(m_trained).replace_extension(".data") / "strips"))
            if (e.is_regular_file())
                smallest = std::min(smallest, e.file_size());
        QVERIFY(smallest != UINTMAX_MAX);
        const rlim_t limit = rlim_t(smallest / 2);

        // Held open like the GUI holds it, so the child needs no new -shm or -wal file (whose
        // set-up the limit would refuse before any strip is written).
        db::Project open = db::Project::open(project);
        QProcess child;
        child.setChildProcessModifier([limit] {
            ::signal(SIGXFSZ, SIG_IGN); // EFBIG from write() instead of being killed
            const rlimit l{limit, limit};
            ::setrlimit(RLIMIT_FSIZE, &l);
        });
        child.start(QStringLiteral(HP_EXECUTABLE), {"mine", "--project", q(project)});
        QVERIFY(child.waitForFinished(120000));
        const QString err = QString::fromUtf8(child.readAllStandardError());
        QCOMPARE(child.exitCode(), 1);
        QVERIFY2(err.contains(q(strips)) && err.contains(QStringLiteral(".jpg")) &&
                     err.contains(QStringLiteral("disk may be full")),
                 qPrintable(err));
        QCOMPARE(filesUnder(strips), 0);
        QCOMPARE(open.connection().queryText("PRAGMA integrity_check"), std::string("ok"));
        QCOMPARE(open.connection().queryInt("SELECT count(*) FROM mining_runs"), 0);

        RUN_EXPECT(again, 0, {"mine", "--project", q(project), "--json"});
        QCOMPARE(jsonOf(again)[QStringLiteral("mined")].toInt(), 3);
        QVERIFY(filesUnder(strips) > 0);
        qInfo("full disk (file size limit %llu bytes): %s", (unsigned long long)limit,
              qPrintable(err.trimmed()));
    }
};

QTEST_GUILESS_MAIN(TestJobFaults)
#include "tst_jobfaults.moc"
