// SPDX-License-Identifier: GPL-3.0-or-later
// FramePrefetcher: frames identical to direct decoding, read-ahead, latest request wins,
// errors reported, clean shutdown.
#include "core/base/error.h"
#include "core/video/frameprefetcher.h"
#include "core/video/testpattern.h"
#include "core/video/videoreader.h"

#include "testsupport.h"
#include "videofixtures.h"

#include <atomic>
#include <mutex>
#include <vector>

using namespace hp::core;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

class TestFramePrefetcher : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        VideoWriterOptions options;
        options.gopSize = 40;
        options.maxBFrames = 3;
        hp::test::writePatternVideo(video(), 160, 96, 120, options);
    }

    void framesEqualDirectDecode()
    {
        const auto direct = VideoReader::open(video());
        FramePrefetcher prefetcher(VideoReader::open(video()));
        QCOMPARE(prefetcher.info().frameCount, std::int64_t(120));
        cv::Mat frame;
        for (std::int64_t k : {0, 1, 2, 50, 49, 119, 118, 3, 77}) {
            QVERIFY(prefetcher.waitFor(k, frame, 10s));
            QVERIFY2(cv::norm(frame, direct->frame(k), cv::NORM_INF) == 0,
                     qPrintable(QString("frame %1 differs").arg(k)));
        }
    }

    void readsAheadIntoTheCache()
    {
        const auto direct = VideoReader::open(video());
        PrefetchOptions options;
        options.framesAhead = 20;
        FramePrefetcher prefetcher(VideoReader::open(video()), options);
        cv::Mat frame;
        QVERIFY(prefetcher.waitFor(30, frame, 10s));
        QTRY_VERIFY_WITH_TIMEOUT(prefetcher.tryGet(50, frame), 10000);
        QVERIFY(!prefetcher.tryGet(51, frame)); // nothing beyond the window
        for (std::int64_t k = 31; k <= 50; ++k) {
            QVERIFY(prefetcher.tryGet(k, frame));
            QVERIFY2(cv::norm(frame, direct->frame(k), cv::NORM_INF) == 0,
                     qPrintable(QString("prefetched frame %1 differs").arg(k)));
        }
    }

    void latestRequestWins()
    {
        // Hold the decode thread inside the first callback, queue several requests, release:
        // only the last of them is decoded.
        std::mutex mutex;
        std::vector<std::int64_t> delivered;
        std::atomic<bool> release{false};
        const auto onFrame = [&](std::int64_t index, const cv::Mat&) {
            {
                std::lock_guard lock(mutex);
                delivered.push_back(index);
            }
            while (delivered.size() == 1 && !release.load())
                std::this_thread::sleep_for(1ms);
        };
        PrefetchOptions options;
        options.framesAhead = 0;
        FramePrefetcher prefetcher(VideoReader::open(video()), options, onFrame);
        prefetcher.request(10);
        QTRY_COMPARE_WITH_TIMEOUT(
            [&] {
                std::lock_guard lock(mutex);
                return delivered.size();
            }(),
            std::size_t(1), 10000);
        for (std::int64_t k : {20, 90, 60, 100})
            prefetcher.request(k);
        release = true;
        cv::Mat frame;
        QTRY_VERIFY_WITH_TIMEOUT(prefetcher.tryGet(100, frame), 10000);
        std::lock_guard lock(mutex);
        QCOMPARE(delivered, (std::vector<std::int64_t>{10, 100}));
        QCOMPARE(TestPattern(160, 96).readNumber(frame), std::int64_t(100));
    }

    void errorsReachTheCallbackAndTheWaiter()
    {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "frames";
        hp::test::writePatternFolder(folder, 64, 32, 6);
        hp::test::writeBytes(folder / "frame_0000000004.png", "damaged");
        std::mutex mutex;
        std::vector<std::pair<std::int64_t, std::string>> errors;
        const auto onError = [&](std::int64_t index, const std::string& message) {
            std::lock_guard lock(mutex);
            errors.emplace_back(index, message);
        };
        FramePrefetcher prefetcher(VideoReader::open(folder), {}, {}, onError);
        cv::Mat frame;
        QVERIFY(prefetcher.waitFor(1, frame, 10s)); // read-ahead reaches 3, quietly fails
        try {
            prefetcher.waitFor(3, frame, 10s);
            QFAIL("no error for a damaged frame");
        } catch (const FileError& e) {
            QVERIFY2(QString(e.what()).contains("frame_0000000004.png"), e.what());
        }
        {
            std::lock_guard lock(mutex);
            QCOMPARE(int(errors.size()), 1);
            QCOMPARE(errors[0].first, std::int64_t(3));
        }
        QVERIFY(prefetcher.waitFor(4, frame, 10s));
        QCOMPARE(TestPattern(64, 32).readNumber(frame), std::int64_t(4));
    }

    void refusesBadArguments()
    {
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, FramePrefetcher(nullptr));
        PrefetchOptions negative;
        negative.framesAhead = -1;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 FramePrefetcher(VideoReader::open(video()), negative));
        FramePrefetcher prefetcher(VideoReader::open(video()));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, prefetcher.request(120));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, prefetcher.request(-1));
    }

    void stopsWhileBusy()
    {
        for (int i = 0; i < 5; ++i) {
            FramePrefetcher prefetcher(VideoReader::open(video()));
            prefetcher.request(119);
            prefetcher.request(i * 20);
        } // destructor joins mid-decode without hanging
        QVERIFY(true);
    }

private:
    fs::path video() const { return hp::test::path(m_dir, "clip.mp4"); }

    QTemporaryDir m_dir;
};

QTEST_GUILESS_MAIN(TestFramePrefetcher)
#include "tst_frameprefetcher.moc"
