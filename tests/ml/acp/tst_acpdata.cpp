// SPDX-License-Identifier: GPL-3.0-or-later
// ACP data generation and the torch-free inference pieces (reference §5.1, §5.6-§5.8):
// geometry, sampling statistics, target masks, balanced epochs, pasting and painting, the
// progressive pass plan and EPIC-ROI-style scoring.
#include "core/base/error.h"
#include "core/eval/roibenchmark.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acpgeometry.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acpsampler.h"
#include "ml/acp/graspclasses.h"
#include "ml/acp/heatmapaccumulator.h"
#include "ml/acp/heatmappredictor.h"
#include "ml/acp/roievaluation.h"
#include "ml/states/samplerng.h"

#include "testsupport.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>
#include <set>

using namespace hp;
using namespace hp::ml;
using core::Box;

Q_DECLARE_METATYPE(hp::core::Box)

namespace {

/// A textured 456x256 RGB frame with no zero red value.
cv::Mat texturedFrame(int width = 456, int height = 256, int seed = 1)
{
    cv::Mat frame(height, width, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(frame, cv::RNG::UNIFORM, cv::Scalar::all(40), cv::Scalar::all(220));
    return frame;
}

/// Two contact hands, two kept objects, one too unsure and one too large.
core::AcpFrame sampleRecord()
{
    core::AcpFrame f;
    f.leftHand = Box{0.10, 0.50, 0.20, 0.70};
    f.rightHand = Box{0.60, 0.50, 0.70, 0.75};
    f.objects = {Box{0.30, 0.20, 0.42, 0.45}, Box{0.75, 0.10, 0.85, 0.30},
                 Box{0.40, 0.40, 0.50, 0.60}, Box{0.0, 0.0, 0.6, 0.9}};
    f.objectScores = {0.95f, 0.81f, 0.5f, 0.99f};
    return f;
}

bool near(double a, double b, double tol = 1e-9)
{
    return std::abs(a - b) <= tol;
}

} // namespace

class TestAcpData : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void graspClasses()
    {
        QCOMPARE(int(graspNames().size()), 33);
        QCOMPARE(QString::fromUtf8(graspName(0).data(), int(graspName(0).size())),
                 QStringLiteral("Large Diameter"));
        QCOMPARE(QString::fromUtf8(graspName(32).data()), QStringLiteral("Inferior Pincer"));
        QCOMPARE(QString::fromUtf8(graspName(27).data()), QStringLiteral("Sphere 3-Finger"));
        QCOMPARE(int(gun71Labels().size()), kGun71ClassCount);
        QCOMPARE(gun71Index("G01").value(), 0);
        QCOMPARE(gun71Index("G33").value(), 32);
        QCOMPARE(gun71Index("G51").value(), 49);
        QCOMPARE(gun71Index("G73").value(), 70);
        QVERIFY(!gun71Index("G50"));
        QVERIFY(!gun71Index("G61"));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, graspName(33));
    }

    void gun71LabelsMatchTheReferenceCsv()
    {
        HP_REQUIRE_SHARED_DATA("acp-demo/gun71_train.csv");
        const auto labels = readGun71CsvLabels(test::sharedDataDir() / "acp-demo/gun71_train.csv");
        QVERIFY(labels == gun71Labels());
    }

    void contextGeometry_data()
    {
        QTest::addColumn<int>("layout");
        QTest::addColumn<Box>("context");
        QTest::addColumn<int>("blockTop");
        // Square [100, 100, 140, 140]: s = 40, centre (120, 120).
        QTest::newRow("bottom-centre (paper)")
            << int(ContextLayout::BottomCentre) << Box{80, 60, 160, 140} << 64;
        QTest::newRow("centre (symmetric ablation)")
            << int(ContextLayout::Centre) << Box{80, 80, 160, 160} << 32;
    }
    void contextGeometry()
    {
        QFETCH(int, layout);
        QFETCH(Box, context);
        QFETCH(int, blockTop);
        const Box got = contextBox({100, 100, 140, 140}, ContextLayout(layout));
        QCOMPARE(got, context);
        const MaskBlock block = maskBlock(ContextLayout(layout));
        QCOMPARE(block.top, blockTop);
        QCOMPARE(block.left, 32);
        QCOMPARE(block.size, 64);
        // §5.7's form of the same box: [x - s/2, y - s, x + 1.5s, y + s].
        if (ContextLayout(layout) == ContextLayout::BottomCentre)
            QCOMPARE(got, (Box{100 - 20, 100 - 40, 100 + 60, 100 + 40}));
    }

    void expandToSquare_data()
    {
        QTest::addColumn<Box>("box");
        QTest::addColumn<Box>("square");
        QTest::newRow("tall, centred") << Box{100, 50, 120, 90} << Box{90, 50, 130, 90};
        QTest::newRow("tall, left border too close") << Box{5, 50, 25, 90} << Box{5, 50, 45, 90};
        QTest::newRow("tall, right border too close")
            << Box{440, 50, 450, 80} << Box{420, 50, 450, 80};
        QTest::newRow("wide, top border too close") << Box{100, 2, 140, 12} << Box{100, 2, 140, 42};
        QTest::newRow("wide, centred") << Box{100, 100, 140, 120} << Box{100, 90, 140, 130};
        QTest::newRow("square unchanged") << Box{1, 2, 11, 12} << Box{1, 2, 11, 12};
    }
    void expandToSquare()
    {
        QFETCH(Box, box);
        QFETCH(Box, square);
        QCOMPARE(hp::ml::expandToSquare(box, 456, 256), square);
    }

    void linspaceMatchesNumpy()
    {
        // int(np.linspace(0, 1890, 80)): 0, 23, 47, ..., 956 at 40, 1890 last.
        const auto xs = linspaceInts(0, 1890, 80);
        QCOMPARE(int(xs.size()), 80);
        QCOMPARE(xs[0], 0);
        QCOMPARE(xs[1], 23);
        QCOMPARE(xs[2], 47);
        QCOMPARE(xs[40], 956);
        QCOMPARE(xs[79], 1890);
        QCOMPARE(int(linspaceInts(3, 3, 1).size()), 1);
        QVERIFY(linspaceInts(0, 1, 0).empty());
        // The paper's protocol: 4,000 squares per size, 12,000 at 1920x1080.
        QCOMPARE(int(gridSquares(1920, 1080, 30, 80, 50).size()), 4000);
        QCOMPARE(InferenceGrid{}.patchCount(1920, 1080), std::int64_t(12000));
        QCOMPARE(InferenceGrid::gao().patchCount(640, 480), std::int64_t(1600));
        const auto squares = gridSquares(640, 480, 80, 40, 40);
        QCOMPARE(squares.back(), (Box{560, 400, 640, 480}));
        QVERIFY(gridSquares(20, 20, 30, 4, 4).empty());
    }

    void sampleSquareInsideStatistics()
    {
        const Box region{10, 20, 300, 200};
        double minSide = 1e9, maxSide = 0;
        for (int i = 0; i < 2000; ++i) {
            SampleRng rng(7, 0, std::uint64_t(i));
            const Box b = sampleSquareInside(region, 20, 30, 26, 39, rng);
            QVERIFY(near(b.width(), b.height()));
            minSide = std::min(minSide, b.width());
            maxSide = std::max(maxSide, b.width());
            QVERIFY(b.left >= region.left && b.right <= region.right + 1e-9);
            QVERIFY(b.top >= region.top && b.bottom <= region.bottom + 1e-9);
        }
        // side = max(U(20, 26), U(30, 26)): between 26 and 30.
        QVERIFY2(minSide >= 26 - 1e-9 && maxSide <= 30 + 1e-9,
                 qPrintable(QStringLiteral("%1..%2").arg(minSide).arg(maxSide)));
    }

    void targetMaskTruncatesCoordinates()
    {
        AcpFrameBoxes boxes;
        boxes.objects = {Box{10.7, 5.2, 20.9, 8.99}};
        const cv::Mat mask = acpTargetMask(boxes, 40, 20, true, true);
        QCOMPARE(cv::countNonZero(mask), 3 * 10); // rows 5..7, cols 10..19
        QCOMPARE(int(mask.at<std::uint8_t>(5, 10)), 255);
        QCOMPARE(int(mask.at<std::uint8_t>(8, 10)), 0);
        QCOMPARE(int(mask.at<std::uint8_t>(5, 20)), 0);
        boxes.leftHand = Box{0, 0, 2, 2};
        QCOMPARE(cv::countNonZero(acpTargetMask(boxes, 40, 20, false, true)), 30);
        QCOMPARE(cv::countNonZero(acpTargetMask(boxes, 40, 20, true, false)), 4);
    }

    void objectFilter()
    {
        const AcpFrameBoxes boxes = acpFrameBoxes(sampleRecord(), 456, 256, {});
        QCOMPARE(int(boxes.objects.size()), 2); // 0.5 is not > 0.8; 273 px is not < 150
        QVERIFY(near(boxes.leftHand->left, 45.6, 1e-9));
    }

    void samplingStatistics()
    {
        const cv::Mat frame = texturedFrame();
        const core::AcpFrame record = sampleRecord();
        const AcpFrameBoxes boxes = acpFrameBoxes(record, 456, 256, {});
        std::map<PatchKind, int> kinds;
        int flipped = 0, blurred = 0, n = 3000;
        double positiveTarget = 0, negativeTarget = 0;
        int negatives = 0, positives = 0;
        for (int i = 0; i < n; ++i) {
            SampleRng rng(11, 0, std::uint64_t(i));
            const std::optional<AcpSample> s = sampleAcpPatch(frame, record, {}, rng);
            QVERIFY(s);
            ++kinds[s->kind];
            flipped += s->flipped;
            blurred += s->blurred;
            QCOMPARE(s->input.size(), cv::Size(128, 128));
            QCOMPARE(s->target.size(), cv::Size(64, 64));
            // The hidden block is black, the rest of the context is not.
            QCOMPARE(cv::countNonZero(s->input(cv::Rect(32, 64, 64, 64)).reshape(1)), 0);
            // 2s x 2s context with the square at the bottom centre.
            const double side = s->square.width();
            QVERIFY(near(s->square.height(), side, 1e-9));
            QVERIFY(near(s->context.width(), 2 * side, 1e-9));
            QVERIFY(near(s->context.bottom, s->square.bottom, 1e-9));
            QVERIFY(near(s->context.center().x, s->square.center().x, 1e-9));
            QCOMPARE(s->handSampled, s->kind == PatchKind::HandPositive);
            const double targetMean = cv::mean(s->target)[0];
            QVERIFY(targetMean >= 0 && targetMean <= 1);
            if (s->kind == PatchKind::HandPositive) {
                ++positives;
                positiveTarget += targetMean;
                QCOMPARE(s->hand.size(), cv::Size(128, 128));
                Box hand = s->side == core::HandSide::Left ? *boxes.leftHand : *boxes.rightHand;
                if (s->flipped)
                    hand = {456 - hand.right, hand.top, 456 - hand.left, hand.bottom};
                const Box sq = hp::ml::expandToSquare(hand, 456, 256);
                const double ratio = side / sq.width();
                // expand_to_square().scale(1.1).scale(U(1.0, 1.3)), centred on the hand square.
                QVERIFY2(ratio >= 1.1 - 1e-9 && ratio <= 1.43 + 1e-9,
                         qPrintable(QString::number(ratio)));
                QVERIFY(near(s->square.center().x, sq.center().x, 1e-6));
                QVERIFY(near(s->square.center().y, sq.center().y, 1e-6));
            } else if (s->kind == PatchKind::HandNegative) {
                ++negatives;
                negativeTarget += targetMean;
                QVERIFY(s->hand.empty());
                QVERIFY(s->square.left >= 0 && s->square.right <= 455 + 1e-9);
            } else {
                QCOMPARE(int(s->kind), int(PatchKind::Object));
                // Inside an object scaled by 1.2, side 0.5..0.75 of the object's size.
                bool fits = false;
                for (Box o : boxes.objects) {
                    if (s->flipped)
                        o = {456 - o.right, o.top, 456 - o.left, o.bottom};
                    const Box big = o.scaledAboutCenter(1.2);
                    if (side >= 0.5 * std::min(o.width(), o.height()) - 1e-9 &&
                        side <= 0.75 * std::max(o.width(), o.height()) + 1e-9 &&
                        s->square.left >= big.left - 1e-9 && s->square.right <= big.right + 1e-9)
                        fits = true;
                }
                QVERIFY(fits);
            }
        }
        // ch uniform in {0, 1, 2}; hands split 50/50 into positives and negatives.
        const auto rate = [&](PatchKind k) { return double(kinds[k]) / n; };
        QVERIFY2(std::abs(rate(PatchKind::Object) - 1.0 / 3) < 0.04,
                 qPrintable(QString::number(rate(PatchKind::Object))));
        QVERIFY(std::abs(rate(PatchKind::HandPositive) - 1.0 / 3) < 0.04);
        QVERIFY(std::abs(rate(PatchKind::HandNegative) - 1.0 / 3) < 0.04);
        QVERIFY(std::abs(flipped / double(n) - 0.5) < 0.04);
        QVERIFY(std::abs(blurred / double(n) - 0.5) < 0.04);
        // Hand squares are mostly hand; random squares mostly not.
        QVERIFY2(positiveTarget / positives > 0.4,
                 qPrintable(QString::number(positiveTarget / positives)));
        QVERIFY(negativeTarget / negatives < positiveTarget / positives / 2);
    }

    void ablationSwitches()
    {
        const cv::Mat frame = texturedFrame();
        const core::AcpFrame record = sampleRecord();
        AcpSamplingOptions noHand;
        noHand.useHands = false;
        std::map<PatchKind, int> kinds;
        for (int i = 0; i < 600; ++i) {
            SampleRng rng(3, 1, std::uint64_t(i));
            const auto s = sampleAcpPatch(frame, record, noHand, rng);
            QVERIFY(s);
            QVERIFY(!s->handSampled);
            ++kinds[s->kind];
        }
        QCOMPARE(int(kinds.size()), 2);
        QVERIFY(std::abs(kinds[PatchKind::Random] / 600.0 - 0.5) < 0.07);

        AcpSamplingOptions noObject;
        noObject.useObjects = false;
        AcpSamplingOptions visible;
        visible.hideHand = false;
        AcpSamplingOptions centred;
        centred.context = ContextLayout::Centre;
        int nonZeroBlocks = 0;
        for (int i = 0; i < 200; ++i) {
            SampleRng a(5, 2, std::uint64_t(i)), b(5, 3, std::uint64_t(i)),
                c(5, 4, std::uint64_t(i));
            QVERIFY(sampleAcpPatch(frame, record, noObject, a)->kind != PatchKind::Object);
            const auto v = sampleAcpPatch(frame, record, visible, b);
            nonZeroBlocks += cv::countNonZero(v->input(cv::Rect(32, 64, 64, 64)).reshape(1)) > 0;
            const auto s = sampleAcpPatch(frame, record, centred, c);
            QVERIFY(near(s->context.center().y, s->square.center().y, 1e-9));
            QCOMPARE(cv::countNonZero(s->input(cv::Rect(32, 32, 64, 64)).reshape(1)), 0);
        }
        QCOMPARE(nonZeroBlocks, 200);

        // A frame without hands or objects cannot give a sample.
        core::AcpFrame empty;
        SampleRng rng(1);
        QVERIFY(!sampleAcpPatch(frame, empty, {}, rng));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 sampleAcpPatch(cv::Mat(8, 8, CV_8UC1), record, {}, rng));
    }

    void handCropIsMirroredForTheLeftHand()
    {
        cv::Mat frame(256, 456, CV_8UC3, cv::Scalar(0, 0, 0));
        frame(cv::Rect(100, 100, 20, 40)).setTo(cv::Scalar(200, 10, 10));
        frame(cv::Rect(100, 100, 5, 40)).setTo(cv::Scalar(10, 200, 10)); // green left edge
        const Box hand{100, 100, 120, 140};
        const cv::Mat right = acpHandCrop(frame, hand, false);
        const cv::Mat left = acpHandCrop(frame, hand, true);
        QCOMPARE(right.size(), cv::Size(128, 128));
        cv::Mat mirrored;
        cv::flip(right, mirrored, 1);
        QCOMPARE(cv::norm(left, mirrored, cv::NORM_INF), 0.0);
        QVERIFY(right.at<cv::Vec3b>(64, 64)[0] > 100);
    }

    void balancedEpochs()
    {
        // Participant A has 300 items, B 30: B should still make about half of an epoch.
        std::vector<cv::Mat> images(330, cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(9)));
        std::vector<core::AcpFrame> records(330);
        std::vector<std::string> participants(330, "P01");
        for (int i = 300; i < 330; ++i)
            participants[std::size_t(i)] = "P02";
        const AcpDataset data = AcpDataset::fromImages(images, records, participants);
        QCOMPARE(int(data.participants().size()), 2);
        // The first draw is as likely to come from either participant; without replacement
        // B's share then falls as its few items are used up (numpy's choice(p, replace=False)).
        double firstFromB = 0, fromB = 0;
        for (int run = 0; run < 400; ++run) {
            SampleRng rng(run);
            const auto order = data.balancedOrder(40, rng);
            QCOMPARE(int(std::set<std::int64_t>(order.begin(), order.end()).size()), 40);
            firstFromB += order.front() >= 300;
            for (const auto i : order)
                fromB += i >= 300;
        }
        QVERIFY2(std::abs(firstFromB / 400 - 0.5) < 0.08,
                 qPrintable(QString::number(firstFromB / 400)));
        QVERIFY2(fromB / (400 * 40) > 0.35 && fromB / (400 * 40) < 0.5,
                 qPrintable(QString::number(fromB / 16000)));
        // More than the items: whole rounds, every item equally often.
        SampleRng rng(9);
        const auto order = data.balancedOrder(660, rng);
        std::map<std::int64_t, int> counts;
        for (const auto i : order)
            ++counts[i];
        QCOMPARE(int(counts.size()), 330);
        for (const auto& [item, count] : counts)
            QCOMPARE(count, 2);
        QCOMPARE(data.image(0).size(), cv::Size(4, 4));
    }

    void pasteAreaFloorsTheSquare()
    {
        const PasteArea a = pasteArea({10.5, 20.2, 40.5, 50.2}, 100, 100);
        QCOMPARE(a.left, 10);
        QCOMPARE(a.top, 20);
        QCOMPARE(a.width, 30);
        QCOMPARE(a.height, 30);
        const PasteArea clipped = pasteArea({90, -5, 120, 25}, 100, 100);
        QCOMPARE(clipped.inside, cv::Rect(90, 0, 10, 25));
    }

    void constantOutputsPasteToAUniformMap()
    {
        RoiAccumulator acc(120, 80);
        const std::vector<float> map(64 * 64, 0.7f);
        const std::vector<Box> squares{
            {0, 0, 40, 40}, {20, 10, 60, 50}, {30, 30, 60, 60}, {5.5, 5.5, 25.5, 25.5}};
        for (const Box& s : squares)
            acc.add(s, map);
        const cv::Mat h = acc.heatmap();
        QCOMPARE(acc.count().at<float>(35, 35), 3.0f); // squares 1, 2 and 3
        QCOMPARE(acc.count().at<float>(15, 15), 2.0f); // squares 1 and 4
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 120; ++x) {
                const float v = h.at<float>(y, x);
                if (acc.count().at<float>(y, x) > 0)
                    QVERIFY2(std::abs(v - 0.7f) < 1e-5f,
                             qPrintable(QStringLiteral("%1 at %2,%3").arg(v).arg(x).arg(y)));
                else
                    QCOMPARE(v, 0.0f);
            }
        QVERIFY(acc.coverage() > 0.2 && acc.coverage() < 0.5);
        cv::Mat image(80, 120, CV_8UC3, cv::Scalar::all(50));
        image(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar(0, 50, 50));
        const cv::Mat red = acc.heatmap(&image);
        QCOMPARE(red.at<float>(5, 5), 0.0f);
        QVERIFY(std::abs(red.at<float>(20, 20) - 0.7f) < 1e-5f);
    }

    void graspPaintingAverages()
    {
        GraspAccumulator acc(50, 40, 2);
        acc.add({0, 0, 20, 20}, std::vector<float>{1.0f, 0.2f});
        acc.add({10, 10, 30, 30}, std::vector<float>{0.0f, 0.6f});
        const std::vector<float> avg = acc.average();
        const auto at = [&](int x, int y, int c) { return avg[std::size_t((y * 50 + x) * 2 + c)]; };
        QVERIFY(std::abs(at(5, 5, 0) - 1.0f) < 1e-4f);
        QVERIFY(std::abs(at(15, 15, 0) - 0.5f) < 1e-4f);
        QVERIFY(std::abs(at(15, 15, 1) - 0.4f) < 1e-4f);
        QVERIFY(std::abs(at(25, 25, 1) - 0.6f) < 1e-4f);
        QCOMPARE(at(40, 35, 0), 0.0f);
        QCOMPARE(at(20, 5, 0), 0.0f); // right edge exclusive
        // Brute force on random squares.
        cv::RNG rng(4);
        GraspAccumulator random(37, 29, 3);
        std::vector<double> sum(37 * 29 * 3, 0), count(37 * 29, 0);
        for (int i = 0; i < 40; ++i) {
            const double x = rng.uniform(-5.0, 30.0), y = rng.uniform(-5.0, 25.0),
                         s = rng.uniform(2.0, 15.0);
            const std::vector<float> v{float(rng.uniform(0.0, 1.0)), float(rng.uniform(0.0, 1.0)),
                                       float(rng.uniform(0.0, 1.0))};
            random.add({x, y, x + s, y + s}, v);
            const PasteArea a = pasteArea({x, y, x + s, y + s}, 37, 29);
            for (int yy = a.inside.y; yy < a.inside.y + a.inside.height; ++yy)
                for (int xx = a.inside.x; xx < a.inside.x + a.inside.width; ++xx) {
                    count[std::size_t(yy * 37 + xx)] += 1;
                    for (int c = 0; c < 3; ++c)
                        sum[std::size_t((yy * 37 + xx) * 3 + c)] += v[std::size_t(c)];
                }
        }
        const auto got = random.average();
        for (std::size_t i = 0; i < got.size(); ++i) {
            const double n = count[i / 3];
            const double want = n > 0 ? sum[i] / (n + 1e-5) : 0.0;
            QVERIFY(std::abs(got[i] - want) < 1e-4);
        }
    }

    void affordanceAndGray8()
    {
        cv::Mat roi(1, 2, CV_32FC1);
        roi.at<float>(0, 0) = 0.5f;
        roi.at<float>(0, 1) = 1.0f;
        const auto a = affordanceMaps(roi, std::vector<float>{0.2f, 0.4f, 0.6f, 0.8f}, 2);
        QCOMPARE(a, (std::vector<float>{0.1f, 0.2f, 0.6f, 0.8f}));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument,
                                 affordanceMaps(roi, std::vector<float>{1, 2}, 2));
        cv::Mat m(1, 4, CV_32FC1);
        m.at<float>(0, 0) = 0.999f;
        m.at<float>(0, 1) = 1.0f;
        m.at<float>(0, 2) = 0.5f;
        m.at<float>(0, 3) = -0.2f;
        const cv::Mat g = heatmapToGray8(m);
        QCOMPARE(int(g.at<std::uint8_t>(0, 0)), 254); // truncation, as numpy's astype
        QCOMPARE(int(g.at<std::uint8_t>(0, 1)), 255);
        QCOMPARE(int(g.at<std::uint8_t>(0, 2)), 127);
        QCOMPARE(int(g.at<std::uint8_t>(0, 3)), 0);
    }

    void handRegionFilter()
    {
        cv::Mat mask(100, 100, CV_8UC1, cv::Scalar(0));
        mask(cv::Rect(50, 50, 10, 10)).setTo(128);
        mask(cv::Rect(0, 0, 10, 10)).setTo(255);
        const HandRegionFilter filter(mask);
        QVERIFY(filter.touchesHand({40, 40, 51, 51}));
        QVERIFY(!filter.touchesHand({0, 0, 50, 50}));
        QVERIFY(!filter.touchesHand({0, 0, 50.5, 50.5})); // rounds half to even: 50
        QVERIFY(filter.touchesHand({0, 0, 51.5, 51.5}));  // 52
        QVERIFY(!filter.touchesHand({-80, -80, 10, 10})); // zero padding outside
        QVERIFY(filter.touchesHand({55, 55, 300, 300}));
    }

    void progressivePassesCoverEverySquareOnce()
    {
        const InferenceGrid grid;
        const auto passes = progressivePasses(1920, 1080, grid, 96);
        QCOMPARE(int(passes.size()), 4); // coarse 80, rest of 80, 50, 30
        QVERIFY(passes[0].size() <= 96);
        QCOMPARE(int(passes[0].size()), 12 * 8);
        std::set<std::int64_t> all;
        std::size_t total = 0;
        for (const auto& p : passes) {
            total += p.size();
            all.insert(p.begin(), p.end());
        }
        QCOMPARE(int(total), 12000);
        QCOMPARE(int(all.size()), 12000);
        // The first two passes are the 80 px squares (the third scale of the grid).
        const auto squares = inferenceSquares(1920, 1080, grid);
        for (const auto i : passes[0])
            QCOMPARE(squares[std::size_t(i)].width(), 80.0);
        for (const auto i : passes[2])
            QCOMPARE(squares[std::size_t(i)].width(), 50.0);
    }

    void optionParsing()
    {
        QCOMPARE(parseScales("30,50,80"), (std::vector<double>{30, 50, 80}));
        int c = 0, r = 0;
        parseGrid("80x50", c, r);
        QCOMPARE(c, 80);
        QCOMPARE(r, 50);
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, parseScales("30,-1"));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, parseGrid("80", c, r));
        QVERIFY_THROWS_EXCEPTION(core::InvalidArgument, parseContextLayout("sideways"));
    }

    void roiScoring()
    {
        // Ground truth: a block of positives, a hand region that is ignored.
        cv::Mat gt(256, 456, CV_8UC1, cv::Scalar(0));
        gt(cv::Rect(180, 90, 100, 80)).setTo(255);
        gt(cv::Rect(0, 200, 100, 56)).setTo(128);
        core::ScoreHistogram perfect, uniform, centre;
        poolRoiFrame(perfect, gt, (gt == 255), 0);
        poolRoiFrame(uniform, gt, uniformHeatmap(gt.size()), 0);
        poolRoiFrame(centre, gt, centreBiasHeatmap(gt.size()), kAcpBlurRadius);
        QVERIFY(roiAveragePrecision(perfect) > 0.99);
        const double rate = double(uniform.positiveCount()) /
                            double(uniform.positiveCount() + uniform.negativeCount());
        // A constant map's curve is (R=1, P=rate) and (R=0, P=1): the trapezoid gives (1+rate)/2.
        QVERIFY(std::abs(roiAveragePrecision(uniform) - (1 + rate) / 2) < 1e-9);
        QVERIFY(roiAveragePrecision(centre) > roiAveragePrecision(uniform));
    }

    void roiCurveDiagnosticsLeaveOutTheEndPoint()
    {
        cv::Mat gt(256, 456, CV_8UC1, cv::Scalar(0));
        gt(cv::Rect(180, 90, 100, 80)).setTo(255);
        core::ScoreHistogram perfect, uniform;
        poolRoiFrame(perfect, gt, (gt == 255), 0);
        poolRoiFrame(uniform, gt, uniformHeatmap(gt.size()), 0);
        const double rate = double(uniform.positiveCount()) /
                            double(uniform.positiveCount() + uniform.negativeCount());
        const RoiCurveDiagnostics constant = roiCurveDiagnostics(uniform);
        QCOMPARE(constant.trapezoidNoEndPoint, 0.0);
        QVERIFY(std::abs(constant.stepAveragePrecision - rate) < 1e-12);
        // The mask's edges get intermediate scores from the ANTIALIAS resize, so the curve has
        // several points, all of precision ~1. Without the end point the trapezoid starts at
        // the top threshold's recall: the exact AP less the segment from (0, 1) to that point.
        const RoiCurveDiagnostics exact = roiCurveDiagnostics(perfect);
        QVERIFY(exact.stepAveragePrecision > 0.99);
        const std::vector<core::PrPoint> curve = core::precisionRecallCurve(perfect);
        QVERIFY(curve.size() > 3);
        const core::PrPoint& top = curve[curve.size() - 2];
        QVERIFY(std::abs(roiAveragePrecision(perfect) - exact.trapezoidNoEndPoint -
                         top.recall * (1 + top.precision) / 2) < 1e-12);
        QVERIFY(std::isnan(roiCurveDiagnostics(core::ScoreHistogram{}).stepAveragePrecision));
    }

    void heatmapAgreementIgnoresPixelsOutsideTheSupport()
    {
        // The same smooth map twice, one of them 0 on a strip outside the support (as the fast
        // path leaves its right and bottom edges): inside the support they are identical, so
        // every figure must say so. Blurring the whole maps first drags the strip's 0s in.
        cv::Mat a(120, 200, CV_32FC1);
        for (int y = 0; y < a.rows; ++y)
            for (int x = 0; x < a.cols; ++x)
                a.at<float>(y, x) = float(0.6 + 0.01 * std::sin(x / 15.0) * std::cos(y / 11.0));
        cv::Mat b = a.clone();
        b(cv::Rect(190, 0, 10, 120)).setTo(0);
        cv::Mat support(a.size(), CV_8UC1, cv::Scalar(255));
        support(cv::Rect(190, 0, 10, 120)).setTo(0);
        const MapAgreement same = compareHeatmaps(a, b, support, 6);
        QCOMPARE(same.maxAbsDiff, 0.0);
        QVERIFY2(same.smoothedCorrelation > 0.999999,
                 qPrintable(QString::number(same.smoothedCorrelation)));
        QVERIFY(same.smoothedStdA > 0.001 &&
                std::abs(same.smoothedStdA - same.smoothedStdB) < 1e-9);
        QCOMPARE(same.supportFraction, 0.95);
        cv::Mat blurA, blurB;
        cv::GaussianBlur(a, blurA, {0, 0}, 6);
        cv::GaussianBlur(b, blurB, {0, 0}, 6);
        QVERIFY(compareHeatmaps(blurA, blurB, support, 1e-3).correlation < 0.5);
        // A map against its negation, and against a constant (no correlation defined).
        const MapAgreement opposite = compareHeatmaps(a, 1.2 - a, support, 6);
        QVERIFY(opposite.correlation < -0.999999 && opposite.smoothedCorrelation < -0.999999);
        const cv::Mat flat(a.size(), CV_32FC1, cv::Scalar(0.5));
        QVERIFY(std::isnan(compareHeatmaps(a, flat, support, 6).correlation));
        QVERIFY_THROWS_EXCEPTION(
            core::InvalidArgument,
            compareHeatmaps(a, b, cv::Mat(a.size(), CV_8UC1, cv::Scalar(0)), 6));
    }

    void evaluatorSmoothingSigma()
    {
        // A vertical step edge at full resolution, prepared with ACP's bradius 25: at the
        // 384x216 evaluation size the edge is blurred by a Gaussian of σ = 25 / 5 = 5 px.
        cv::Mat step(1080, 1920, CV_8UC1, cv::Scalar(0));
        step(cv::Rect(960, 0, 960, 1080)).setTo(255);
        const cv::Mat blurred = core::prepareRoiPrediction(step, kAcpBlurRadius);
        const cv::Mat sharp = core::prepareRoiPrediction(step, 0);
        // σ² of the edge's derivative (a Gaussian when the edge is blurred by one).
        const auto sigmaOf = [](const cv::Mat& m) {
            double sum = 0, mean = 0, var = 0;
            std::vector<double> d(std::size_t(m.cols - 1));
            for (int x = 0; x + 1 < m.cols; ++x) {
                d[std::size_t(x)] =
                    double(m.at<std::uint8_t>(108, x + 1)) - m.at<std::uint8_t>(108, x);
                sum += d[std::size_t(x)];
            }
            for (int x = 0; x + 1 < m.cols; ++x)
                mean += (x + 0.5) * d[std::size_t(x)] / sum;
            for (int x = 0; x + 1 < m.cols; ++x)
                var += (x + 0.5 - mean) * (x + 0.5 - mean) * d[std::size_t(x)] / sum;
            return std::sqrt(var);
        };
        const double extra =
            std::sqrt(std::max(0.0, std::pow(sigmaOf(blurred), 2) - std::pow(sigmaOf(sharp), 2)));
        QVERIFY2(std::abs(extra - 5.0) < 0.5, qPrintable(QString::number(extra)));
    }
};

QTEST_GUILESS_MAIN(TestAcpData)
#include "tst_acpdata.moc"
