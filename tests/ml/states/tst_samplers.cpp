// SPDX-License-Identifier: GPL-3.0-or-later
// Sampling of each method (reference.md §3.4-§3.8, §2.4), the datasets built on strips, and
// the threaded batch loader.
#include "core/base/error.h"
#include "core/base/files.h"
#include "ml/states/dataset.h"
#include "ml/states/loader.h"
#include "ml/states/samplers.h"

#include "stripfixtures.h"
#include "testsupport.h"

#include <map>
#include <set>

using namespace hp::ml;
namespace fs = std::filesystem;

class TestSamplers : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void tscPairs_data()
    {
        QTest::addColumn<int>("length");
        QTest::newRow("short strip: whole strip") << 20;
        QTest::newRow("exactly maxlen") << 100;
        QTest::newRow("long strip: a 100-frame segment") << 256;
        QTest::newRow("minimum mined length") << 5;
    }
    void tscPairs()
    {
        QFETCH(int, length);
        SampleRng rng(7);
        const int segment = std::min(length, 100);
        const int w = segment / 4;
        int maxGap = 0, equal = 0;
        std::set<int> seen;
        for (int i = 0; i < 20000; ++i) {
            const FramePair p = drawTscPair(length, rng);
            QVERIFY(p.first >= 0 && p.first < length && p.second >= 0 && p.second < length);
            const int gap = std::abs(p.first - p.second);
            QVERIFY2(gap < std::max(1, w), qPrintable(QString::number(gap)));
            maxGap = std::max(maxGap, gap);
            equal += gap == 0;
            seen.insert(p.first);
        }
        QCOMPARE(maxGap, std::max(0, w - 1));
        // Frames across the strip are drawn, but never the last of a long strip (start <
        // L - 100); its first and last few frames are rare, so only the range is checked.
        QVERIFY(*seen.rbegin() <= (length > 100 ? length - 2 : length - 1));
        QVERIFY(int(seen.size()) >= (length > 100 ? length * 9 / 10 : length));
        // Two independent offsets in a window of w: P(equal) = 1/w.
        QVERIFY(std::abs(double(equal) / 20000 - 1.0 / std::max(1, w)) < 0.02);
    }

    void segmentsOfLongStripsAreUniform()
    {
        SampleRng rng(8);
        std::map<int, int> starts;
        for (int i = 0; i < 30000; ++i)
            ++starts[drawSegment(110, 100, rng).start];
        QCOMPARE(int(starts.size()), 10); // torch.randint(0, 10): 0..9
        QCOMPARE(starts.begin()->first, 0);
        QCOMPARE(starts.rbegin()->first, 9);
        for (const auto& [start, n] : starts)
            QVERIFY(std::abs(n / 30000.0 - 0.1) < 0.012);
    }

    void ohcPairs()
    {
        const std::vector<int> valid{0, 3, 4, 10, 30, 31};
        const int length = 40; // window L // 4 = 10
        SampleRng rng(9);
        std::map<int, int> objects;
        for (int i = 0; i < 30000; ++i) {
            const FramePair p = drawOhcPair(valid, length, rng);
            QVERIFY(std::count(valid.begin(), valid.end(), p.first) == 1);
            QVERIFY(std::count(valid.begin(), valid.end(), p.second) == 1);
            QVERIFY(std::abs(p.first - p.second) <= length / 4);
            ++objects[p.first];
        }
        for (int v : valid) // oho is uniform over the valid entries
            QVERIFY(std::abs(objects[v] / 30000.0 - 1.0 / 6) < 0.012);
        QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument, drawOhcPair({}, 10, rng));
    }

    void tcnTriplets()
    {
        SampleRng rng(10);
        int lastWindow = 0;
        for (int i = 0; i < 20000; ++i) {
            const FrameTriplet t = drawTcnTriplet(20, rng); // w = 5
            const bool anchorLast = t.anchor >= 15;
            QVERIFY(anchorLast ? t.anchor >= 15 : t.anchor < 5);
            QVERIFY(anchorLast ? t.positive >= 15 : t.positive < 5);
            QVERIFY(anchorLast ? t.negative < 5 : t.negative >= 15);
            lastWindow += anchorLast;
        }
        QVERIFY(std::abs(lastWindow / 20000.0 - 0.5) < 0.015);
        for (int i = 0; i < 2000; ++i) { // long strips: inside a 32-frame segment
            const FrameTriplet t = drawTcnTriplet(200, rng);
            QVERIFY(std::abs(t.anchor - t.negative) >= 32 - 8 - 7);
            QVERIFY(std::abs(t.anchor - t.negative) <= 31);
        }
    }

    void simclrTcnPairs()
    {
        SampleRng rng(11);
        int equal = 0;
        for (int i = 0; i < 10000; ++i) {
            const FramePair p = drawSimClrTcnPair(12, rng);
            QVERIFY(p.first >= 0 && p.second >= p.first && p.second < 12);
            equal += p.first == p.second;
        }
        QVERIFY(equal > 0);
    }

    void weightedSamplingFollowsWeights()
    {
        SampleRng rng(12);
        const std::vector<double> weights{1, 0, 3, 6};
        const auto draws = weightedSample(weights, 50000, rng);
        std::vector<int> counts(4);
        for (auto d : draws)
            ++counts[std::size_t(d)];
        QCOMPARE(counts[1], 0);
        QVERIFY(std::abs(counts[0] / 50000.0 - 0.1) < 0.01);
        QVERIFY(std::abs(counts[3] / 50000.0 - 0.6) < 0.01);
        const auto order = shuffledOrder(100, rng);
        std::set<std::int64_t> unique(order.begin(), order.end());
        QCOMPARE(int(unique.size()), 100);
    }

    void datasetsApplyMethodFilters()
    {
        QTemporaryDir dir;
        auto strips = hp::test::makeStrips(dir.path().toStdString(), 4, 10, 32, 2);
        auto few = hp::test::makeStrips(dir.path().toStdString(), 1, 6, 32, 3, "P09");
        // few[0]: 6 crops, hands at 0 and 3: only 2 hand frames
        strips.push_back(few[0]);
        auto cache = std::make_shared<StripCache>();
        QCOMPARE(StatesDataset(StatesMethod::Tsc, strips, 32, cache).size(), int64_t(5));
        QCOMPARE(StatesDataset(StatesMethod::TscOhc, strips, 32, cache).size(), int64_t(4));
        QCOMPARE(StatesDataset(StatesMethod::SimClrTcn, strips, 32, cache).size(), int64_t(4));
        QCOMPARE(StatesDataset(StatesMethod::SimClr, strips, 32, cache).size(), int64_t(46));
        const StatesDataset tcn(StatesMethod::Tcn, strips, 32, cache);
        QCOMPARE(int64_t(tcn.epochOrder(0, 0).size()), int64_t(5)); // num_samples = #tracks
    }

    void loaderIsDeterministicAcrossWorkers_data()
    {
        QTest::addColumn<int>("method");
        QTest::newRow("tsc") << int(StatesMethod::Tsc);
        QTest::newRow("tsc+ohc") << int(StatesMethod::TscOhc);
        QTest::newRow("simclr") << int(StatesMethod::SimClr);
        QTest::newRow("tcn") << int(StatesMethod::Tcn);
        QTest::newRow("simclr+tcn") << int(StatesMethod::SimClrTcn);
    }
    void loaderIsDeterministicAcrossWorkers()
    {
        QFETCH(int, method);
        QTemporaryDir dir;
        const auto strips = hp::test::makeStrips(dir.path().toStdString(), 7, 12, 32, 2);
        auto cache = std::make_shared<StripCache>();
        const StatesDataset data(StatesMethod(method), strips, 24, cache);
        auto collect = [&](int workers) {
            BatchLoader loader(data, data.epochOrder(5, 2), 3, 0, 5, 2, workers, 2);
            std::vector<std::unique_ptr<Batch>> out;
            while (auto b = loader.next())
                out.push_back(std::move(b));
            return out;
        };
        const auto one = collect(1);
        const auto three = collect(3);
        QCOMPARE(one.size(), three.size());
        const BatchLayout layout = batchLayout(StatesMethod(method));
        const std::int64_t items = data.size();
        QCOMPARE(std::int64_t(one.size()), (items + 2) / 3);
        QCOMPARE(one.back()->items, int(items - 3 * (std::int64_t(one.size()) - 1)));
        for (std::size_t i = 0; i < one.size(); ++i) {
            QCOMPARE(one[i]->rows, one[i]->items * layout.rowsPerItem);
            QVERIFY(one[i]->images == three[i]->images);
            QVERIFY(one[i]->pose == three[i]->pose);
        }
        if (layout.poseWidth > 0) // the positional encoding starts with m(ohh) itself
            QVERIFY(std::any_of(one[0]->pose.begin(), one[0]->pose.end(),
                                [](float v) { return v != 0; }));
        // Two views of a sample differ (independent augmentations).
        QVERIFY(!std::equal(one[0]->group(0), one[0]->group(0) + one[0]->imageFloats(),
                            one[0]->group(1)));
    }

    void loaderReportsBrokenStrips()
    {
        QTemporaryDir dir;
        auto strips = hp::test::makeStrips(dir.path().toStdString(), 4, 8, 32, 0);
        fs::remove(strips[2].objectStrip);
        auto cache = std::make_shared<StripCache>();
        const StatesDataset data(StatesMethod::Tsc, strips, 32, cache);
        BatchLoader loader(data, {0, 1, 2, 3}, 2, 0, 0, 0, 2, 2);
        try {
            while (loader.next()) {
            }
            QFAIL("a missing strip went unnoticed");
        } catch (const hp::core::FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("no such file")),
                     e.what());
        }
    }

    void stripCacheChecksGeometryAndBounds()
    {
        QTemporaryDir dir;
        const auto strips = hp::test::makeStrips(dir.path().toStdString(), 3, 8, 32, 0);
        StripCache cache(2 * 32 * 32 * 8 * 3); // room for two strips
        for (const auto& s : strips)
            QCOMPARE(cache.strip(s.objectStrip, 8)->cols, 256);
        QVERIFY(cache.bytes() <= std::size_t(2 * 32 * 32 * 8 * 3));
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError, cache.strip(strips[0].objectStrip, 7));
    }

    void stripCacheCropsMatchFullDecode_data()
    {
        QTest::addColumn<QString>("extension");
        QTest::addColumn<int>("side");
        // 32 px crops start on 16 px MCU boundaries; 40 px ones do not.
        QTest::newRow("jpeg, MCU-aligned crops") << QStringLiteral(".jpg") << 32;
        QTest::newRow("jpeg, unaligned crops") << QStringLiteral(".jpg") << 40;
        QTest::newRow("png, decoded whole") << QStringLiteral(".png") << 32;
    }
    void stripCacheCropsMatchFullDecode()
    {
        QFETCH(QString, extension);
        QFETCH(int, side);
        QTemporaryDir dir;
        constexpr int kLength = 9;
        std::vector<cv::Mat> crops;
        for (int k = 0; k < kLength; ++k) {
            cv::Mat crop(side, side, CV_8UC3);
            cv::randu(crop, 0, 255); // colour noise: chroma upsampling needs its neighbours
            crops.push_back(crop);
        }
        const fs::path file = (dir.path() + QStringLiteral("/s") + extension).toStdString();
        writeStrip(file, crops);
        const cv::Mat whole = *StripCache(0).strip(file, kLength);
        StripCache cache;
        for (const std::vector<int>& ks :
             std::vector<std::vector<int>>{{0}, {8}, {4}, {2, 6}, {7, 1, 3}, {0, 8}, {5, 5}}) {
            const std::vector<cv::Mat> got = cache.crops(file, kLength, ks);
            QCOMPARE(got.size(), ks.size());
            for (std::size_t i = 0; i < ks.size(); ++i) {
                QCOMPARE(got[i].size(), cv::Size(side, side));
                QCOMPARE(cv::norm(got[i], stripCrop(whole, ks[i]), cv::NORM_INF), 0.0);
            }
        }
        // Cached per crop: asked again, the same pixels come back without a decode.
        const cv::Mat first = cache.crops(file, kLength, {3})[0];
        QCOMPARE(cache.crops(file, kLength, {3})[0].data, first.data);
        QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument, cache.crops(file, kLength, {9}));
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError, StripCache().crops(file, 8, {0}));
    }

    void stripCacheRejectsCorruptJpeg()
    {
        QTemporaryDir dir;
        const auto strips = hp::test::makeStrips(dir.path().toStdString(), 1, 8, 32, 0);
        const fs::path file = strips[0].objectStrip;
        const std::string bytes = hp::core::readFile(file, 1 << 20);
        hp::core::writeFileAtomic(file, std::string_view(bytes).substr(0, bytes.size() / 2));
        try {
            StripCache().crops(file, 8, {7});
            QFAIL("a truncated JPEG strip went unnoticed");
        } catch (const hp::core::FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("corrupt JPEG")),
                     e.what());
        }
    }
};

QTEST_GUILESS_MAIN(TestSamplers)
#include "tst_samplers.moc"
