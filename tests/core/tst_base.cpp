// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/shard.h"
#include "core/base/text.h"

#include "testsupport.h"

#include <thread>

using namespace hp::core;
namespace fs = std::filesystem;

class RecordingFeedback final : public Feedback {
public:
    std::vector<Progress> reports;

protected:
    void onProgress(const Progress& p) override { reports.push_back(p); }
};

class TestBase : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void parseInt_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<bool>("ok");
        QTest::addColumn<qlonglong>("value");
        QTest::newRow("plain") << "42" << true << 42LL;
        QTest::newRow("negative") << "-7" << true << -7LL;
        QTest::newRow("padded") << "  12 " << true << 12LL;
        QTest::newRow("trailing garbage") << "12x" << false << 0LL;
        QTest::newRow("empty") << "" << false << 0LL;
        QTest::newRow("float") << "1.5" << false << 0LL;
    }
    void parseInt()
    {
        QFETCH(QString, text);
        QFETCH(bool, ok);
        QFETCH(qlonglong, value);
        if (ok) {
            QCOMPARE(qlonglong(hp::core::parseInt(text.toStdString(), "n")), value);
        } else {
            try {
                hp::core::parseInt(text.toStdString(), "--count");
                QFAIL("accepted a non-integer");
            } catch (const InvalidArgument& e) {
                QVERIFY(std::string(e.what()).starts_with("--count: "));
            }
        }
    }

    void splitKeepsEmptyFields()
    {
        const auto parts = split("a,,b,", ',');
        QCOMPARE(int(parts.size()), 4);
        QCOMPARE(QString::fromStdString(parts[1]), QString());
        QCOMPARE(QString::fromStdString(parts[2]), QStringLiteral("b"));
    }

    void printableEscapesControlCharacters()
    {
        QCOMPARE(QString::fromStdString(printable("a\nb\x01", 80)), QStringLiteral("a\\x0ab\\x01"));
        QVERIFY(printable(std::string(200, 'x'), 10).ends_with("..."));
    }

    void atomicWriteReplacesWhole()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "out.txt");
        writeFileAtomic(file, "first");
        writeFileAtomic(file, "second version");
        QCOMPARE(QString::fromStdString(readFile(file)), QStringLiteral("second version"));
        // No temp files left behind.
        int entries = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path().toStdString()))
            ++entries;
        QCOMPARE(entries, 1);
    }

    void uncommittedWriterLeavesTargetUntouched()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "out.txt");
        writeFileAtomic(file, "original");
        {
            AtomicFileWriter writer(file);
            writer.write("partial");
        }
        QCOMPARE(QString::fromStdString(readFile(file)), QStringLiteral("original"));
    }

    void readFileRefusesOversized()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "big.bin");
        writeFileAtomic(file, std::string(1000, 'x'));
        try {
            readFile(file, 100);
            QFAIL("read an oversized file");
        } catch (const FileError& e) {
            QVERIFY(std::string(e.what()).find("over the limit") != std::string::npos);
            QCOMPARE(e.path(), file);
        }
        QVERIFY_THROWS_EXCEPTION(FileError, readFile(hp::test::path(dir, "missing")));
    }

    void resolveInsideRefusesEscapes_data()
    {
        QTest::addColumn<QString>("relative");
        QTest::addColumn<bool>("ok");
        QTest::newRow("simple") << "a/b.png" << true;
        QTest::newRow("dot") << "./a.png" << true;
        QTest::newRow("parent") << "../a.png" << false;
        QTest::newRow("inner parent") << "a/../../b.png" << false;
        QTest::newRow("absolute") << "/etc/passwd" << false;
        QTest::newRow("empty") << "" << false;
    }
    void resolveInsideRefusesEscapes()
    {
        QFETCH(QString, relative);
        QFETCH(bool, ok);
        bool accepted = true;
        try {
            resolveInside("/out", relative.toStdString());
        } catch (const InvalidArgument&) {
            accepted = false;
        }
        QCOMPARE(accepted, ok);
    }

    void feedbackThrottlesButDeliversCompletion()
    {
        RecordingFeedback fb;
        fb.setStage("work");
        for (int i = 1; i <= 1000; ++i)
            fb.setProgress(i, 1000, "items");
        // The stage change and the final report always arrive; the rest is throttled.
        QVERIFY(fb.reports.size() >= 2);
        QVERIFY(fb.reports.size() < 50);
        QCOMPARE(fb.reports.back().done, 1000.0);
        QCOMPARE(fb.reports.back().fraction(), 1.0);
    }

    void cancelIsSeenAcrossThreads()
    {
        Feedback fb;
        QVERIFY(!fb.isCanceled());
        std::thread([&fb] { fb.cancel(); }).join();
        QVERIFY(fb.isCanceled());
        QVERIFY_THROWS_EXCEPTION(CanceledError, fb.throwIfCanceled());
    }

    void subFeedbackMapsIntoParentRange()
    {
        RecordingFeedback parent;
        SubFeedback child(parent, 0.5, 1.0, "mine");
        child.setStage("P01_01");
        child.setProgress(10, 10);
        QVERIFY(!parent.reports.empty());
        QCOMPARE(parent.reports.back().fraction(), 1.0);
        QCOMPARE(QString::fromStdString(parent.reports.back().stage),
                 QStringLiteral("mine: P01_01"));
        parent.cancel();
        QVERIFY(child.isCanceled());
    }

    void subFeedbackCountsInTheParentsUnit()
    {
        // Two videos of 300 and 100 frames: the second one's half is frame 350 of 400.
        RecordingFeedback parent;
        SubFeedback second(parent, 0.75, 1.0, "proxy 2/2", {400, "frames"});
        second.setProgress(50, 100, "frames");
        // The parent's hook is throttled after the stage change; its state is current.
        const Progress& p = parent.lastProgress();
        QCOMPARE(p.done, 350.0);
        QCOMPARE(p.total, 400.0);
        QCOMPARE(QString::fromStdString(p.unit), QStringLiteral("frames"));
        QCOMPARE(QString::fromStdString(p.stage), QStringLiteral("proxy 2/2"));
    }

    void rateMeterEstimatesEta()
    {
        RateMeter meter;
        meter.update(0, 100);
        QCOMPARE(meter.etaSeconds(), -1.0);
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
        meter.update(50, 100);
        QVERIFY(meter.rate() > 50 && meter.rate() < 400);
        QVERIFY(meter.etaSeconds() > 0 && meter.etaSeconds() < 2);
        QVERIFY(meter.describe("frames").find("frames/s") != std::string::npos);
    }

    /// N shards cover every item exactly once, stay balanced on EPIC-style ids, and depend on
    /// the key alone.
    void shardsPartitionTheItems_data()
    {
        QTest::addColumn<int>("count");
        QTest::newRow("one") << 1;
        QTest::newRow("two") << 2;
        QTest::newRow("four") << 4;
        QTest::newRow("seven") << 7;
        QTest::newRow("more shards than items") << 1000;
    }
    void shardsPartitionTheItems()
    {
        QFETCH(int, count);
        std::vector<std::string> ids;
        for (int p = 1; p <= 37; ++p)
            for (int v = 1; v <= 20; ++v)
                ids.push_back(str("P", p < 10 ? "0" : "", p, "_", v < 10 ? "0" : "", v));
        std::vector<int> perShard(std::size_t(count), 0);
        for (const std::string& id : ids) {
            int owners = 0;
            for (int k = 1; k <= count; ++k) {
                if (Shard{k, count}.contains(id)) {
                    ++owners;
                    ++perShard[std::size_t(k - 1)];
                }
            }
            QCOMPARE(owners, 1);
        }
        if (count <= 7) {
            const double mean = double(ids.size()) / count;
            for (const int n : perShard)
                QVERIFY2(std::abs(n - mean) < 0.2 * mean, qPrintable(QString::number(n)));
        }
    }

    void shardTextParses_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<int>("index");
        QTest::addColumn<int>("count");
        QTest::newRow("first") << "1/4" << 1 << 4;
        QTest::newRow("last") << "4/4" << 4 << 4;
        QTest::newRow("whole") << "1/1" << 1 << 1;
        QTest::newRow("zero-based") << "0/4" << 0 << 0;
        QTest::newRow("past the end") << "5/4" << 0 << 0;
        QTest::newRow("no slash") << "3" << 0 << 0;
        QTest::newRow("no shards") << "1/0" << 0 << 0;
        QTest::newRow("not numbers") << "a/b" << 0 << 0;
        QTest::newRow("absurd") << "1/1000000000000" << 0 << 0;
    }
    void shardTextParses()
    {
        QFETCH(QString, text);
        QFETCH(int, index);
        QFETCH(int, count);
        if (count == 0) {
            try {
                parseShard(text.toStdString());
                QFAIL("accepted");
            } catch (const InvalidArgument& e) {
                QVERIFY2(QString::fromUtf8(e.what()).contains(text), e.what());
            }
            return;
        }
        const Shard shard = parseShard(text.toStdString());
        QCOMPARE(shard.index, index);
        QCOMPARE(shard.count, count);
        QCOMPARE(QString::fromStdString(shard.text()), text);
    }
};

QTEST_GUILESS_MAIN(TestBase)
#include "tst_base.moc"
