// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/tracks/trackstrips.h"
#include "core/video/testpattern.h"
#include "core/video/videoreader.h"
#include "core/video/videowriter.h"

#include "pythonoracle.h"
#include "testsupport.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat d;
    cv::absdiff(a, b, d);
    const cv::Scalar m = cv::mean(d);
    return (m[0] + m[1] + m[2]) / 3;
}

/// A 456x256 H.264 clip of TestPattern frames (EPIC's frame size).
fs::path writeClip(const QTemporaryDir& dir, int frames)
{
    const fs::path file = hp::test::path(dir, "clip.mp4");
    VideoWriterOptions o;
    o.fpsNumerator = 60000;
    o.fpsDenominator = 1001;
    o.gopSize = 16;
    VideoWriter writer(file, 456, 256, o);
    const TestPattern pattern(456, 256);
    for (int f = 0; f < frames; ++f)
        writer.write(pattern.frame(f));
    writer.finish();
    return file;
}

} // namespace

class TestTrackStrips : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void names()
    {
        QCOMPARE(QString::fromStdString(objectSegmentName("P01_01", 0, 0)),
                 QStringLiteral("P01_01_01_0_0"));
        HandTrack t;
        t.start = 12;
        t.end = 80;
        t.side = HandSide::Right;
        QCOMPARE(QString::fromStdString(handSegmentName("P07_10", t, 1)),
                 QStringLiteral("P07_10_12_80_r_1"));
    }

    void makeSquareKeepsTheCentreAndClips()
    {
        QCOMPARE(makeSquare({10, 20, 30, 60}, 456, 256), (Box{0, 20, 40, 60}));
        QCOMPARE(makeSquare({400, 200, 450, 250}, 456, 256), (Box{400, 200, 450, 250}));
        QCOMPARE(makeSquare({430, 10, 450, 20}, 456, 256), (Box{430, 5, 450, 25}));
        QCOMPARE(makeSquare({440, 10, 460, 70}, 456, 256), (Box{420, 10, 456, 70}));
    }

    void emptyCropIsBlack()
    {
        const cv::Mat frame(256, 456, CV_8UC3, cv::Scalar(200, 100, 50));
        const cv::Mat crop = stripCrop(frame, {0.5, 0.5, 0.5, 0.5});
        QCOMPARE(crop.size(), cv::Size(128, 128));
        QCOMPARE(cv::countNonZero(crop.reshape(1)), 0);
    }

    // Both crop styles against Pillow itself (crop with rounding and zero padding, then
    // LANCZOS = ANTIALIAS or BICUBIC resize). Tolerance: none, the pixels must be equal.
    void cropsEqualPillow()
    {
        HP_REQUIRE_PYTHON("PIL numpy");
        QTemporaryDir dir;
        // Smooth waves plus noise: edges for Lanczos to ring on, texture everywhere.
        cv::Mat frame(256, 456, CV_8UC3);
        cv::Mat noise(256, 456, CV_8UC3);
        cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(40));
        for (int y = 0; y < frame.rows; ++y)
            for (int x = 0; x < frame.cols; ++x)
                for (int c = 0; c < 3; ++c)
                    frame.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(
                        100 + 90 * std::sin(x / (5.0 + c)) * std::cos(y / 7.0) +
                        noise.at<cv::Vec3b>(y, x)[c]);
        const fs::path png = hp::test::path(dir, "frame.png");
        QVERIFY(cv::imwrite(png.string(), frame));
        const std::vector<Box> boxes{{0.1, 0.2, 0.35, 0.7},   // inside
                                     {-0.1, -0.05, 0.2, 0.3}, // zero padding top-left
                                     {0.8, 0.6, 1.1, 1.2},    // zero padding bottom-right
                                     {0.5 / 456, 1.5 / 256, 100.5 / 456, 60.5 / 256}, // halves
                                     {0.3, 0.3, 0.31, 0.32}}; // tiny: an upscale
        QString script = QStringLiteral(
            "import sys, numpy as np\n"
            "from PIL import Image\n"
            "img = Image.open(sys.argv[1]).convert('RGB')\n"
            "W, H = img.size\n"
            "for i, line in enumerate(sys.stdin):\n"
            "    l, t, r, b = (float(v) for v in line.split())\n"
            "    box = (l * W, t * H, r * W, b * H)\n"
            "    img.crop(box).resize((128, 128), Image.LANCZOS).save(f'{sys.argv[2]}/s{i}.png')\n"
            "    w, h = box[2] - box[0], box[3] - box[1]; s = max(w, h)\n"
            "    cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2\n"
            "    sq = (min(max(cx - s / 2, 0), W), min(max(cy - s / 2, 0), H),\n"
            "          min(max(cx + s / 2, 0), W), min(max(cy + s / 2, 0), H))\n"
            "    img.crop(sq).resize((128, 128), Image.BICUBIC).save(f'{sys.argv[2]}/h{i}.png')\n");
        QByteArray input;
        for (const Box& b : boxes)
            input += QStringLiteral("%1 %2 %3 %4\n")
                         .arg(b.left, 0, 'g', 17)
                         .arg(b.top, 0, 'g', 17)
                         .arg(b.right, 0, 'g', 17)
                         .arg(b.bottom, 0, 'g', 17)
                         .toUtf8();
        QByteArray out;
        QString error;
        QVERIFY2(
            hp::test::runPython({"-c", script, QString::fromStdString(png.string()), dir.path()},
                                input, out, error),
            qPrintable(error));
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            // Pillow worked in RGB, we in BGR: compare after loading both as BGR.
            const cv::Mat strip =
                cv::imread(dir.filePath(QStringLiteral("s%1.png").arg(i)).toStdString());
            const cv::Mat hand =
                cv::imread(dir.filePath(QStringLiteral("h%1.png").arg(i)).toStdString());
            QCOMPARE(cv::norm(stripCrop(frame, boxes[i]), strip, cv::NORM_INF), 0.0);
            QCOMPARE(cv::norm(handTrackCrop(frame, boxes[i]), hand, cv::NORM_INF), 0.0);
        }
    }

    void renderStripsInOnePass()
    {
        QTemporaryDir dir;
        const fs::path clip = writeClip(dir, 90);
        const fs::path out = hp::test::path(dir, "strips");
        fs::create_directories(out);
        const std::vector<StripPlan> plans{{out / "a.jpg", 3}, {out / "b.jpg", 2}};
        // Out of order on purpose; slot 1 of b stays black.
        std::vector<CropJob> jobs{{70, 0, 2, {0.1, 0.1, 0.5, 0.6}, CropStyle::Strip},
                                  {10, 0, 0, {0.2, 0.2, 0.4, 0.5}, CropStyle::Strip},
                                  {40, 0, 1, {0.0, 0.3, 0.3, 0.9}, CropStyle::HandTrack},
                                  {12, 1, 0, {0.6, 0.1, 0.9, 0.4}, CropStyle::Strip}};
        const auto reader = VideoReader::open(clip);
        Feedback feedback;
        const CropPassStats stats = renderStrips(*reader, plans, jobs, feedback);
        QCOMPARE(stats.crops, 4LL);
        QCOMPARE(stats.strips, 2LL);
        QCOMPARE(stats.framesDecoded, 61LL); // frames 10 .. 70, each once
        QVERIFY(reader->stats().seeks <= 1);

        const cv::Mat a = cv::imread((out / "a.jpg").string());
        const cv::Mat b = cv::imread((out / "b.jpg").string());
        QCOMPARE(a.size(), cv::Size(384, 128));
        QCOMPARE(b.size(), cv::Size(256, 128));
        const auto reference = VideoReader::open(clip);
        // JPEG (quality 90) is the only difference from the direct crop.
        QVERIFY(meanAbsDiff(a(cv::Rect(0, 0, 128, 128)),
                            stripCrop(reference->frame(10), jobs[1].box)) < 4);
        QVERIFY(meanAbsDiff(a(cv::Rect(128, 0, 128, 128)),
                            handTrackCrop(reference->frame(40), jobs[2].box)) < 4);
        QVERIFY(meanAbsDiff(a(cv::Rect(256, 0, 128, 128)),
                            stripCrop(reference->frame(70), jobs[0].box)) < 4);
        QVERIFY(cv::mean(b(cv::Rect(128, 0, 128, 128)))[0] < 3); // black
    }

    void laterStripsReuseBuffersAndStayBlackWhereEmpty()
    {
        // c is written at frame 6, before d (frame 20) and e (frame 30) open: both are cut in
        // c's buffer, and their slots without a crop must be black, not c's old pixels.
        QTemporaryDir dir;
        const fs::path clip = writeClip(dir, 40);
        const std::vector<StripPlan> plans{{hp::test::path(dir, "c.jpg"), 3},
                                           {hp::test::path(dir, "d.jpg"), 2},
                                           {hp::test::path(dir, "e.jpg"), 3}};
        const Box box{0.2, 0.2, 0.4, 0.5};
        const std::vector<CropJob> jobs{{5, 0, 0, box, CropStyle::Strip},
                                        {5, 0, 1, box, CropStyle::Strip},
                                        {6, 0, 2, box, CropStyle::Strip},
                                        {20, 1, 0, box, CropStyle::Strip},
                                        {30, 2, 2, box, CropStyle::HandTrack}};
        const auto reader = VideoReader::open(clip);
        Feedback feedback;
        QCOMPARE(renderStrips(*reader, plans, jobs, feedback).strips, 3LL);
        const cv::Mat c = cv::imread(plans[0].file.string());
        const cv::Mat d = cv::imread(plans[1].file.string());
        const cv::Mat e = cv::imread(plans[2].file.string());
        QCOMPARE(d.size(), cv::Size(256, 128));
        QCOMPARE(e.size(), cv::Size(384, 128));
        QVERIFY(cv::mean(c(cv::Rect(128, 0, 128, 128)))[0] > 20); // what d and e must not show
        QVERIFY(cv::mean(d(cv::Rect(128, 0, 128, 128)))[0] < 3);
        QVERIFY(cv::mean(e(cv::Rect(0, 0, 256, 128)))[0] < 3);
        const auto reference = VideoReader::open(clip);
        QVERIFY(meanAbsDiff(d(cv::Rect(0, 0, 128, 128)), stripCrop(reference->frame(20), box)) < 4);
        QVERIFY(meanAbsDiff(e(cv::Rect(256, 0, 128, 128)),
                            handTrackCrop(reference->frame(30), box)) < 4);
    }

    void cancelWhileSkipping()
    {
        // Cancelled after the first crop, while the decoder skips towards frame 85.
        class CancelOnProgress final : public Feedback {
        protected:
            void onProgress(const Progress&) override { cancel(); }
        };
        QTemporaryDir dir;
        const fs::path clip = writeClip(dir, 90);
        const std::vector<StripPlan> plans{{hp::test::path(dir, "a.jpg"), 2}};
        const auto reader = VideoReader::open(clip);
        CancelOnProgress feedback;
        QVERIFY_THROWS_EXCEPTION(CanceledError,
                                 renderStrips(*reader, plans,
                                              {{0, 0, 0, {0.1, 0.1, 0.5, 0.5}, CropStyle::Strip},
                                               {85, 0, 1, {0.1, 0.1, 0.5, 0.5}, CropStyle::Strip}},
                                              feedback));
        QVERIFY(reader->position() < 85);
    }

    void badJobsAndShortVideos()
    {
        QTemporaryDir dir;
        const fs::path clip = writeClip(dir, 20);
        const std::vector<StripPlan> plans{{hp::test::path(dir, "a.jpg"), 1}};
        Feedback feedback;
        auto reader = VideoReader::open(clip);
        QVERIFY_THROWS_EXCEPTION(
            InvalidArgument,
            renderStrips(*reader, plans, {{5, 0, 1, {}, CropStyle::Strip}}, feedback));
        QVERIFY_THROWS_EXCEPTION(
            FileError, renderStrips(*reader, plans, {{25, 0, 0, {}, CropStyle::Strip}}, feedback));
        feedback.cancel();
        QVERIFY_THROWS_EXCEPTION(
            CanceledError,
            renderStrips(*reader, plans, {{5, 0, 0, {}, CropStyle::Strip}}, feedback));
    }
};

QTEST_GUILESS_MAIN(TestTrackStrips)
#include "tst_trackstrips.moc"
