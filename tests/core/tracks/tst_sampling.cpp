// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/sampling.h"

#include "testsupport.h"

using namespace hp::core;
using Ranges = std::vector<SampleRange>;
Q_DECLARE_METATYPE(Ranges)

class TestSampling : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void sampleRates_data()
    {
        QTest::addColumn<double>("fps");
        QTest::addColumn<int>("objectRate");
        QTest::addColumn<int>("handRate");
        QTest::newRow("59.94") << 59.94 << 6 << 5;
        QTest::newRow("exactly 50") << 50.0 << 5 << 5;
        QTest::newRow("49.99 is not 50") << 49.99 << 6 << 4;
        QTest::newRow("29.97") << 29.97 << 6 << 2;
        QTest::newRow("47.95") << 47.95 << 6 << 4;
        QTest::newRow("90") << 90.0 << 6 << 9;
        QTest::newRow("below 10 fps clamps the hand rate to 1") << 5.0 << 6 << 1;
    }
    void sampleRates()
    {
        QFETCH(double, fps);
        QFETCH(int, objectRate);
        QFETCH(int, handRate);
        QCOMPARE(objectSampleRate(fps), objectRate);
        QCOMPARE(handSampleRate(fps), handRate);
    }

    void samplePositionsEveryRate()
    {
        QCOMPARE(samplePositions(13, 6), (std::vector<int>{0, 6, 12}));
        QCOMPARE(samplePositions(12, 6), (std::vector<int>{0, 6}));
        QCOMPARE(samplePositions(1, 5), (std::vector<int>{0}));
        QVERIFY(samplePositions(0, 5).empty());
    }

    void splitSegments_data()
    {
        QTest::addColumn<int>("samples");
        QTest::addColumn<int>("rate");
        QTest::addColumn<Ranges>("expected");
        QTest::newRow("short track, one segment") << 6 << 6 << Ranges{{0, 6}};
        QTest::newRow("exactly 256") << 256 << 6 << Ranges{{0, 256}};
        QTest::newRow("tail of 5 kept at rate 6") << 261 << 6 << Ranges{{0, 256}, {256, 5}};
        QTest::newRow("tail of 4 dropped at rate 6") << 260 << 6 << Ranges{{0, 256}};
        QTest::newRow("tail of 5 dropped at rate 5 (needs 6)") << 261 << 5 << Ranges{{0, 256}};
        QTest::newRow("tail of 6 kept at rate 5") << 262 << 5 << Ranges{{0, 256}, {256, 6}};
        QTest::newRow("three segments") << 600 << 6 << Ranges{{0, 256}, {256, 256}, {512, 88}};
        QTest::newRow("none") << 0 << 6 << Ranges{};
        QTest::newRow("too short from the start") << 4 << 6 << Ranges{};
    }
    void splitSegments()
    {
        QFETCH(int, samples);
        QFETCH(int, rate);
        QFETCH(Ranges, expected);
        QCOMPARE(hp::core::splitSegments(samples, rate), expected);
    }
};

QTEST_GUILESS_MAIN(TestSampling)
#include "tst_sampling.moc"
