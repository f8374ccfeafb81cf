// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/tracks/boxsmoothing.h"
#include "core/tracks/medianfilter.h"

#include "detectionsynth.h"
#include "pythonoracle.h"
#include "testsupport.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

using namespace hp::core;
using Values = std::vector<double>;
Q_DECLARE_METATYPE(Values)

namespace {

constexpr double N = std::numeric_limits<double>::quiet_NaN();

bool sameValues(const Values& a, const Values& b, double tolerance = 0)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isnan(a[i]) != std::isnan(b[i]))
            return false;
        if (!std::isnan(a[i]) && std::abs(a[i] - b[i]) > tolerance)
            return false;
    }
    return true;
}

QString show(const Values& v)
{
    QStringList parts;
    for (const double x : v)
        parts << QString::number(x, 'g', 17);
    return parts.join(' ');
}

} // namespace

class TestMedianFilter : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void reflectIndex_data()
    {
        QTest::addColumn<int>("index");
        QTest::addColumn<int>("length");
        QTest::addColumn<int>("expected");
        QTest::newRow("inside") << 2 << 5 << 2;
        QTest::newRow("-1 mirrors onto 0 (half-sample)") << -1 << 5 << 0;
        QTest::newRow("-5 of 5 is the last") << -5 << 5 << 4;
        QTest::newRow("-6 of 5 reflects twice onto the last") << -6 << 5 << 4;
        QTest::newRow("-10 of 5 is 0 again") << -10 << 5 << 0;
        QTest::newRow("n mirrors onto n-1") << 5 << 5 << 4;
        QTest::newRow("2n is 0 again") << 10 << 5 << 0;
        QTest::newRow("length 1") << -7 << 1 << 0;
        QTest::newRow("length 2 far left") << -5 << 2 << 0;
    }
    void reflectIndex()
    {
        QFETCH(int, index);
        QFETCH(int, length);
        QFETCH(int, expected);
        QCOMPARE(hp::core::reflectIndex(index, length), expected);
    }

    // Values computed by hand (window i-5 .. i+4, reflect), confirmed with scipy 1.10.
    void medianFilterByHand_data()
    {
        QTest::addColumn<Values>("x");
        QTest::addColumn<Values>("upper");
        QTest::addColumn<Values>("mean");
        Values ramp;
        for (int i = 1; i <= 12; ++i)
            ramp.push_back(i);
        QTest::newRow("ramp 1..12") << ramp << Values{3, 3, 3, 4, 5, 6, 7, 8, 9, 10, 10, 10}
                                    << Values{3, 3, 3, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5, 10, 10};
        QTest::newRow("two values: the upper median differs")
            << Values{1, 3} << Values{1, 3} << Values{1, 2};
        QTest::newRow("one value") << Values{0.25} << Values{0.25} << Values{0.25};
        QTest::newRow("empty") << Values{} << Values{} << Values{};
    }
    void medianFilterByHand()
    {
        QFETCH(Values, x);
        QFETCH(Values, upper);
        QFETCH(Values, mean);
        QVERIFY2(sameValues(medianFilter(x, 10, EvenMedian::Upper), upper),
                 qPrintable(show(medianFilter(x, 10, EvenMedian::Upper))));
        QVERIFY2(sameValues(medianFilter(x, 10, EvenMedian::Mean), mean),
                 qPrintable(show(medianFilter(x, 10, EvenMedian::Mean))));
    }

    void nanMedianByHand_data()
    {
        QTest::addColumn<Values>("x");
        QTest::addColumn<int>("size");
        QTest::addColumn<Values>("expected");
        // Window 4 covers i-2 .. i+1: a gap of 3+ NaNs stays NaN, shorter ones fill, and two
        // values average.
        QTest::newRow("gaps, window 4") << Values{1, N, N, N, N, N, N, 5, 6, N, 2} << 4
                                        << Values{1, 1, 1, N, N, N, 5, 5.5, 5.5, 5, 2};
        QTest::newRow("reflect border, window 10")
            << Values{1, N, 3, 4} << 10 << Values{3.5, 3, 3, 3};
        QTest::newRow("all NaN") << Values{N, N, N} << 4 << Values{N, N, N};
        QTest::newRow("odd window") << Values{5, 1, 9, N, 3} << 3 << Values{5, 5, 5, 6, 3};
    }
    void nanMedianByHand()
    {
        QFETCH(Values, x);
        QFETCH(int, size);
        QFETCH(Values, expected);
        const Values got = nanMedianFilter(x, size);
        QVERIFY2(sameValues(got, expected), qPrintable(show(got)));
    }

    void rejectsZeroSize()
    {
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, medianFilter(Values{1.0}, 0));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, nanMedianFilter(Values{1.0}, 0));
    }

    // Random lines of every length 1..40 (shorter and longer than the window) and windows
    // 1..12, against scipy.ndimage.median_filter / generic_filter(np.median|np.nanmedian).
    // medianFilterPair keeps two windows side by side without branches: it must give exactly
    // the values of two medianFilter calls, for ties, short lines, odd and even windows.
    void pairEqualsTwoFilters_data()
    {
        QTest::addColumn<int>("size");
        QTest::addColumn<int>("length");
        QTest::addColumn<bool>("ties");
        QTest::addColumn<bool>("withNan");
        for (const int size : {1, 2, 3, 9, 10, 11})
            for (const int length : {1, 4, 37}) {
                QTest::addRow("size %d, %d values, ties", size, length)
                    << size << length << true << false;
                QTest::addRow("size %d, %d values, distinct", size, length)
                    << size << length << false << false;
            }
        QTest::addRow("NaN: the scalar path") << 10 << 37 << false << true;
    }
    void pairEqualsTwoFilters()
    {
        QFETCH(int, size);
        QFETCH(int, length);
        QFETCH(bool, ties);
        QFETCH(bool, withNan);
        hp::bench::SynthRandom random(std::uint64_t(size * 1000 + length));
        const std::size_t count = std::size_t(length);
        Values a(count), b(count);
        for (int i = 0; i < length; ++i) {
            // Ties: a handful of levels, so windows hold equal values.
            a[std::size_t(i)] = ties ? 0.125 * random.below(4) : random.uniform();
            b[std::size_t(i)] = ties ? 0.25 * random.below(3) : random.uniform();
        }
        if (withNan)
            a[3] = b[20] = N;
        for (const EvenMedian even : {EvenMedian::Upper, EvenMedian::Mean}) {
            Values ma(a.size()), mb(b.size());
            medianFilterPair(a, b, size, even, ma, mb);
            QVERIFY(sameValues(ma, medianFilter(a, size, even)));
            QVERIFY(sameValues(mb, medianFilter(b, size, even)));
            // Every third position, ranked window by window: the same values.
            std::vector<int> at;
            Values pickedA, pickedB;
            for (int i = 0; i < length; i += 3) {
                at.push_back(i);
                pickedA.push_back(ma[std::size_t(i)]);
                pickedB.push_back(mb[std::size_t(i)]);
            }
            Values ra(at.size()), rb(at.size());
            medianFilterPairAt(a, b, size, even, at, ra, rb);
            QVERIFY(sameValues(ra, pickedA));
            QVERIFY(sameValues(rb, pickedB));
        }
    }
    void pairRejectsUnequalLengths()
    {
        const Values a{1, 2, 3}, b{1, 2};
        Values ma(3), mb(3);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 medianFilterPair(a, b, 3, EvenMedian::Upper, ma, mb));
        const Values c{1, 2, 3};
        const std::vector<int> outside{3};
        Values one(1), other(1);
        QVERIFY_THROWS_EXCEPTION(
            InvalidArgument, medianFilterPairAt(a, c, 3, EvenMedian::Upper, outside, one, other));
    }

    void agreesWithScipy()
    {
        HP_REQUIRE_PYTHON("scipy numpy");
        hp::bench::SynthRandom rng(3);
        std::vector<std::pair<Values, int>> cases;
        std::ostringstream input;
        input << std::setprecision(17);
        for (int t = 0; t < 240; ++t) {
            const int n = 1 + t % 40;
            const int size = 1 + rng.below(12);
            Values x(static_cast<std::size_t>(n));
            for (double& v : x) // few distinct values, so ties are common; some NaNs
                v = rng.uniform() < 0.2 ? N : double(rng.below(6)) / 4;
            cases.emplace_back(x, size);
            input << size;
            for (const double v : x)
                input << ' ' << (std::isnan(v) ? std::string("nan") : std::to_string(v));
            input << '\n';
        }
        const QString script = QStringLiteral(
            "import sys, warnings, numpy as np\n"
            "from scipy.ndimage import median_filter, generic_filter\n"
            "warnings.simplefilter('ignore')\n"
            "for line in sys.stdin:\n"
            "    v = line.split(); s = int(v[0]); x = np.array([float(t) for t in v[1:]])\n"
            "    z = np.nan_to_num(x, nan=0.5)\n"
            "    for y in (median_filter(z, s, mode='reflect'),\n"
            "              generic_filter(z, np.median, s, mode='reflect'),\n"
            "              generic_filter(x, np.nanmedian, s, mode='reflect')):\n"
            "        print(' '.join(repr(float(t)) for t in y))\n");
        QByteArray out;
        QString error;
        QVERIFY2(
            hp::test::runPython({"-c", script}, QByteArray::fromStdString(input.str()), out, error),
            qPrintable(error));
        const QList<QByteArray> lines = out.trimmed().split('\n');
        QCOMPARE(lines.size(), qsizetype(3 * cases.size()));
        auto parse = [](const QByteArray& line) {
            Values v;
            for (const QByteArray& t : line.split(' '))
                v.push_back(t == "nan" ? N : t.toDouble());
            return v;
        };
        for (std::size_t c = 0; c < cases.size(); ++c) {
            const auto& [x, size] = cases[c];
            Values z = x;
            for (double& v : z)
                v = std::isnan(v) ? 0.5 : v;
            const Values expected[3] = {parse(lines[qsizetype(3 * c)]),
                                        parse(lines[qsizetype(3 * c + 1)]),
                                        parse(lines[qsizetype(3 * c + 2)])};
            const Values got[3] = {medianFilter(z, size, EvenMedian::Upper),
                                   medianFilter(z, size, EvenMedian::Mean),
                                   nanMedianFilter(x, size)};
            for (int k = 0; k < 3; ++k)
                QVERIFY2(sameValues(got[k], expected[k]),
                         qPrintable(QStringLiteral("case %1 filter %2 (size %3): %4 vs scipy %5")
                                        .arg(c)
                                        .arg(k)
                                        .arg(size)
                                        .arg(show(got[k]), show(expected[k]))));
        }
    }

    // The miner smooths only the sampled entries: the same boxes, bit for bit, in both quirk
    // modes (upper median and mean of the even window).
    void smoothAndDilateAtPicksTheSameBoxes()
    {
        hp::bench::SynthRandom random(5);
        std::vector<Box> boxes;
        for (int i = 0; i < 47; ++i) {
            const double l = random.uniform(0, 0.5), t = random.uniform(0, 0.5);
            boxes.push_back({l, t, l + 0.01 * random.below(20), t + 0.01 * random.below(30)});
        }
        const std::vector<int> at{0, 5, 6, 23, 45, 46};
        for (const Quirks& quirks : {Quirks::reference(), Quirks::fixed()}) {
            const std::vector<Box> all = smoothAndDilate(boxes, quirks);
            const std::vector<Box> picked = smoothAndDilateAt(boxes, at, quirks);
            QCOMPARE(picked.size(), at.size());
            for (std::size_t k = 0; k < at.size(); ++k)
                QCOMPARE(picked[k], all[std::size_t(at[k])]);
        }
    }
    void smoothAndDilateConstantBox()
    {
        // w = 0.1, h = 0.2: w' = 0.1*1.2*228 = 27.36, h' = 0.2*1.2*128 = 30.72 = side, so the
        // half extents are 30.72/456 and 30.72/256 = 0.12 around the centre (0.5, 0.5).
        const std::vector<Box> boxes(5, Box{0.45, 0.4, 0.55, 0.6});
        for (const Box& b : smoothAndDilate(boxes, Quirks::reference())) {
            QVERIFY(std::abs(b.left - (0.5 - 30.72 / 456)) < 1e-12);
            QVERIFY(std::abs(b.right - (0.5 + 30.72 / 456)) < 1e-12);
            QVERIFY(std::abs(b.top - 0.38) < 1e-12);
            QVERIFY(std::abs(b.bottom - 0.62) < 1e-12);
            // Square in 456x256 pixels.
            QVERIFY(std::abs(b.width() * 456 - b.height() * 256) < 1e-9);
        }
    }

    void smoothAndDilateKeepsRawCentreAndClips()
    {
        // The centre comes from each raw box, the size from the median; a box at the border
        // is clipped to [0,1].
        const std::vector<Box> boxes{{0.0, 0.0, 0.1, 0.1}, {0.4, 0.4, 0.5, 0.5}};
        const std::vector<Box> out = smoothAndDilate(boxes, Quirks::reference());
        QCOMPARE(out[0].left, 0.0);
        QCOMPARE(out[0].top, 0.0);
        QVERIFY(std::abs(out[1].center().x - 0.45) < 1e-12);
        QVERIFY(std::abs(out[1].center().y - 0.45) < 1e-12);
    }

    void smoothAndDilateUpperMedianQuirk()
    {
        // Widths {0.1, 0.3} (heights tiny): the reference's element 0 takes the upper median
        // 0.1 (window holds six 0.1 and four 0.3), element 1 takes 0.3; the fixed median is
        // 0.1 and 0.2.
        const std::vector<Box> boxes{{0.4, 0.5, 0.5, 0.51}, {0.35, 0.5, 0.65, 0.51}};
        const std::vector<Box> ref = smoothAndDilate(boxes, Quirks::reference());
        const std::vector<Box> fixed = smoothAndDilate(boxes, Quirks::fixed());
        QVERIFY(std::abs(ref[1].width() * 228 - 0.3 * 1.2 * 228) < 1e-9);
        QVERIFY(std::abs(fixed[1].width() * 228 - 0.2 * 1.2 * 228) < 1e-9);
        QVERIFY(std::abs(ref[0].width() - fixed[0].width()) < 1e-12);
    }
};

QTEST_GUILESS_MAIN(TestMedianFilter)
#include "tst_medianfilter.moc"
