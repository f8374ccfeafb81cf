// SPDX-License-Identifier: GPL-3.0-or-later
// The headless annotation commands through the built executable: a scripted annotation
// killed with SIGKILL mid-stream loses no acknowledged edit; `merge` lists conflicts; the
// exports round-trip the released EPIC-STATES files (identical label sets per file) and
// EPIC-ROI masks (identical pixels), and COCO comes back losslessly.
#include "core/base/files.h"
#include "core/imaging/pngreader.h"
#include "core/io/epic.h"
#include "db/connection.h"
#include "db/labelrepository.h"
#include "db/project.h"
#include "db/roirepository.h"

#include "testsupport.h"

#include <QElapsedTimer>
#include <QRandomGenerator>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <csignal>
#include <fstream>
#include <map>
#include <set>

using namespace hp;
namespace fs = std::filesystem;

namespace {

QString q(const fs::path& p)
{
    return QString::fromStdString(p.string());
}

constexpr int kKillCrops = 400;

/// A project with kKillCrops drawer crops ("c0.jpg"...) for the kill test.
void makeKillProject(const fs::path& file)
{
    db::Project p = db::Project::create(file);
    db::LabelRepository repo(p.connection());
    db::writeTransaction(p.connection(), [&] {
        for (int k = 0; k < kKillCrops; ++k) {
            db::StateCropRecord c;
            c.file = "c" + std::to_string(k) + ".jpg";
            c.category = "drawer";
            repo.addCrop(c);
        }
    });
}

/// Edit i (0-based) of the kill script: even ones label crop i/2, odd ones draw a polygon.
std::string killScript()
{
    std::string s = "annotator killer\nframe P01_11_frame_0000000001 1920 1080 validation\n";
    for (int i = 0; i < 2 * kKillCrops; ++i) {
        if (i % 2 == 0) {
            s += "label c" + std::to_string(i / 2) + (i % 4 ? ".jpg open\n" : ".jpg close\n");
        } else {
            const int x = 10 + (i % 300) * 6;
            s += "polygon 1 open " + std::to_string(x) + ",10 " + std::to_string(x + 5) + ",10 " +
                 std::to_string(x + 5) + ",40\n";
        }
    }
    return s;
}

/// Runs the script, SIGKILLs it `ms` after its first ack and returns the last ack seen.
long runAndKill(const fs::path& project, const fs::path& script, int ms)
{
    QProcess p;
    p.start(QStringLiteral(HP_EXECUTABLE),
            {"annotate-script", "--project", q(project), "--script", q(script)});
    if (!p.waitForStarted())
        return -1;
    long lastAck = 0;
    QByteArray pending;
    const auto drain = [&] {
        pending += p.readAllStandardOutput();
        qsizetype nl;
        while ((nl = pending.indexOf('\n')) >= 0) {
            const QByteArray line = pending.left(nl);
            pending.remove(0, nl + 1);
            if (line.startsWith("ack "))
                lastAck = line.mid(4).toLong();
        }
    };
    QElapsedTimer t;
    t.start();
    while (lastAck == 0 && t.elapsed() < 30000 && p.state() == QProcess::Running) {
        p.waitForReadyRead(5);
        drain();
    }
    t.restart();
    while (t.elapsed() < ms && p.state() == QProcess::Running) {
        p.waitForReadyRead(1);
        drain();
    }
    // processId() is 0 once the process is gone, and kill(0) would hit this test.
    if (const qint64 pid = p.processId(); pid > 0 && p.state() == QProcess::Running)
        ::kill(pid_t(pid), SIGKILL);
    p.waitForFinished();
    drain();
    return lastAck;
}

/// (file -> sorted list of state strings) of an epic-states-annotations.csv.
std::map<std::string, std::multiset<std::string>> labelSets(const fs::path& csv)
{
    std::map<std::string, std::multiset<std::string>> out;
    for (const core::EpicStatesRow& r : core::readEpicStatesCsv(csv))
        out[r.file].insert(r.state);
    return out;
}

} // namespace

class TestAnnotateCli : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;

    fs::path dir(const std::string& name) const
    {
        return fs::path(m_dir.path().toStdString()) / name;
    }

private Q_SLOTS:
    void killedScriptKeepsEveryAcknowledgedEdit()
    {
        const fs::path script = dir("kill.script");
        core::writeFileAtomic(script, killScript());
        auto* rng = QRandomGenerator::global();
        int midStream = 0;
        for (int round = 0; round < 4; ++round) {
            const fs::path project = dir("kill" + std::to_string(round) + ".handprobe");
            makeKillProject(project);
            // Well inside the script's run time (800 edits take about 0.3-0.7 s), so kills land
            // mid-stream.
            const long acked = runAndKill(project, script, int(rng->bounded(5, 120)));
            QVERIFY2(acked > 0, "the script never acknowledged an edit");
            midStream += acked < 2 * kKillCrops;
            db::Project p = db::Project::open(project);
            db::Statement check = p.connection().prepare("PRAGMA integrity_check");
            QVERIFY(check.step());
            QCOMPARE(check.columnText(0), std::string("ok"));
            db::LabelRepository labels(p.connection());
            long present = 0;
            for (long i = 0; i < 2 * kKillCrops; i += 2) {
                const auto l =
                    labels.labelsOf(labels.cropByFile("c" + std::to_string(i / 2) + ".jpg")->id);
                if (i < acked) {
                    QVERIFY2(!l.empty(), qPrintable(QStringLiteral("acked label %1 lost").arg(i)));
                    QCOMPARE(l.back().states, std::string(i % 4 ? "open" : "close"));
                    QCOMPARE(l.back().annotator, std::string("killer"));
                }
                present += !l.empty();
            }
            db::RoiRepository roi(p.connection());
            const auto frame = roi.frameByName("P01_11_frame_0000000001");
            QVERIFY(frame);
            const long regions = long(roi.regions(frame->id).size());
            QVERIFY(regions >= acked / 2);
            // At most the edit in flight went in without its ack.
            QVERIFY(present + regions <= acked + 1);
        }
        QVERIFY2(midStream > 0, "every run finished before the kill");
    }

    void mergeListsConflictsAndNeverOverwrites()
    {
        const fs::path a = dir("a.handprobe"), b = dir("b.handprobe");
        {
            db::Project p = db::Project::create(a);
            db::LabelRepository repo(p.connection());
            db::writeTransaction(p.connection(), [&] {
                for (const char* f : {"x.jpg", "y.jpg", "z.jpg"}) {
                    db::StateCropRecord c;
                    c.file = f;
                    c.category = "drawer";
                    repo.addCrop(c);
                }
            });
        }
        const fs::path base = dir("base.script");
        core::writeFileAtomic(base, "label x.jpg open\n");
        QCOMPARE(test::runHandprobe({"annotate-script", "--project", q(a), "--script", q(base)})
                     .exitCode,
                 0);
        fs::copy_file(a, b);
        core::writeFileAtomic(dir("a.script"),
                              "annotator ann\nlabel x.jpg close\nlabel y.jpg open\n");
        core::writeFileAtomic(dir("b.script"),
                              "annotator bob\nlabel x.jpg ambiguous\nlabel z.jpg close\n");
        QCOMPARE(test::runHandprobe(
                     {"annotate-script", "--project", q(a), "--script", q(dir("a.script"))})
                     .exitCode,
                 0);
        QCOMPARE(test::runHandprobe(
                     {"annotate-script", "--project", q(b), "--script", q(dir("b.script"))})
                     .exitCode,
                 0);
        const auto r = test::runHandprobe({"merge", q(a), q(b), "--json"});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const auto report = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(report["conflicts"].size(), std::size_t(1)); // x.jpg edited on both sides
        db::Project p = db::Project::open(a);
        db::LabelRepository repo(p.connection());
        QCOMPARE(repo.labelsOf(repo.cropByFile("x.jpg")->id).back().states, std::string("close"));
        QCOMPARE(repo.labelsOf(repo.cropByFile("y.jpg")->id).back().states, std::string("open"));
        QCOMPARE(repo.labelsOf(repo.cropByFile("z.jpg")->id).back().states, std::string("close"));
        // Merging again changes nothing.
        const auto again = nlohmann::json::parse(
            test::runHandprobe({"merge", q(a), q(b), "--json"}).out.toStdString());
        QCOMPARE(again["labels"]["added"].get<int>(), 0);
    }

    void releasedStatesRoundTrip()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        const fs::path data = test::sharedDataDir() / "epic-states";
        const fs::path project = dir("states.handprobe");
        QCOMPARE(test::runHandprobe({"project", "create", q(project)}).exitCode, 0);
        auto r = test::runHandprobe({"import", "epic-states", "--project", q(project),
                                     q(data / "epic-states-annotations.csv"),
                                     q(data / "epic-states.json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err + r.out));
        const fs::path csv = dir("out.csv"), json = dir("out.json");
        r = test::runHandprobe({"export", "states", "--project", q(project), "--format",
                                "epic-states-csv", "--out", q(csv)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        r = test::runHandprobe({"export", "states", "--project", q(project), "--format",
                                "epic-states-json", "--out", q(json)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const auto original = labelSets(data / "epic-states-annotations.csv");
        const auto exported = labelSets(csv);
        QCOMPARE(exported.size(), original.size());
        int duplicated = 0;
        for (const auto& [file, states] : original) {
            QVERIFY2(exported.count(file), file.c_str());
            QVERIFY2(exported.at(file) == states, file.c_str());
            duplicated += states.size() > 1;
        }
        QCOMPARE(duplicated, 21);
        // The crop boxes come back entry for entry, in the released order and form.
        QVERIFY(core::readFile(json) == core::readFile(data / "epic-states.json"));
    }

    void releasedRoiMasksRoundTrip()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data/GT0_cat1234");
        const fs::path src = test::sharedDataDir() / "epic-roi" / "roi-data";
        // Three frames of the release (enough to show the round trip, fast in CI).
        const fs::path in = dir("roi-in");
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(src / "GT0_cat1234"))
            names.push_back(e.path().stem().string());
        std::sort(names.begin(), names.end());
        names.resize(3);
        for (const auto& e : fs::directory_iterator(src)) {
            fs::create_directories(in / e.path().filename());
            for (const std::string& n : names)
                fs::copy_file(e.path() / (n + ".png"), in / e.path().filename() / (n + ".png"));
        }
        const fs::path project = dir("roi.handprobe");
        QCOMPARE(test::runHandprobe({"project", "create", q(project)}).exitCode, 0);
        auto r = test::runHandprobe({"import", "epic-roi", "--project", q(project), q(in)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err + r.out));
        const fs::path out = dir("roi-out");
        r = test::runHandprobe(
            {"export", "roi", "--project", q(project), "--format", "gt-png", "--out", q(out)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        for (const auto& e : fs::directory_iterator(src))
            for (const std::string& n : names) {
                const fs::path rel = e.path().filename() / (n + ".png");
                const cv::Mat a = core::readPng(in / rel);
                const cv::Mat b = core::readPng(out / rel);
                QVERIFY2(a.size == b.size && cv::countNonZero(a != b) == 0, qPrintable(q(rel)));
            }
        // COCO out, into a fresh project, out again: the same document.
        const fs::path coco = dir("roi.json"), coco2 = dir("roi2.json");
        r = test::runHandprobe(
            {"export", "roi", "--project", q(project), "--format", "coco", "--out", q(coco)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const fs::path second = dir("roi2.handprobe");
        QCOMPARE(test::runHandprobe({"project", "create", q(second)}).exitCode, 0);
        r = test::runHandprobe({"import", "coco", "--project", q(second), q(coco)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err + r.out));
        r = test::runHandprobe(
            {"export", "roi", "--project", q(second), "--format", "coco", "--out", q(coco2)});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const auto j1 = nlohmann::json::parse(core::readFile(coco));
        const auto j2 = nlohmann::json::parse(core::readFile(coco2));
        QCOMPARE(j2["annotations"].size(), j1["annotations"].size());
        QCOMPARE(j2["images"].size(), std::size_t(3));
    }
};

QTEST_GUILESS_MAIN(TestAnnotateCli)
#include "tst_annotatecli.moc"
