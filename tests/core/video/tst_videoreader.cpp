// SPDX-License-Identifier: GPL-3.0-or-later
// VideoReader: frame-exact sequential and random access over generated files and frame
// folders, VFR, odd sizes, the index cache, the decoded-frame cache and damaged input.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/video/testpattern.h"
#include "core/video/videoreader.h"

#include "testsupport.h"
#include "videofixtures.h"

#include <opencv2/core.hpp>

#include <random>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

struct Fixture {
    const char* name;
    int width;
    int height;
    int frames;
    int gop;
    int bFrames;
    bool openGop;
    VideoCodec codec;
};

// Every file the tests read; made once in initTestCase (about a second in all).
constexpr Fixture kFixtures[] = {
    {"closed.mp4", 160, 96, 150, 25, 3, false, VideoCodec::H264},
    {"opengop.mp4", 160, 96, 150, 30, 3, true, VideoCodec::H264},
    {"longgop.mkv", 160, 96, 300, 250, 2, false, VideoCodec::H264},
    {"intra.mp4", 160, 96, 40, 1, 0, false, VideoCodec::H264},
    {"mpeg4.avi", 160, 96, 60, 12, 0, false, VideoCodec::Mpeg4},
    {"odd.mp4", 161, 97, 60, 20, 2, false, VideoCodec::H264},
    {"oddmpeg4.avi", 163, 99, 40, 10, 0, false, VideoCodec::Mpeg4},
    // AVI stores no presentation times: B-frames are only in order with generated pts.
    {"bframes.avi", 160, 96, 60, 12, 2, false, VideoCodec::Mpeg4},
    // The EPIC frame size; 456 is not a multiple of 16, which swscale's SIMD rounds up to.
    {"epic.mp4", 456, 256, 60, 30, 2, false, VideoCodec::H264},
};

std::int64_t bytesDifferent(const cv::Mat& a, const cv::Mat& b)
{
    if (a.size() != b.size() || a.type() != b.type())
        return -1;
    return std::int64_t(cv::norm(a, b, cv::NORM_L1));
}

class CountingFeedback final : public Feedback {
public:
    int reports = 0;
    std::string unit;
    bool cancelAfterFirst = false;

protected:
    void onProgress(const Progress& progress) override
    {
        ++reports;
        unit = progress.unit;
        if (cancelAfterFirst)
            cancel();
    }
};

} // namespace

class TestVideoReader : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        for (const Fixture& f : kFixtures) {
            VideoWriterOptions options;
            options.gopSize = f.gop;
            options.maxBFrames = f.bFrames;
            options.openGop = f.openGop;
            options.codec = f.codec;
            options.quality = f.codec == VideoCodec::H264 ? 20 : 3;
            hp::test::writePatternVideo(file(f.name), f.width, f.height, f.frames, options);
        }
    }

    void fixtures_data()
    {
        QTest::addColumn<int>("fixture");
        for (int i = 0; i < int(std::size(kFixtures)); ++i)
            QTest::newRow(kFixtures[i].name) << i;
    }

    void sequentialReadShowsEveryFrameInOrder_data() { fixtures_data(); }
    void sequentialReadShowsEveryFrameInOrder()
    {
        QFETCH(int, fixture);
        const Fixture& f = kFixtures[fixture];
        const auto reader = VideoReader::open(file(f.name));
        const VideoInfo& info = reader->info();
        QCOMPARE(info.frameCount, std::int64_t(f.frames));
        QCOMPARE(info.width, f.width);
        QCOMPARE(info.height, f.height);
        QCOMPARE(info.fpsNumerator, 30);
        QCOMPARE(info.fpsDenominator, 1);
        QVERIFY(!info.isFrameFolder);
        QVERIFY(!info.variableFrameRate);
        QCOMPARE(QString::fromStdString(info.codec),
                 QString(f.codec == VideoCodec::H264 ? "h264" : "mpeg4"));
        // Matroska stores milliseconds, so 1/30 s periods are rounded.
        QVERIFY(qAbs(info.durationSeconds - f.frames / 30.0) < 2e-3);
        const TestPattern pattern(f.width, f.height);
        cv::Mat frame;
        std::int64_t k = 0;
        while (reader->readNext(frame)) {
            QCOMPARE(pattern.readNumber(frame), k);
            ++k;
        }
        QCOMPARE(k, std::int64_t(f.frames));
        QCOMPARE(reader->position(), std::int64_t(f.frames));
        QCOMPARE(reader->stats().seeks, std::int64_t(1)); // only the initial one
    }

    void randomAccessEqualsSequentialDecode_data()
    {
        QTest::addColumn<int>("fixture");
        QTest::addColumn<bool>("decodedCache");
        for (int i = 0; i < int(std::size(kFixtures)); ++i) {
            QTest::addRow("%s, cache", kFixtures[i].name) << i << true;
            QTest::addRow("%s, no cache", kFixtures[i].name) << i << false;
        }
    }
    void randomAccessEqualsSequentialDecode()
    {
        QFETCH(int, fixture);
        QFETCH(bool, decodedCache);
        const Fixture& f = kFixtures[fixture];
        const std::vector<cv::Mat> sequential = readAll(file(f.name));
        VideoOpenOptions options;
        options.decodedCacheFrames = decodedCache ? options.decodedCacheFrames : 0;
        const auto reader = VideoReader::open(file(f.name), options);
        // Without the cache every backward step decodes from the keyframe (up to 250 frames
        // here), so those rows check fewer frames to stay fast.
        const int randomFrames = decodedCache ? 100 : 40;
        const int backwardsFrom = std::max(0, f.frames - (decodedCache ? 100 : 30));
        std::mt19937 rng(fixture * 17 + 1);
        std::uniform_int_distribution<int> pick(0, f.frames - 1);
        for (int i = 0; i < randomFrames; ++i) {
            const int k = pick(rng);
            QVERIFY2(bytesDifferent(reader->frame(k), sequential[k]) == 0,
                     qPrintable(QString("random frame %1 differs").arg(k)));
        }
        // Backwards, one frame at a time, from the last frame.
        for (int k = f.frames - 1; k >= backwardsFrom; --k)
            QVERIFY2(bytesDifferent(reader->frame(k), sequential[k]) == 0,
                     qPrintable(QString("backwards frame %1 differs").arg(k)));
        // The last frames, forwards after a jump.
        for (int k = f.frames - 3; k < f.frames; ++k)
            QCOMPARE(bytesDifferent(reader->frame(k), sequential[k]), std::int64_t(0));
    }

    void mixedSequentialAndRandomAccess_data()
    {
        QTest::addColumn<int>("seekThreads");
        QTest::newRow("separate seek decoder (default)") << 1;
        QTest::newRow("one shared decoder") << 0;
    }
    void mixedSequentialAndRandomAccess()
    {
        // readNext and frame() use different decoders by default; switching between them
        // mid-stream must not change which picture a number means.
        QFETCH(int, seekThreads);
        const Fixture& f = kFixtures[1]; // open GOPs with B-frames
        VideoOpenOptions options;
        options.seekDecoderThreads = seekThreads;
        const auto reader = VideoReader::open(file(f.name), options);
        const TestPattern pattern(f.width, f.height);
        cv::Mat frame;
        for (int i = 0; i < 20; ++i) {
            QVERIFY(reader->readNext(frame));
            QCOMPARE(pattern.readNumber(frame), std::int64_t(i));
        }
        QCOMPARE(pattern.readNumber(reader->frame(100)), std::int64_t(100));
        QCOMPARE(pattern.readNumber(reader->frame(99)), std::int64_t(99));
        for (int i = 20; i < 70; ++i) {
            QVERIFY(reader->readNext(frame));
            QCOMPARE(pattern.readNumber(frame), std::int64_t(i));
            if (i % 16 == 0)
                QCOMPARE(pattern.readNumber(reader->frame(149 - i)), std::int64_t(149 - i));
        }
    }

    void skippedFramesLeaveTheNextReadExact_data() { fixtures_data(); }
    void skippedFramesLeaveTheNextReadExact()
    {
        // Runs of skips of every length 0..6 between reads, from a seek into the middle of a
        // GOP: each read frame is byte for byte frame(k) of another reader.
        QFETCH(int, fixture);
        const Fixture& f = kFixtures[fixture];
        const auto reader = VideoReader::open(file(f.name));
        const auto random = VideoReader::open(file(f.name));
        reader->seek(3);
        cv::Mat frame;
        int reads = 0;
        for (int gap = 0; reader->position() < f.frames; gap = (gap + 1) % 7) {
            for (int i = 0; i < gap && reader->skipNext(); ++i) {
            }
            const std::int64_t k = reader->position();
            if (!reader->readNext(frame))
                break;
            QVERIFY2(bytesDifferent(frame, random->frame(k)) == 0,
                     qPrintable(QString("frame %1 after %2 skips differs").arg(k).arg(gap)));
            ++reads;
        }
        QVERIFY(reads > f.frames / 5);
        QCOMPARE(reader->position(), std::int64_t(f.frames));
        // Skipping decodes what reading every frame decodes (it is not a seek).
        const auto plain = VideoReader::open(file(f.name));
        plain->seek(3);
        while (plain->readNext(frame)) {
        }
        QCOMPARE(reader->stats().decodedFrames, plain->stats().decodedFrames);
        QCOMPARE(reader->stats().seeks, std::int64_t(1));
    }

    void skipNextStopsAtTheEnd_data()
    {
        QTest::addColumn<bool>("folder");
        QTest::newRow("file") << false;
        QTest::newRow("frame folder") << true;
    }
    void skipNextStopsAtTheEnd()
    {
        QFETCH(bool, folder);
        QTemporaryDir dir;
        const fs::path frames = fs::path(dir.path().toStdString()) / "frames";
        if (folder)
            hp::test::writePatternFolder(frames, 64, 32, 5);
        const auto reader = VideoReader::open(folder ? frames : file("closed.mp4"));
        const std::int64_t count = reader->info().frameCount;
        reader->seek(count - 2);
        QVERIFY(reader->skipNext());
        cv::Mat frame;
        QVERIFY(reader->readNext(frame));
        QCOMPARE(TestPattern(frame.cols, frame.rows).readNumber(frame), count - 1);
        QVERIFY(!reader->skipNext());
        QVERIFY(!reader->readNext(frame));
        QCOMPARE(reader->position(), count);
        reader->seek(count - 1);
        QVERIFY(reader->skipNext());
        QVERIFY(!reader->skipNext());
    }

    void skipNextFailsWhereReadNextFails_data()
    {
        QTest::addColumn<QString>("name");
        for (const char* name : {"closed.mp4", "longgop.mkv", "mpeg4.avi"})
            QTest::newRow(name) << name;
    }
    void skipNextFailsWhereReadNextFails()
    {
        // Garbage inside the stream: skipping every frame fails at exactly the frames that
        // reading them fails at, stays on a failed frame, and goes on after seek(+1).
        QFETCH(QString, name);
        QTemporaryDir dir;
        const fs::path bad = fs::path(dir.path().toStdString()) / qPrintable(name);
        std::string bytes = hp::test::readBytes(file(qPrintable(name)));
        std::mt19937 rng(7);
        for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 4000; ++i)
            bytes[i] = char(rng());
        hp::test::writeBytes(bad, bytes);
        bool wellFormed = true; // every error names the file and leaves position() on it
        const auto failures = [&](bool skip) {
            const auto reader = VideoReader::open(bad);
            std::vector<std::int64_t> failed;
            cv::Mat frame;
            for (;;) {
                const std::int64_t at = reader->position();
                try {
                    if (!(skip ? reader->skipNext() : reader->readNext(frame)))
                        break;
                } catch (const FileError& e) {
                    wellFormed = wellFormed && e.path() == bad && reader->position() == at;
                    failed.push_back(at);
                    reader->seek(at + 1);
                }
            }
            return failed;
        };
        const std::vector<std::int64_t> read = failures(false);
        QCOMPARE(failures(true), read);
        QVERIFY(wellFormed);
        qInfo("%zu damaged frames", read.size());
    }

    void skipNextInAFolderDoesNotReadTheFile()
    {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "frames";
        hp::test::writePatternFolder(folder, 64, 32, 5);
        hp::test::writeBytes(folder / "frame_0000000002.png", "garbage");
        const auto reader = VideoReader::open(folder);
        cv::Mat frame;
        QVERIFY(reader->readNext(frame));
        QVERIFY(reader->skipNext()); // the damaged frame_0000000002.png
        QVERIFY(reader->readNext(frame));
        QCOMPARE(TestPattern(64, 32).readNumber(frame), std::int64_t(2));
        reader->seek(1);
        QVERIFY_THROWS_EXCEPTION(FileError, reader->readNext(frame));
    }

    void decodedCacheMakesStepsBackCheap()
    {
        const Fixture& f = kFixtures[2]; // long GOP: stepping back without it re-decodes
        const auto reader = VideoReader::open(file(f.name));
        reader->frame(f.frames - 1);
        const VideoReaderStats before = reader->stats();
        for (int k = f.frames - 2; k >= f.frames - 33; --k)
            reader->frame(k);
        reader->frame(f.frames - 1);
        const VideoReaderStats after = reader->stats();
        QCOMPARE(after.seeks, before.seeks);
        QCOMPARE(after.decodedFrames, before.decodedFrames);
        QCOMPARE(after.cacheHits - before.cacheHits, std::int64_t(33));
    }

    void decodeFromSaysWhereDecodingStarts()
    {
        const Fixture& f = kFixtures[0]; // closed GOPs of 25 frames
        const auto reader = VideoReader::open(file(f.name));
        QCOMPARE(reader->decodeFrom(60), std::int64_t(50)); // a seek: its keyframe
        QCOMPARE(reader->decodeFrom(50), std::int64_t(50));
        reader->frame(60);
        QCOMPARE(reader->decodeFrom(55), std::int64_t(55));   // kept on the way
        QCOMPARE(reader->decodeFrom(64), std::int64_t(61));   // the run goes on
        QCOMPARE(reader->decodeFrom(120), std::int64_t(100)); // far ahead: a seek again
        // The frames from there decode in order without a seek.
        const std::int64_t seeks = reader->stats().seeks;
        for (std::int64_t k = 61; k <= 64; ++k)
            reader->frame(k);
        QCOMPARE(reader->stats().seeks, seeks);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->decodeFrom(f.frames));

        const fs::path folder = m_dir.filePath("decodefrom-frames").toStdString();
        hp::test::writePatternFolder(folder, 64, 32, 3);
        QCOMPARE(VideoReader::open(folder)->decodeFrom(2), std::int64_t(2)); // all keyframes
    }

    void sparseForwardReadsDoNotSeek()
    {
        // Track mining reads every 6th frame: that must stay one sequential decode.
        const Fixture& f = kFixtures[0];
        VideoOpenOptions options;
        options.decodedCacheFrames = 0;
        const auto reader = VideoReader::open(file(f.name), options);
        const TestPattern pattern(f.width, f.height);
        for (int k = 0; k < f.frames; k += 6)
            QCOMPARE(pattern.readNumber(reader->frame(k)), std::int64_t(k));
        QCOMPARE(reader->stats().seeks, std::int64_t(1));
    }

    void farJumpsSeek()
    {
        const Fixture& f = kFixtures[2];
        VideoOpenOptions options;
        options.decodedCacheFrames = 0;
        const auto reader = VideoReader::open(file(f.name), options);
        const TestPattern pattern(f.width, f.height);
        QCOMPARE(pattern.readNumber(reader->frame(260)), std::int64_t(260));
        const std::int64_t decoded = reader->stats().decodedFrames;
        QVERIFY2(decoded < 60, qPrintable(QString("decoded %1 frames for one seek").arg(decoded)));
        QCOMPARE(pattern.readNumber(reader->frame(5)), std::int64_t(5));
        QCOMPARE(reader->stats().seeks, std::int64_t(2));
    }

    void ntscRateAndFrameTimes()
    {
        const fs::path path = file("ntsc.mp4");
        VideoWriterOptions options;
        options.fpsNumerator = 60000;
        options.fpsDenominator = 1001;
        hp::test::writePatternVideo(path, 160, 96, 90, options);
        const auto reader = VideoReader::open(path);
        QCOMPARE(reader->info().fpsNumerator, 60000);
        QCOMPARE(reader->info().fpsDenominator, 1001);
        QCOMPARE(reader->info().frameCount, std::int64_t(90));
        QVERIFY(!reader->info().variableFrameRate);
        QVERIFY(qAbs(reader->frameTime(89) - 89 * 1001 / 60000.0) < 1e-4);
    }

    void variableFrameRate()
    {
        // Frame k shown at k + k/7 periods: every 7th step is twice as long.
        const fs::path path = file("vfr.mp4");
        const auto ptsOf = [](int k) { return std::int64_t(k + k / 7); };
        hp::test::writePatternVideo(path, 160, 96, 70, VideoWriterOptions{}, ptsOf);
        const auto reader = VideoReader::open(path);
        const VideoInfo& info = reader->info();
        QVERIFY(info.variableFrameRate);
        QCOMPARE(info.frameCount, std::int64_t(70));
        const TestPattern pattern(160, 96);
        for (int k : {0, 6, 7, 8, 13, 14, 69, 35, 1})
            QCOMPARE(pattern.readNumber(reader->frame(k)), std::int64_t(k));
        for (int k : {0, 7, 14, 69})
            QVERIFY2(
                qAbs(reader->frameTime(k) - ptsOf(k) / 30.0) < 1e-3,
                qPrintable(QString("time of frame %1 is %2").arg(k).arg(reader->frameTime(k))));
    }

    void conversionStaysInsideTheImage_data()
    {
        QTest::addColumn<QString>("name");
        QTest::newRow("odd 4:4:4 h264") << "odd.mp4";
        QTest::newRow("odd 4:2:0 mpeg4") << "oddmpeg4.avi";
        QTest::newRow("EPIC 456x256") << "epic.mp4";
        QTest::newRow("multiple of 16") << "closed.mp4";
    }
    void conversionStaysInsideTheImage()
    {
        // swscale's SIMD stores run past the end of a row (widths that are not a multiple of
        // 16). A caller's buffer - here a view into a larger image - is therefore never written
        // into: the reader converts into a buffer of its own with room after the last row.
        QFETCH(QString, name);
        const auto reader = VideoReader::open(file(qPrintable(name)));
        const int w = reader->info().width;
        const int h = reader->info().height;
        const cv::Scalar fill(1, 2, 3);
        cv::Mat canvas(h + 1, w, CV_8UC3, fill);
        cv::Mat out = canvas.rowRange(0, h);
        reader->frame(3, out);
        QVERIFY(out.data != canvas.data);
        QCOMPARE(cv::norm(canvas, cv::Mat(h + 1, w, CV_8UC3, fill), cv::NORM_INF), 0.0);
        QVERIFY(out.isContinuous());
        QCOMPARE(TestPattern(w, h).readNumber(out), std::int64_t(3));
        // The reader's own buffer is reused by the next read, random or sequential.
        const std::uint8_t* own = out.data;
        reader->frame(5, out);
        QCOMPARE(out.data, own);
        reader->seek(6);
        QVERIFY(reader->readNext(out));
        QCOMPARE(out.data, own);
        QCOMPARE(TestPattern(w, h).readNumber(out), std::int64_t(6));
    }

    void indexOutOfRange()
    {
        const auto reader = VideoReader::open(file("intra.mp4"));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->frame(-1));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->frame(40));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->frameTime(40));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->seek(41));
        reader->seek(40);
        cv::Mat frame;
        QVERIFY(!reader->readNext(frame));
        reader->seek(38);
        QVERIFY(reader->readNext(frame));
        QCOMPARE(TestPattern(160, 96).readNumber(frame), std::int64_t(38));
        try {
            reader->frame(1000);
        } catch (const InvalidArgument& e) {
            QVERIFY(std::string(e.what()).find("1000 is outside 0..39") != std::string::npos);
        }
    }

    void indexCacheIsReusedAndInvalidated()
    {
        QTemporaryDir cacheDir;
        VideoOpenOptions options;
        options.indexCacheDir = fs::path(cacheDir.path().toStdString()) / "video-index";
        const fs::path video = file("cached.mp4");
        hp::test::writePatternVideo(video, 160, 96, 50, VideoWriterOptions{});

        const auto first = VideoReader::open(video, options);
        QVERIFY(!first->stats().indexFromCache);
        const std::vector<fs::path> caches = filesIn(options.indexCacheDir);
        QCOMPARE(int(caches.size()), 1);
        QVERIFY(caches[0].filename().string().starts_with("cached.mp4-"));

        const auto second = VideoReader::open(video, options);
        QVERIFY(second->stats().indexFromCache);
        QCOMPARE(second->info().frameCount, std::int64_t(50));
        QCOMPARE(bytesDifferent(second->frame(33), first->frame(33)), std::int64_t(0));

        // A damaged cache file is rebuilt, silently.
        std::string bytes = hp::test::readBytes(caches[0]);
        bytes[bytes.size() / 2] ^= 0x5a;
        hp::test::writeBytes(caches[0], bytes);
        QVERIFY(!VideoReader::open(video, options)->stats().indexFromCache);
        QVERIFY(VideoReader::open(video, options)->stats().indexFromCache);
        hp::test::writeBytes(caches[0], bytes.substr(0, 40));
        QVERIFY(!VideoReader::open(video, options)->stats().indexFromCache);

        // A changed video (other content, other size) is re-indexed.
        hp::test::writePatternVideo(video, 160, 96, 60, VideoWriterOptions{});
        const auto third = VideoReader::open(video, options);
        QVERIFY(!third->stats().indexFromCache);
        QCOMPARE(third->info().frameCount, std::int64_t(60));
        QCOMPARE(TestPattern(160, 96).readNumber(third->frame(59)), std::int64_t(59));
    }

    void indexScanReportsProgressAndCancels()
    {
        CountingFeedback feedback;
        VideoOpenOptions options;
        options.feedback = &feedback;
        VideoReader::open(file("longgop.mkv"), options);
        QVERIFY(feedback.reports > 0);
        QCOMPARE(QString::fromStdString(feedback.unit), QStringLiteral("bytes"));

        CountingFeedback canceling;
        canceling.cancelAfterFirst = true;
        options.feedback = &canceling;
        QVERIFY_THROWS_EXCEPTION(CanceledError, VideoReader::open(file("longgop.mkv"), options));
    }

    void probeMatchesOpen()
    {
        const VideoInfo info = probeVideo(file("closed.mp4"));
        QCOMPARE(info.frameCount, std::int64_t(150));
        QCOMPARE(info.width, 160);
    }

    void frameFolder_data()
    {
        QTest::addColumn<QString>("extension");
        QTest::newRow("png (lossless)") << ".png";
        QTest::newRow("jpg (EPIC)") << ".jpg";
    }
    void frameFolder()
    {
        QFETCH(QString, extension);
        const fs::path folder = file(qPrintable("frames" + extension));
        hp::test::writePatternFolder(folder, 170, 95, 12, extension.toStdString());
        VideoOpenOptions options;
        options.frameFolderFpsNumerator = 50;
        options.frameFolderFpsDenominator = 1;
        const auto reader = VideoReader::open(folder, options);
        const VideoInfo& info = reader->info();
        QVERIFY(info.isFrameFolder);
        QCOMPARE(info.frameCount, std::int64_t(12));
        QCOMPARE(info.width, 170);
        QCOMPARE(info.height, 95);
        QCOMPARE(info.fps, 50.0);
        QCOMPARE(reader->frameTime(10), 0.2);
        const TestPattern pattern(170, 95);
        const bool lossless = extension == ".png";
        cv::Mat frame;
        for (std::int64_t k = 0; reader->readNext(frame); ++k) {
            QCOMPARE(pattern.readNumber(frame), k);
            if (lossless)
                QCOMPARE(bytesDifferent(frame, pattern.frame(k)), std::int64_t(0));
        }
        // Index 0 is frame_0000000001: EPIC numbering is index + 1.
        QCOMPARE(pattern.readNumber(reader->frame(0)), std::int64_t(0));
        QCOMPARE(pattern.readNumber(reader->frame(11)), std::int64_t(11));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, reader->frame(12));
    }

    void frameFolderProblems_data()
    {
        QTest::addColumn<QString>("problem");
        QTest::addColumn<QString>("message");
        QTest::newRow("gap") << "gap"
                             << "frame_0000000003.png is missing";
        QTest::newRow("starts at 2") << "start"
                                     << "frame_0000000001.png is missing";
        QTest::newRow("mixed formats") << "mixed"
                                       << "mixes";
        QTest::newRow("empty") << "empty"
                               << "no video frames";
        QTest::newRow("damaged first frame") << "damaged"
                                             << "cannot decode the image";
    }
    void frameFolderProblems()
    {
        QFETCH(QString, problem);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "frames";
        hp::test::writePatternFolder(folder, 64, 32, 5);
        const auto name = [](int n, const char* ext) {
            char text[64];
            std::snprintf(text, sizeof text, "frame_%010d%s", n, ext);
            return std::string(text);
        };
        if (problem == "gap")
            fs::remove(folder / name(3, ".png"));
        else if (problem == "start")
            fs::remove(folder / name(1, ".png"));
        else if (problem == "mixed")
            fs::rename(folder / name(5, ".png"), folder / name(5, ".jpg"));
        else if (problem == "empty")
            for (int n = 1; n <= 5; ++n)
                fs::remove(folder / name(n, ".png"));
        else if (problem == "damaged")
            hp::test::writeBytes(folder / name(1, ".png"), "not a png");
        try {
            VideoReader::open(folder);
            QFAIL("opened a bad frame folder");
        } catch (const FileError& e) {
            QVERIFY2(QString(e.what()).contains(message), e.what());
        }
    }

    void damagedFrameInFolderNamesTheFile()
    {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "frames";
        hp::test::writePatternFolder(folder, 64, 32, 5);
        hp::test::writeBytes(folder / "frame_0000000004.png", "garbage");
        const auto reader = VideoReader::open(folder);
        reader->frame(2);
        try {
            reader->frame(3);
            QFAIL("decoded a damaged frame");
        } catch (const FileError& e) {
            QVERIFY2(QString(e.what()).contains("frame_0000000004.png"), e.what());
        }
        QCOMPARE(TestPattern(64, 32).readNumber(reader->frame(4)), std::int64_t(4));
    }

    void unreadableFilesGiveFileErrors_data()
    {
        QTest::addColumn<QString>("kind");
        QTest::newRow("missing") << "missing";
        QTest::newRow("empty file") << "empty";
        QTest::newRow("random bytes") << "garbage";
        QTest::newRow("text named .mp4") << "text";
        QTest::newRow("truncated mp4 (index at the end)") << "truncated";
        QTest::newRow("raw H.264 stream (no timestamps)") << "raw";
    }
    void unreadableFilesGiveFileErrors()
    {
        QFETCH(QString, kind);
        QTemporaryDir dir;
        const fs::path bad =
            fs::path(dir.path().toStdString()) / (kind == "raw" ? "bad.h264" : "bad.mp4");
        if (kind == "raw") {
            hp::test::writePatternVideo(bad, 64, 32, 5, VideoWriterOptions{});
        } else if (kind == "empty") {
            hp::test::writeBytes(bad, "");
        } else if (kind == "garbage") {
            std::mt19937 rng(3);
            std::string bytes(100000, '\0');
            for (char& c : bytes)
                c = char(rng());
            hp::test::writeBytes(bad, bytes);
        } else if (kind == "text") {
            hp::test::writeBytes(bad, "this is not a video\n");
        } else if (kind == "truncated") {
            const std::string bytes = hp::test::readBytes(file("closed.mp4"));
            hp::test::writeBytes(bad, bytes.substr(0, bytes.size() / 2));
        }
        try {
            VideoReader::open(bad);
            QFAIL("opened an unreadable file");
        } catch (const FileError& e) {
            QCOMPARE(e.path(), bad);
            QVERIFY(std::string(e.what()).starts_with(bad.string() + ": "));
            if (kind == "raw")
                QVERIFY2(QString(e.what()).contains("no timestamps"), e.what());
        }
    }

    void damagedContentNeverCrashes_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("damage");
        for (const char* name : {"closed.mp4", "longgop.mkv", "mpeg4.avi"}) {
            QTest::addRow("%s, garbage inside", name) << name << "garbage";
            QTest::addRow("%s, truncated", name) << name << "truncated";
        }
    }
    void damagedContentNeverCrashes()
    {
        // Damage past the headers: open may succeed; every frame then decodes or throws a
        // FileError naming the file, sequentially and at random.
        QFETCH(QString, name);
        QFETCH(QString, damage);
        QTemporaryDir dir;
        const fs::path bad = fs::path(dir.path().toStdString()) / qPrintable(name);
        std::string bytes = hp::test::readBytes(file(qPrintable(name)));
        if (damage == "garbage") {
            std::mt19937 rng(7);
            for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 4000; ++i)
                bytes[i] = char(rng());
        } else {
            bytes.resize(bytes.size() * 2 / 3);
        }
        hp::test::writeBytes(bad, bytes);
        std::unique_ptr<VideoReader> reader;
        try {
            reader = VideoReader::open(bad);
        } catch (const FileError& e) {
            QCOMPARE(e.path(), bad);
            return;
        }
        int failures = 0;
        cv::Mat frame;
        for (;;) {
            try {
                if (!reader->readNext(frame))
                    break;
            } catch (const FileError& e) {
                QCOMPARE(e.path(), bad);
                ++failures;
                reader->seek(reader->position() + 1);
            }
        }
        std::mt19937 rng(11);
        for (int i = 0; i < 40; ++i) {
            try {
                reader->frame(std::int64_t(rng() % std::uint64_t(reader->info().frameCount)));
            } catch (const FileError& e) {
                QCOMPARE(e.path(), bad);
                ++failures;
            }
        }
        qInfo("%s: %lld frames, %d failed reads", qPrintable(damage),
              static_cast<long long>(reader->info().frameCount), failures);
    }

private:
    fs::path file(const char* name) const { return hp::test::path(m_dir, name); }

    static std::vector<cv::Mat> readAll(const fs::path& path)
    {
        const auto reader = VideoReader::open(path);
        std::vector<cv::Mat> frames;
        cv::Mat frame;
        while (reader->readNext(frame))
            frames.push_back(frame.clone());
        return frames;
    }

    static std::vector<fs::path> filesIn(const fs::path& folder)
    {
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(folder))
            files.push_back(entry.path());
        return files;
    }

    QTemporaryDir m_dir;
};

QTEST_GUILESS_MAIN(TestVideoReader)
#include "tst_videoreader.moc"
