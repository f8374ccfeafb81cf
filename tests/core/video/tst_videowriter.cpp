// SPDX-License-Identifier: GPL-3.0-or-later
// VideoWriter, checked through OpenCV's own decoder so the writer is tested independently of
// our reader, and the TestPattern the fixtures are made of.
#include "core/base/error.h"
#include "core/video/testpattern.h"
#include "core/video/videowriter.h"

#include "testsupport.h"

#include <opencv2/videoio.hpp>

using namespace hp::core;
namespace fs = std::filesystem;

class TestVideoWriter : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void patternNumbersReadBack()
    {
        const TestPattern pattern(160, 96);
        for (std::int64_t k : {0, 1, 2, 255, 4097, 65535})
            QCOMPARE(pattern.readNumber(pattern.frame(k)), k);
        QCOMPARE(pattern.readNumber(cv::Mat(96, 160, CV_8UC3, cv::Scalar::all(128))),
                 std::int64_t(-1));
        QVERIFY(cv::norm(pattern.frame(3), pattern.frame(4), cv::NORM_L1) > 0);
    }

    void roundTrip_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<int>("codec");
        QTest::addColumn<int>("bFrames");
        QTest::newRow("h264 mp4 with B-frames")
            << "a.mp4" << 160 << 96 << int(VideoCodec::H264) << 3;
        QTest::newRow("h264 mkv no B-frames") << "b.mkv" << 160 << 96 << int(VideoCodec::H264) << 0;
        QTest::newRow("h264 odd size (4:4:4)")
            << "c.mp4" << 161 << 97 << int(VideoCodec::H264) << 2;
        QTest::newRow("mpeg4 avi") << "d.avi" << 160 << 96 << int(VideoCodec::Mpeg4) << 0;
    }
    void roundTrip()
    {
        QFETCH(QString, name);
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(int, codec);
        QFETCH(int, bFrames);
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, qPrintable(name));
        const TestPattern pattern(width, height);
        VideoWriterOptions options;
        options.codec = VideoCodec(codec);
        options.maxBFrames = bFrames;
        options.gopSize = 12;
        options.quality = codec == int(VideoCodec::H264) ? 18 : 2;
        constexpr int kFrames = 40;
        {
            VideoWriter writer(file, width, height, options);
            for (int k = 0; k < kFrames; ++k)
                writer.write(pattern.frame(k));
            QCOMPARE(writer.framesWritten(), std::int64_t(kFrames));
            QVERIFY(!fs::exists(file)); // only the temp file exists until finish()
            writer.finish();
        }
        QVERIFY(fs::exists(file));
        cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
        QVERIFY(capture.isOpened());
        QCOMPARE(int(capture.get(cv::CAP_PROP_FRAME_WIDTH)), width);
        QCOMPARE(int(capture.get(cv::CAP_PROP_FRAME_HEIGHT)), height);
        cv::Mat decoded;
        int k = 0;
        while (capture.read(decoded)) {
            QCOMPARE(pattern.readNumber(decoded), std::int64_t(k));
            ++k;
        }
        QCOMPARE(k, kFrames);
    }

    void unfinishedWriterLeavesNoFile()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "gone.mp4");
        {
            VideoWriter writer(file, 64, 32);
            writer.write(cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(7)));
        }
        QVERIFY(fs::is_empty(dir.path().toStdString()));
    }

    void refusesBadInput()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "x.mp4");
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, VideoWriter(file, 0, 10));
        VideoWriterOptions badFps;
        badFps.fpsDenominator = 0;
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, VideoWriter(file, 64, 32, badFps));
        QVERIFY_THROWS_EXCEPTION(FileError,
                                 VideoWriter(hp::test::path(dir, "x.unknownext"), 64, 32));
        QVERIFY_THROWS_EXCEPTION(FileError,
                                 VideoWriter(hp::test::path(dir, "no/such/dir.mp4"), 64, 32));
        VideoWriter writer(file, 64, 32);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, writer.write(cv::Mat(32, 65, CV_8UC3)));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, writer.write(cv::Mat(32, 64, CV_8UC1)));
        writer.write(cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(1)), 5);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, writer.write(cv::Mat(32, 64, CV_8UC3), 5));
        writer.finish();
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, writer.finish());
    }

    void ntscRateIsExact()
    {
        QTemporaryDir dir;
        const fs::path file = hp::test::path(dir, "ntsc.mp4");
        VideoWriterOptions options;
        options.fpsNumerator = 60000;
        options.fpsDenominator = 1001;
        VideoWriter writer(file, 64, 32, options);
        for (int k = 0; k < 10; ++k)
            writer.write(cv::Mat(32, 64, CV_8UC3, cv::Scalar::all(k * 20)));
        writer.finish();
        cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
        QVERIFY(qAbs(capture.get(cv::CAP_PROP_FPS) - 60000.0 / 1001) < 1e-3);
    }
};

QTEST_GUILESS_MAIN(TestVideoWriter)
#include "tst_videowriter.moc"
