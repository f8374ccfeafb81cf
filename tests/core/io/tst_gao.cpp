// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/gao.h"
#include "core/io/pickle.h"
#include "core/io/xz.h"

#include "iotestutil.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

using namespace hp::core;
using hp::test::bytesOf;
using V = PyValue;

namespace {

V mask(int seed, int rows = 48, int cols = 64)
{
    std::vector<std::uint8_t> pixels(std::size_t(rows * cols));
    for (std::size_t k = 0; k < pixels.size(); ++k)
        pixels[k] = (k + std::size_t(seed)) % 7 == 0 ? 255 : 0;
    return V::array(NdArray::from<std::uint8_t>({rows, cols}, pixels));
}

V ints(std::initializer_list<std::int64_t> values)
{
    V::Items items;
    for (const auto v : values)
        items.push_back(V::integer(v));
    return V::list(items);
}

/// A GAO dict as the benchmark stores it, with two objects of which one is evaluated.
V::DictItems gaoDict()
{
    return {
        {V::str("masks"), V::list({mask(0), mask(1)})},
        {V::str("tax"), V::list({ints({1, 12}), ints({})})},
        {V::str("object_ids"),
         V::array(NdArray::from<std::uint8_t>({2}, std::vector<std::uint8_t>{5, 0}))},
        {V::str("order"),
         V::array(NdArray::from<std::int64_t>({2}, std::vector<std::int64_t>{1, 0}))},
        {V::str("orig_name"), V::str("/data/0048/000151-color.png\n")},
        {V::str("orig_index"), V::integer(97677)},
        {V::str("ord_object_ids"), ints({5})},
        {V::str("ord_tax"), V::list({ints({1, 12})})},
        {V::str("ord_masks"), V::list({mask(2)})},
        {V::str("org_ord_masks"), V::list({mask(0)})},
    };
}

V::DictItems replaced(V::DictItems items, const char* key, V value)
{
    for (auto& item : items)
        if (item.key.asStr() == key)
            item.value = std::move(value);
    return items;
}

std::vector<int> jsonInts(const QJsonValue& v)
{
    std::vector<int> out;
    for (const QJsonValue& x : v.toArray())
        out.push_back(x.toInt());
    return out;
}

std::vector<std::vector<int>> jsonLists(const QJsonValue& v)
{
    std::vector<std::vector<int>> out;
    for (const QJsonValue& x : v.toArray())
        out.push_back(jsonInts(x));
    return out;
}

bool sameMask(const cv::Mat& a, const std::filesystem::path& png)
{
    const cv::Mat b = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
    return !b.empty() && b.type() == CV_8UC1 && a.size() == b.size() &&
           cv::countNonZero(a != b) == 0;
}

} // namespace

class TestGao : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void xzRoundTrips()
    {
        std::string data;
        for (int k = 0; k < 100000; ++k)
            data += char(k * 7 % 251);
        QCOMPARE(decompressXz(bytesOf(compressXz(data))), data);
        QCOMPARE(decompressXz(bytesOf(compressXz(""))), std::string());
        std::string hello;
        for (int k = 0; k < 10; ++k)
            hello += "hello, handprobe\n";
        QCOMPARE(decompressXz(bytesOf(hp::test::readFixture("hello.xz"))), hello);
    }

    void xzRefusesBadInput_data()
    {
        QTest::addColumn<QByteArray>("data");
        QTest::addColumn<QString>("reason");
        const std::string good = compressXz(std::string(100000, 'a'));
        auto row = [](const char* name, const std::string& d, const char* reason) {
            QTest::newRow(name) << QByteArray(d.data(), qsizetype(d.size())) << reason;
        };
        row("not xz", "hello world, not compressed", "not xz or lzma data");
        row("truncated", good.substr(0, good.size() / 2), "truncated");
        std::string corrupt = good;
        corrupt[corrupt.size() / 2] ^= 0x55;
        row("corrupt", corrupt, "corrupt");
        row("empty", "", "truncated");
    }
    void xzRefusesBadInput()
    {
        QFETCH(QByteArray, data);
        QFETCH(QString, reason);
        try {
            decompressXz(std::as_bytes(std::span(data.constData(), std::size_t(data.size()))));
            QFAIL("bad xz accepted");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
        }
    }

    void xzRefusesBombs()
    {
        const std::string bomb = compressXz(std::string(std::size_t(20) << 20, '\0'));
        QVERIFY(bomb.size() < 10000);
        try {
            decompressXz(bytesOf(bomb), std::uint64_t(1) << 20);
            QFAIL("bomb accepted");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("more than 1.0 MiB")),
                     e.what());
        }
        QCOMPARE(decompressXz(bytesOf(bomb), std::uint64_t(20) << 20).size(), std::size_t(20)
                                                                                  << 20);
    }

    void loadsSyntheticFrame()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "0048_00015_proc.xz");
        writeFileAtomic(file, compressXz(writePickle(V::dict(gaoDict()))));
        const GaoFrame f = loadGaoFrame(file);
        QCOMPARE(f.masks.size(), std::size_t(2));
        QCOMPARE(f.masks[0].type(), CV_8UC1);
        QCOMPARE(f.masks[0].size(), cv::Size(64, 48));
        QCOMPARE(f.masks[1].at<std::uint8_t>(0, 6), std::uint8_t(255));
        QCOMPARE(f.objectIds, (std::vector<int>{5, 0}));
        QCOMPARE(f.tax, (std::vector<std::vector<int>>{{1, 12}, {}}));
        QCOMPARE(f.order, (std::vector<std::int64_t>{1, 0}));
        QCOMPARE(f.ordObjectIds, std::vector<int>{5});
        QCOMPARE(f.origName, std::string("/data/0048/000151-color.png\n"));
        QCOMPARE(f.origIndex, std::int64_t(97677));
    }

    void refusesInconsistentFrames_data()
    {
        QTest::addColumn<int>("variant");
        QTest::addColumn<QString>("reason");
        QTest::newRow("3 masks, 2 object ids") << 0 << "3 masks but 2 object_ids";
        QTest::newRow("tax list missing") << 1 << "2 masks but 1 tax lists";
        QTest::newRow("order not a permutation") << 2 << "not a permutation";
        QTest::newRow("ord masks missing") << 3 << "1 ord_object_ids but 0 ord_masks";
        QTest::newRow("mask of another size") << 4 << "differs from the frame's 48x64";
        QTest::newRow("mask of float") << 5 << "expected a 2-D uint8 mask, got f4";
        QTest::newRow("missing key") << 6 << "missing key 'orig_index'";
        QTest::newRow("tax of str") << 7 << "expected int, got str";
        QTest::newRow("not a dict") << 8 << "expected a dict, got list";
    }
    void refusesInconsistentFrames()
    {
        QFETCH(int, variant);
        QFETCH(QString, reason);
        V::DictItems d = gaoDict();
        V value;
        switch (variant) {
        case 0:
            d = replaced(d, "masks", V::list({mask(0), mask(1), mask(2)}));
            break;
        case 1:
            d = replaced(d, "tax", V::list({ints({1})}));
            break;
        case 2:
            d = replaced(d, "order", ints({0, 0}));
            break;
        case 3:
            d = replaced(d, "ord_masks", V::list({}));
            break;
        case 4:
            d = replaced(d, "ord_masks", V::list({mask(0, 480, 640)}));
            break;
        case 5:
            d = replaced(d, "org_ord_masks",
                         V::list({V::array(NdArray::from<float>({1, 1}, std::vector<float>{1}))}));
            break;
        case 6:
            d.erase(d.begin() + 5);
            break;
        case 7:
            d = replaced(d, "ord_tax", V::list({V::list({V::str("G01")})}));
            break;
        }
        value = variant == 8 ? V::list({}) : V::dict(d);
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "bad_proc.xz");
        writeFileAtomic(file, compressXz(writePickle(value)));
        try {
            loadGaoFrame(file);
            QFAIL("inconsistent GAO frame accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
        }
    }

    /// All 240 benchmark frames load from the original _proc.xz and match the converted
    /// PNG/JSON copies exactly.
    void realFramesMatchConvertedCopies()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        const auto root = hp::test::sharedDataDir() / "gao";
        int frames = 0, objects = 0, evaluated = 0;
        for (const char* split : {"val", "test"}) {
            std::vector<std::filesystem::path> files;
            for (const auto& e : std::filesystem::directory_iterator(root / split))
                if (hp::core::endsWith(e.path().filename().string(), "_proc.xz"))
                    files.push_back(e.path());
            std::sort(files.begin(), files.end());
            for (const auto& file : files) {
                const std::string name = file.filename().string();
                const std::string stem = name.substr(0, name.size() - 8);
                const auto open = root / (std::string(split) + "-open");
                const GaoFrame f = loadGaoFrame(file);
                QFile jsonFile(QString::fromStdString((open / (stem + ".json")).string()));
                QVERIFY(jsonFile.open(QIODevice::ReadOnly));
                const QJsonObject j = QJsonDocument::fromJson(jsonFile.readAll()).object();
                QCOMPARE(f.objectIds, jsonInts(j["object_ids"]));
                QCOMPARE(f.tax, jsonLists(j["tax"]));
                std::vector<std::int64_t> order;
                for (const int v : jsonInts(j["order"]))
                    order.push_back(v);
                QCOMPARE(f.order, order);
                QCOMPARE(f.ordObjectIds, jsonInts(j["ord_object_ids"]));
                QCOMPARE(f.ordTax, jsonLists(j["ord_tax"]));
                QCOMPARE(QString::fromStdString(f.origName), j["orig_name"].toString());
                QCOMPARE(double(f.origIndex), j["orig_index"].toDouble());
                auto checkMasks = [&](const std::vector<cv::Mat>& masks, const char* key) {
                    const QJsonArray pngs = j[QLatin1String(key)].toArray();
                    if (int(masks.size()) != pngs.size())
                        return false;
                    for (std::size_t k = 0; k < masks.size(); ++k)
                        if (masks[k].size() != cv::Size(640, 480) ||
                            !sameMask(masks[k], open / pngs[int(k)].toString().toStdString()))
                            return false;
                    return true;
                };
                QVERIFY2(checkMasks(f.masks, "masks"), name.c_str());
                QVERIFY2(checkMasks(f.ordMasks, "ord_masks"), name.c_str());
                QVERIFY2(checkMasks(f.orgOrdMasks, "org_ord_masks"), name.c_str());
                ++frames;
                objects += int(f.masks.size());
                evaluated += int(f.ordObjectIds.size());
            }
        }
        QCOMPARE(frames, 240);
        QCOMPARE(evaluated, 130 + 360); // reference 7.1
        QVERIFY(objects > evaluated);
    }
};

QTEST_GUILESS_MAIN(TestGao)
#include "tst_gao.moc"
