// SPDX-License-Identifier: GPL-3.0-or-later
// ScrubProxy: proxy frame k is decoder frame k (across GOPs, both directions), the scaled
// proxy of a large video, and refusal of stale, truncated, garbage and damaged proxies;
// ensureScrubProxy skips valid proxies and waits for another builder of the same one.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/video/scrubproxy.h"
#include "core/video/testpattern.h"
#include "core/video/videoreader.h"

#include "testsupport.h"
#include "videofixtures.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 75;
constexpr int kGop = 25;
/// Mean absolute difference (0..255 per channel) a proxy frame may have from its decoder frame.
constexpr double kJpegTolerance = 9;

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b)
{
    return cv::norm(a, b, cv::NORM_L1) / double(a.total() * a.channels());
}

/// Builds the proxy of `video` into `proxy`.
void build(const fs::path& video, const fs::path& proxy, const ScrubProxyOptions& options = {})
{
    auto reader = VideoReader::open(video);
    Feedback feedback;
    buildScrubProxy(*reader, proxy, options, feedback);
}

} // namespace

class TestScrubProxy : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        VideoWriterOptions options;
        options.gopSize = kGop;
        options.maxBFrames = 2;
        hp::test::writePatternVideo(video(), 160, 96, kFrames, options);
        build(video(), proxy());
    }

    void proxyFrameIsDecoderFrame_data()
    {
        QTest::addColumn<int>("step");
        QTest::newRow("forwards across three GOPs") << 7;
        QTest::newRow("backwards across three GOPs") << -7;
    }
    void proxyFrameIsDecoderFrame()
    {
        QFETCH(int, step);
        auto proxy = ScrubProxy::open(this->proxy(), video(), kFrames);
        QVERIFY(proxy);
        QCOMPARE(proxy->width(), 160);
        QCOMPARE(proxy->height(), 96);
        auto reader = VideoReader::open(video());
        const TestPattern pattern(160, 96);
        cv::Mat fromProxy;
        int checked = 0;
        for (int k = step > 0 ? 1 : kFrames - 2; k >= 1 && k < kFrames - 1; k += step) {
            proxy->frame(k, fromProxy);
            const double same = meanAbsDiff(fromProxy, reader->frame(k));
            const double before = meanAbsDiff(fromProxy, reader->frame(k - 1));
            const double after = meanAbsDiff(fromProxy, reader->frame(k + 1));
            // The pattern's panning noise texture is JPEG's worst case (4.5 at q85 at 456x256,
            // 7.6 at 160x96 against the original); real footage differs far less.
            QVERIFY2(same < kJpegTolerance,
                     qPrintable(QStringLiteral("frame %1: %2").arg(k).arg(same)));
            QVERIFY2(same * 4 < std::min(before, after),
                     qPrintable(QStringLiteral("frame %1: %2 vs neighbours %3, %4")
                                    .arg(k)
                                    .arg(same)
                                    .arg(before)
                                    .arg(after)));
            QCOMPARE(pattern.readNumber(fromProxy), std::int64_t(k));
            ++checked;
        }
        QCOMPARE(checked, 11);
    }

    void largeVideoIsScaledToFit()
    {
        const fs::path large = hp::test::path(m_dir, "large.mp4");
        hp::test::writePatternVideo(large, 640, 360, 6, VideoWriterOptions{});
        const fs::path file = scrubProxyPath(m_dir.path().toStdString(), large);
        ScrubProxyOptions options;
        options.maxWidth = 320;
        options.maxHeight = 240;
        build(large, file, options);
        auto proxy = ScrubProxy::open(file, large, 6);
        QVERIFY(proxy);
        QCOMPARE(proxy->width(), 320);
        QCOMPARE(proxy->height(), 180);
        auto reader = VideoReader::open(large);
        cv::Mat fromProxy;
        cv::Mat scaled;
        proxy->frame(4, fromProxy);
        cv::resize(reader->frame(4), scaled, fromProxy.size(), 0, 0, cv::INTER_AREA);
        QVERIFY(meanAbsDiff(fromProxy, scaled) < kJpegTolerance);
    }

    void pathIsPerVideo()
    {
        const fs::path a = scrubProxyPath("/p/proxies", "/videos/a/P01_01.mp4");
        const fs::path b = scrubProxyPath("/p/proxies", "/videos/b/P01_01.mp4");
        QVERIFY(a != b);
        QCOMPARE(a.parent_path(), fs::path("/p/proxies"));
        QCOMPARE(a.extension(), fs::path(".hpscrub"));
    }

    void refused_data()
    {
        QTest::addColumn<QString>("damage");
        QTest::addColumn<QString>("reason");
        QTest::newRow("missing") << "missing"
                                 << "no proxy yet";
        QTest::newRow("cut short") << "truncate"
                                   << "magic";
        QTest::newRow("shorter than a header") << "tiny"
                                               << "truncated";
        QTest::newRow("garbage") << "garbage"
                                 << "magic";
        QTest::newRow("index byte flipped") << "index"
                                            << "checksum";
        QTest::newRow("video changed since") << "touch"
                                             << "another version";
        QTest::newRow("other frame count") << "count"
                                           << "frames, the video";
    }
    void refused()
    {
        QFETCH(QString, damage);
        QFETCH(QString, reason);
        const fs::path file = hp::test::path(m_dir, "damaged.hpscrub");
        const fs::path source = hp::test::path(m_dir, "copy.mp4");
        fs::copy_file(video(), source, fs::copy_options::overwrite_existing);
        build(source, file); // stamped with the copy's size and mtime
        std::string bytes = hp::test::readBytes(file);
        std::int64_t frames = kFrames;
        if (damage == "missing")
            fs::remove(file);
        else if (damage == "truncate")
            hp::test::writeBytes(file, bytes.substr(0, bytes.size() - 100));
        else if (damage == "tiny")
            hp::test::writeBytes(file, bytes.substr(0, 20));
        else if (damage == "garbage")
            hp::test::writeBytes(file, std::string(bytes.size(), 'x'));
        else if (damage == "index") {
            bytes[bytes.size() - 24 - 5] ^= 0x10; // inside the last index entry
            hp::test::writeBytes(file, bytes);
        } else if (damage == "touch")
            fs::last_write_time(source, fs::last_write_time(source) + std::chrono::seconds(5));
        else if (damage == "count")
            frames = kFrames - 1;
        std::string whyNot;
        QVERIFY(!ScrubProxy::open(file, source, frames, &whyNot));
        QVERIFY2(QString::fromStdString(whyNot).contains(reason), whyNot.c_str());
        QVERIFY2(whyNot.find(file.string()) == 0, whyNot.c_str());
    }

    void damagedFrameThrows()
    {
        const fs::path file = hp::test::path(m_dir, "badframe.hpscrub");
        std::string bytes = hp::test::readBytes(proxy());
        bytes[48 + 200] ^= 0x55; // inside the first JPEG
        hp::test::writeBytes(file, bytes);
        auto proxy = ScrubProxy::open(file, video(), kFrames);
        QVERIFY(proxy); // header and index are intact
        cv::Mat out;
        proxy->frame(1, out); // other frames still read
        try {
            proxy->frame(0, out);
            QFAIL("a damaged JPEG must throw");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("checksum")), e.what());
        }
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, proxy->frame(kFrames, out));
    }

    void cancelLeavesNothing()
    {
        const fs::path file = hp::test::path(m_dir, "canceled.hpscrub");
        auto reader = VideoReader::open(video());
        Feedback feedback;
        feedback.cancel();
        QVERIFY_THROWS_EXCEPTION(CanceledError,
                                 buildScrubProxy(*reader, file, ScrubProxyOptions{}, feedback));
        QVERIFY(!fs::exists(file));
        for (const auto& entry : fs::directory_iterator(m_dir.path().toStdString()))
            QVERIFY2(entry.path().string().find("canceled.hpscrub") == std::string::npos,
                     entry.path().c_str());
    }

    void frameFolderIsRefused()
    {
        const fs::path folder = hp::test::path(m_dir, "frames");
        hp::test::writePatternFolder(folder, 64, 32, 2, ".jpg");
        auto reader = VideoReader::open(folder);
        Feedback feedback;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 buildScrubProxy(*reader, hp::test::path(m_dir, "f.hpscrub"),
                                                 ScrubProxyOptions{}, feedback));
    }

    /// ensureScrubProxy builds a missing proxy, leaves a valid one untouched (same mtime),
    /// rebuilds it when forced, and names nothing for a frame folder.
    void ensureBuildsOnlyWhatIsNeeded()
    {
        const fs::path file = hp::test::path(m_dir, "ensure/pattern.hpscrub");
        auto reader = VideoReader::open(video());
        Feedback feedback;
        ScrubProxyReport r = ensureScrubProxy(*reader, file, {}, false, feedback);
        QCOMPARE(r.state, ScrubProxyState::Built);
        QCOMPARE(r.reason, std::string("no proxy yet"));
        QCOMPARE(r.frames, std::int64_t(kFrames));
        QCOMPARE(r.bytes, std::uint64_t(fs::file_size(file)));
        QVERIFY(ScrubProxy::open(file, video(), kFrames));
        QVERIFY(!fs::exists(fs::path(file) += ".lock")); // the lock file is removed
        const auto mtime = fs::last_write_time(file);

        r = ensureScrubProxy(*reader, file, {}, false, feedback);
        QCOMPARE(r.state, ScrubProxyState::UpToDate);
        QCOMPARE(r.frames, std::int64_t(kFrames));
        QCOMPARE(fs::last_write_time(file), mtime);

        r = ensureScrubProxy(*reader, file, {}, true, feedback);
        QCOMPARE(r.state, ScrubProxyState::Built);
        QCOMPARE(r.reason, std::string("rebuild forced"));
        QVERIFY(fs::last_write_time(file) != mtime);

        const fs::path folder = hp::test::path(m_dir, "ensure-frames");
        hp::test::writePatternFolder(folder, 64, 32, 2, ".jpg");
        auto frames = VideoReader::open(folder);
        QCOMPARE(ensureScrubProxy(*frames, hp::test::path(m_dir, "ensure/f.hpscrub"), {}, false,
                                  feedback)
                     .state,
                 ScrubProxyState::NotNeeded);
    }

    /// While another builder holds the proxy's lock (taken here as the header says: flock on
    /// `<proxy>.lock`), ensureScrubProxy waits, then takes that builder's proxy without
    /// building; a cancel while waiting stops it.
    void ensureWaitsForAnotherBuilder()
    {
        const fs::path file = hp::test::path(m_dir, "waiting/pattern.hpscrub");
        const fs::path lockFile = fs::path(file) += ".lock";
        fs::create_directories(file.parent_path());
        const int fd = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        QVERIFY(fd >= 0);
        QCOMPARE(::flock(fd, LOCK_EX | LOCK_NB), 0);

        std::atomic<int> state{-1};
        std::thread waiter([&] {
            auto reader = VideoReader::open(video());
            Feedback feedback;
            state = int(ensureScrubProxy(*reader, file, {}, false, feedback).state);
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        QCOMPARE(state.load(), -1); // still waiting: it built nothing
        QVERIFY(!fs::exists(file));
        build(video(), file); // the other builder's proxy
        const auto mtime = fs::last_write_time(file);
        ::unlink(lockFile.c_str());
        ::close(fd);
        waiter.join();
        QCOMPARE(state.load(), int(ScrubProxyState::BuiltElsewhere));
        QCOMPARE(fs::last_write_time(file), mtime);

        const int again = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        QVERIFY(again >= 0 && ::flock(again, LOCK_EX | LOCK_NB) == 0);
        fs::remove(file);
        Feedback feedback;
        std::thread canceler([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            feedback.cancel();
        });
        auto reader = VideoReader::open(video());
        QVERIFY_THROWS_EXCEPTION(CanceledError,
                                 ensureScrubProxy(*reader, file, {}, false, feedback));
        canceler.join();
        QVERIFY(!fs::exists(file));
        ::unlink(lockFile.c_str());
        ::close(again);
    }

private:
    fs::path video() const { return hp::test::path(m_dir, "pattern.mp4"); }
    fs::path proxy() const { return hp::test::path(m_dir, "pattern.hpscrub"); }

    QTemporaryDir m_dir;
};

QTEST_GUILESS_MAIN(TestScrubProxy)
#include "tst_scrubproxy.moc"
