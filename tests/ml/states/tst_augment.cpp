// SPDX-License-Identifier: GPL-3.0-or-later
// The augmentations of reference.md §3.3 and §3.7: the statistics of every random parameter
// (crop scale and ratio, jitter ranges and rate, op order, grayscale and flip rates, blur
// sigma), and the operations themselves (on known images and against torchvision).
#include "ml/models/detail/torchfile.h"
#include "ml/states/augment.h"

#include "testsupport.h"

#include <opencv2/core.hpp>

#include <torch/torch.h>

#include <cmath>

using namespace hp::ml;

namespace {

constexpr int kDraws = 20000;

RgbImage constant(int w, int h, float r, float g, float b)
{
    RgbImage image(w, h);
    std::fill(image.plane(0), image.plane(0) + image.planeSize(), r);
    std::fill(image.plane(1), image.plane(1) + image.planeSize(), g);
    std::fill(image.plane(2), image.plane(2) + image.planeSize(), b);
    return image;
}

RgbImage fromTensor(const torch::Tensor& t)
{
    RgbImage image(int(t.size(2)), int(t.size(1)));
    const torch::Tensor c = t.contiguous().to(torch::kFloat);
    std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), image.pixels.begin());
    return image;
}

double maxDiff(const RgbImage& a, const torch::Tensor& b)
{
    const RgbImage ref = fromTensor(b);
    double d = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        d = std::max(d, double(std::abs(a.pixels[i] - ref.pixels[i])));
    return d;
}

} // namespace

class TestAugment : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void resizedCropStatistics()
    {
        SampleRng rng(1);
        double areaSum = 0, logRatioSum = 0, minArea = 1, maxArea = 0, minRatio = 9, maxRatio = 0;
        int leftEdge = 0, rightEdge = 0;
        for (int i = 0; i < kDraws; ++i) {
            const CropBox c = drawResizedCrop(128, 128, rng);
            QVERIFY(c.left >= 0 && c.top >= 0 && c.left + c.width <= 128 &&
                    c.top + c.height <= 128);
            const double area = double(c.width) * c.height / (128.0 * 128.0);
            const double ratio = double(c.width) / c.height;
            areaSum += area;
            logRatioSum += std::log(ratio);
            minArea = std::min(minArea, area);
            maxArea = std::max(maxArea, area);
            minRatio = std::min(minRatio, ratio);
            maxRatio = std::max(maxRatio, ratio);
            leftEdge += c.left == 0;
            rightEdge += c.left + c.width == 128;
        }
        // Scale (0.5, 1) up to the rounding of w and h; ratio (3/4, 4/3) log-uniform.
        QVERIFY2(minArea > 0.48 && minArea < 0.52, qPrintable(QString::number(minArea)));
        QVERIFY(maxArea > 0.97 && maxArea <= 1.0);
        QVERIFY(minRatio > 0.72 && minRatio < 0.77);
        QVERIFY(maxRatio > 1.30 && maxRatio < 1.39);
        // Crops that do not fit are redrawn, which favours small ones: torchvision 0.14's
        // get_params gives a mean area of 0.694 on 128 x 128 (20000 draws).
        QVERIFY2(std::abs(areaSum / kDraws - 0.694) < 0.006,
                 qPrintable(QString::number(areaSum / kDraws)));
        QVERIFY(std::abs(logRatioSum / kDraws) < 0.01);
        QVERIFY(leftEdge > 100 && rightEdge > 100);
    }

    void resizedCropFallsBackToCentre()
    {
        SampleRng rng(2);
        // A 128 x 20 strip: no crop of half the area fits a 4/3 aspect, so the central crop of
        // the clamped aspect is used: h = 20, w = round(20 * 4/3) = 27.
        const CropBox c = drawResizedCrop(128, 20, rng);
        QCOMPARE(c.height, 20);
        QCOMPARE(c.width, 27);
        QCOMPARE(c.left, (128 - 27) / 2);
    }

    void colorJitterStatistics()
    {
        SampleRng rng(3);
        int applied = 0;
        int first[4] = {0, 0, 0, 0};
        double lo[4] = {9, 9, 9, 9}, hi[4] = {-9, -9, -9, -9}, sum[4] = {0, 0, 0, 0};
        for (int i = 0; i < kDraws; ++i) {
            const ColorJitterParams p = drawColorJitter(rng);
            applied += p.apply;
            ++first[p.order[0]];
            std::array<int, 4> sorted = p.order;
            std::sort(sorted.begin(), sorted.end());
            QCOMPARE(sorted, (std::array<int, 4>{0, 1, 2, 3}));
            const double v[4] = {p.brightness, p.contrast, p.saturation, p.hue};
            for (int k = 0; k < 4; ++k) {
                lo[k] = std::min(lo[k], v[k]);
                hi[k] = std::max(hi[k], v[k]);
                sum[k] += v[k];
            }
        }
        QVERIFY(std::abs(double(applied) / kDraws - 0.8) < 0.015);
        for (int k = 0; k < 4; ++k)
            QVERIFY(std::abs(double(first[k]) / kDraws - 0.25) < 0.015);
        for (int k = 0; k < 3; ++k) {
            QVERIFY(lo[k] >= 0.2 && lo[k] < 0.21);
            QVERIFY(hi[k] < 1.8 && hi[k] > 1.79);
            QVERIFY(std::abs(sum[k] / kDraws - 1.0) < 0.02);
        }
        QVERIFY(lo[3] >= -0.2 && lo[3] < -0.19);
        QVERIFY(hi[3] < 0.2 && hi[3] > 0.19);
    }

    void simclrParameterStatistics_data()
    {
        QTest::addColumn<bool>("allowFlip");
        QTest::newRow("TSC / SimCLR (flip)") << true;
        QTest::newRow("OHC (no flip)") << false;
    }
    void simclrParameterStatistics()
    {
        QFETCH(bool, allowFlip);
        SampleRng rng(4);
        int flips = 0, grays = 0;
        double sigmaLo = 9, sigmaHi = 0, sigmaSum = 0;
        for (int i = 0; i < kDraws; ++i) {
            const SimClrParams p = drawSimClrParams(128, 128, rng, allowFlip);
            flips += p.flip;
            grays += p.grayscale;
            sigmaLo = std::min(sigmaLo, p.sigma);
            sigmaHi = std::max(sigmaHi, p.sigma);
            sigmaSum += p.sigma;
        }
        QVERIFY(std::abs(double(flips) / kDraws - (allowFlip ? 0.5 : 0.0)) < 0.015);
        QVERIFY(std::abs(double(grays) / kDraws - 0.2) < 0.012);
        QVERIFY(sigmaLo >= 0.1 && sigmaLo < 0.11);
        QVERIFY(sigmaHi < 2.0 && sigmaHi > 1.99);
        QVERIFY(std::abs(sigmaSum / kDraws - 1.05) < 0.02);
        QCOMPARE(blurKernelSize(128), 13);
    }

    void colorOperationsOnKnownImages()
    {
        RgbImage img = constant(4, 4, 0.5f, 0.2f, 0.1f);
        adjustBrightness(img, 1.5);
        QCOMPARE(img.plane(0)[3], 0.75f);
        adjustBrightness(img, 4.0);
        QCOMPARE(img.plane(0)[0], 1.0f); // clamped
        RgbImage c = constant(4, 4, 0.5f, 0.2f, 0.1f);
        adjustContrast(c, 0.0); // every value becomes the grayscale mean
        const float gray = 0.2989f * 0.5f + 0.587f * 0.2f + 0.114f * 0.1f;
        QVERIFY(std::abs(c.plane(2)[5] - gray) < 1e-6);
        RgbImage red = constant(2, 2, 1.0f, 0.0f, 0.0f);
        adjustHue(red, 1.0 / 3.0); // red -> green
        QVERIFY(std::abs(red.plane(0)[0]) < 1e-5 && std::abs(red.plane(1)[0] - 1) < 1e-5);
        RgbImage s = constant(3, 3, 0.9f, 0.3f, 0.6f);
        adjustSaturation(s, 0.0);
        QVERIFY(std::abs(s.plane(0)[0] - s.plane(2)[0]) < 1e-6);
        RgbImage g = constant(3, 3, 0.9f, 0.3f, 0.6f);
        toGrayscale(g);
        QCOMPARE(g.plane(0)[4], g.plane(1)[4]);
    }

    void blurAndFlip()
    {
        RgbImage flat = constant(16, 16, 0.3f, 0.6f, 0.9f);
        gaussianBlur(flat, 13, 1.7);
        for (float v : flat.pixels)
            QVERIFY(std::abs(v - 0.3f) < 1e-5 || std::abs(v - 0.6f) < 1e-5 ||
                    std::abs(v - 0.9f) < 1e-5);
        RgbImage dot = constant(31, 31, 0, 0, 0);
        dot.plane(1)[15 * 31 + 15] = 1.0f;
        gaussianBlur(dot, 13, 1.0);
        double total = 0;
        for (std::size_t i = 0; i < dot.planeSize(); ++i)
            total += dot.plane(1)[i];
        QVERIFY(std::abs(total - 1.0) < 1e-5);
        QVERIFY(std::abs(dot.plane(1)[15 * 31 + 14] - dot.plane(1)[15 * 31 + 16]) < 1e-7);
        // Larger sigma spreads more: the centre keeps less.
        RgbImage wide = constant(31, 31, 0, 0, 0);
        wide.plane(1)[15 * 31 + 15] = 1.0f;
        gaussianBlur(wide, 13, 2.0);
        QVERIFY(wide.plane(1)[15 * 31 + 15] < dot.plane(1)[15 * 31 + 15]);

        RgbImage row = constant(3, 1, 0, 0, 0);
        row.plane(0)[0] = 1.0f;
        flipHorizontal(row);
        QCOMPARE(row.plane(0)[2], 1.0f);
    }

    void plainTransformDoesNotResampleAtSize()
    {
        cv::Mat rgb(8, 8, CV_8UC3, cv::Scalar(255, 0, 51));
        std::vector<float> out(3 * 8 * 8);
        plainTransform(rgb, 8, out.data());
        QVERIFY(std::abs(out[0] - (1.0f - 0.485f) / 0.229f) < 1e-6);
        QVERIFY(std::abs(out[64] - (0.0f - 0.456f) / 0.224f) < 1e-6);
        QVERIFY(std::abs(out[128] - (0.2f - 0.406f) / 0.225f) < 1e-6);
        std::vector<float> small(3 * 4 * 4);
        plainTransform(rgb, 4, small.data()); // a constant image stays constant when resized
        QVERIFY(std::abs(small[5] - out[0]) < 1e-6);
    }

    void simclrTransformWritesNormalisedView()
    {
        cv::Mat rgb(32, 32, CV_8UC3);
        cv::randu(rgb, 0, 255);
        SampleRng rng(5);
        std::vector<float> out(3 * 24 * 24, -100.0f);
        simClrTransform(rgb, drawSimClrParams(32, 32, rng), 24, out.data());
        for (float v : out)
            QVERIFY(v > -2.2f && v < 2.7f); // inside the normalised range of [0, 1]
        std::vector<float> tcn(3 * 24 * 24, -100.0f);
        tcnTransform(rgb, drawTcnParams(32, 32, rng), 24, tcn.data());
        QVERIFY(*std::min_element(tcn.begin(), tcn.end()) > -3.0f);
    }

    void matchesTorchvision()
    {
        QTemporaryDir dir;
        QProcess python;
        python.start(
            QStringLiteral("/usr/bin/python3"),
            {QStringLiteral(HP_SOURCE_DIR "/tests/ml/states/augmentreference.py"), dir.path()});
        if (!python.waitForStarted(10000))
            QSKIP("/usr/bin/python3 not installed");
        QVERIFY(python.waitForFinished(60000));
        if (python.exitCode() != 0)
            QSKIP(qPrintable(QString::fromUtf8(python.readAllStandardError())));
        const auto file = hp::ml::detail::readTorchFile(hp::test::path(dir, "augment.pth"));
        auto tensor = [&](const char* name) { return file.tensor(*file.root.find(name), name); };
        const RgbImage x = fromTensor(tensor("x"));
        struct Case {
            const char* name;
            void (*op)(RgbImage&, double);
            double factor;
        };
        for (const Case& c :
             {Case{"brightness", adjustBrightness, 1.37}, Case{"contrast", adjustContrast, 0.42},
              Case{"saturation", adjustSaturation, 1.61}, Case{"hue_pos", adjustHue, 0.17},
              Case{"hue_neg", adjustHue, -0.11}}) {
            RgbImage y = x;
            c.op(y, c.factor);
            const double d = maxDiff(y, tensor(c.name));
            QVERIFY2(d < 2e-6, qPrintable(QStringLiteral("%1: %2").arg(c.name).arg(d)));
        }
        RgbImage gray = x;
        toGrayscale(gray);
        QVERIFY(maxDiff(gray, tensor("gray")) < 2e-6);
        const RgbImage bicubic = resizeBicubic(x, CropBox{3, 2, 15, 11}, 16);
        const double d = maxDiff(bicubic, tensor("bicubic"));
        QVERIFY2(d < 1e-5, qPrintable(QString::number(d)));
    }
};

QTEST_GUILESS_MAIN(TestAugment)
#include "tst_augment.moc"
