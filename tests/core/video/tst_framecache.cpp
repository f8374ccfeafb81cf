// SPDX-License-Identifier: GPL-3.0-or-later
// LruCache (byte-bounded eviction order) and the thread-safe FrameCache built on it.
#include "core/video/framecache.h"
#include "core/video/lrucache.h"

#include "testsupport.h"

#include <string>
#include <thread>

using namespace hp::core;

class TestFrameCache : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void evictsLeastRecentlyUsedByBytes()
    {
        LruCache<std::string> cache(100);
        cache.insert(1, "a", 40);
        cache.insert(2, "b", 40);
        QVERIFY(cache.find(1));   // 1 is now the most recent
        cache.insert(3, "c", 40); // over budget: 2 goes
        QVERIFY(cache.contains(1));
        QVERIFY(!cache.contains(2));
        QVERIFY(cache.contains(3));
        QCOMPARE(cache.bytes(), std::size_t(80));
        QCOMPARE(*cache.find(3), std::string("c"));
    }

    void replacingAKeyUpdatesItsCost()
    {
        LruCache<int> cache(100);
        cache.insert(7, 1, 90);
        cache.insert(7, 2, 10);
        QCOMPARE(cache.size(), std::size_t(1));
        QCOMPARE(cache.bytes(), std::size_t(10));
        QCOMPARE(*cache.find(7), 2);
    }

    void oversizedValuesAreNotKept_data()
    {
        QTest::addColumn<int>("capacity");
        QTest::addColumn<int>("cost");
        QTest::addColumn<bool>("kept");
        QTest::newRow("fits exactly") << 100 << 100 << true;
        QTest::newRow("one byte over") << 100 << 101 << false;
        QTest::newRow("disabled cache") << 0 << 1 << false;
    }
    void oversizedValuesAreNotKept()
    {
        QFETCH(int, capacity);
        QFETCH(int, cost);
        QFETCH(bool, kept);
        LruCache<int> cache{std::size_t(capacity)};
        cache.insert(1, 5, std::size_t(cost));
        QCOMPARE(cache.contains(1), kept);
    }

    void eraseAndClear()
    {
        LruCache<int> cache(100);
        cache.insert(1, 1, 10);
        cache.insert(2, 2, 10);
        cache.erase(1);
        cache.erase(42); // absent: no-op
        QCOMPARE(cache.size(), std::size_t(1));
        QCOMPARE(cache.bytes(), std::size_t(10));
        cache.clear();
        QCOMPARE(cache.size(), std::size_t(0));
        QCOMPARE(cache.bytes(), std::size_t(0));
        QVERIFY(!cache.find(2));
    }

    void frameCacheSharesPixelsAndCountsBytes()
    {
        FrameCache cache(3 * 100 * 50 * 3);
        cv::Mat frame(50, 100, CV_8UC3, cv::Scalar(1, 2, 3));
        cache.put(5, frame);
        QCOMPARE(cache.bytes(), std::size_t(100 * 50 * 3));
        cv::Mat out;
        QVERIFY(cache.get(5, out));
        QCOMPARE(out.data, frame.data);
        QVERIFY(!cache.get(6, out));
        for (int k = 10; k < 14; ++k)
            cache.put(k, cv::Mat(50, 100, CV_8UC3));
        QCOMPARE(cache.size(), std::size_t(3));
        QVERIFY(!cache.contains(5));
    }

    void frameCacheIsThreadSafe()
    {
        FrameCache cache(20 * 32 * 32 * 3);
        const auto hammer = [&cache](int seed) {
            cv::Mat out;
            for (int i = 0; i < 5000; ++i) {
                const int k = (i * 7 + seed) % 50;
                if (!cache.get(k, out))
                    cache.put(k, cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(k)));
                else if (out.at<cv::Vec3b>(0, 0)[0] != k)
                    throw std::logic_error("wrong frame");
            }
        };
        std::thread other(hammer, 3);
        hammer(0);
        other.join();
        QVERIFY(cache.size() <= 20);
        QVERIFY(cache.bytes() <= cache.capacity());
    }
};

QTEST_GUILESS_MAIN(TestFrameCache)
#include "tst_framecache.moc"
