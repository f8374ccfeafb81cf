// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/base/files.h"
#include "core/io/npy.h"

#include "iotestutil.h"

using namespace hp::core;
using hp::test::bytesOf;
using hp::test::readFixture;

namespace {

std::string header(const std::string& dict, char version = 1)
{
    std::string h = dict;
    h.append(63 - (10 + h.size()) % 64, ' ');
    h += '\n';
    std::string out = "\x93NUMPY";
    out += version;
    out += '\0';
    out += char(h.size() & 0xFF);
    out += char(h.size() >> 8);
    return out + h;
}

template <typename T>
std::vector<T> valuesOf(const NdArray& a)
{
    const auto v = a.values<T>();
    return {v.begin(), v.end()};
}

} // namespace

class TestNpy : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void readsNumpyFiles_data()
    {
        QTest::addColumn<QString>("file");
        QTest::newRow("format 1.0") << "f4_v1.npy";
        QTest::newRow("format 2.0") << "f4_v2.npy";
        QTest::newRow("format 3.0") << "f4_v3.npy";
    }
    void readsNumpyFiles()
    {
        QFETCH(QString, file);
        const NdArray a = readNpy(hp::test::ioFixture(qPrintable(file)));
        QCOMPARE(a.shapeText(), std::string("(3, 4)"));
        const auto v = valuesOf<float>(a);
        for (int k = 0; k < 12; ++k)
            QCOMPARE(v[std::size_t(k)], float(k) / 4);
    }

    void normalisesOrderAndEndianness()
    {
        QCOMPARE(valuesOf<std::uint8_t>(readNpy(hp::test::ioFixture("u1.npy"))),
                 (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
        const NdArray fortran = readNpy(hp::test::ioFixture("i8_fortran.npy"));
        QCOMPARE(fortran.shapeText(), std::string("(2, 3)"));
        QCOMPARE(valuesOf<std::int64_t>(fortran), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
        QCOMPARE(valuesOf<double>(readNpy(hp::test::ioFixture("f8_bigendian.npy"))),
                 (std::vector<double>{0.5, -2.0}));
    }

    void roundTripsEveryType()
    {
        const std::vector<std::byte> bytes = {std::byte(1), std::byte(0), std::byte(1),
                                              std::byte(1), std::byte(0), std::byte(0),
                                              std::byte(1), std::byte(0)};
        for (const DType t :
             {DType::Bool, DType::UInt8, DType::Int8, DType::UInt16, DType::Int16, DType::UInt32,
              DType::Int32, DType::UInt64, DType::Int64, DType::Float32, DType::Float64}) {
            NdArray a{t, {8 / std::int64_t(dtypeSize(t))}, bytes};
            const std::string encoded = encodeNpy(a);
            QCOMPARE(encoded.find('\n') % 64, std::size_t(63)); // data starts at 64
            QVERIFY(parseNpy(bytesOf(encoded)) == a);
        }
        const NdArray scalar = NdArray::from<double>({}, std::vector<double>{2.5});
        QVERIFY(parseNpy(bytesOf(encodeNpy(scalar))) == scalar);
        const NdArray empty = NdArray::from<float>({0, 5}, std::vector<float>{});
        QVERIFY(parseNpy(bytesOf(encodeNpy(empty))) == empty);
    }

    void numpyReadsWhatWeWrite()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "emb.npy");
        std::vector<float> values(2 * 3 * 4);
        for (std::size_t k = 0; k < values.size(); ++k)
            values[k] = float(k) - 0.5f;
        writeNpy(file, NdArray::from<float>({2, 3, 4}, values));
        HP_RUN_PYTHON(
            out, QStringLiteral("numpy"), QStringLiteral("-c"),
            QStringLiteral("import numpy as np, sys; a = np.load(sys.argv[1]); "
                           "print(a.dtype, a.shape, a.flags['C_CONTIGUOUS'], a[1, 2, 3])"),
            QString::fromStdString(file.string()));
        QCOMPARE(out.trimmed(), QStringLiteral("float32 (2, 3, 4) True 22.5"));
    }

    void streamsTheBytesWriteNpyWrites()
    {
        QTemporaryDir dir;
        std::vector<float> values(5 * 3);
        for (std::size_t k = 0; k < values.size(); ++k)
            values[k] = float(k) * 0.25f;
        const auto whole = hp::test::path(dir, "whole.npy");
        writeNpy(whole, NdArray::from<float>({5, 3}, values));
        const auto streamed = hp::test::path(dir, "streamed.npy");
        NpyStreamWriter writer(streamed, DType::Float32, {5, 3});
        const std::span<const float> all(values);
        writer.append(all.first(6));
        QVERIFY(!std::filesystem::exists(streamed)); // nothing visible before commit()
        writer.append(all.subspan(6));
        writer.commit();
        QCOMPARE(hp::core::readFile(streamed), hp::core::readFile(whole));
    }

    void streamRefusesDataThatDoesNotFillTheShape()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "short.npy");
        const std::vector<float> row(3, 1.0f);
        {
            NpyStreamWriter writer(file, DType::Float32, {2, 3});
            writer.append(std::span<const float>(row));
            QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument, writer.commit());
            QVERIFY_THROWS_EXCEPTION(
                hp::core::InvalidArgument,
                writer.append(std::span<const double>(std::vector<double>(3))));
            writer.append(std::span<const float>(row));
            QVERIFY_THROWS_EXCEPTION(hp::core::InvalidArgument,
                                     writer.append(std::span<const float>(row)));
        }
        QVERIFY(!std::filesystem::exists(file)); // abandoned: no file, no temporary left
        QCOMPARE(std::distance(std::filesystem::directory_iterator(dir.path().toStdString()),
                               std::filesystem::directory_iterator{}),
                 std::ptrdiff_t(0));
    }

    void refusesBadFiles_data()
    {
        QTest::addColumn<QByteArray>("data");
        QTest::addColumn<QString>("reason");
        auto row = [](const char* name, const std::string& d, const char* reason) {
            QTest::newRow(name) << QByteArray(d.data(), qsizetype(d.size())) << reason;
        };
        row("claims 10 GB",
            header("{'descr': '<f8', 'fortran_order': False, 'shape': (1250000000,), }") +
                "12345678",
            "more than the limit");
        row("claims an overflowing shape",
            header("{'descr': '<f8', 'fortran_order': False, 'shape': (999999999999999999, "
                   "999999999999), }"),
            "more than the limit");
        row("bad magic", "\x93NUMPZ\x01\x00\x00\x00", "bad magic");
        row("version 4", header("{}", 4), "version 4");
        row("structured",
            header("{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (1,), }"),
            "structured");
        row("object dtype", header("{'descr': '|O', 'fortran_order': False, 'shape': (1,), }"),
            "unsupported .npy dtype 'O'");
        row("unknown key", header("{'descr': '<f4', 'evil': __import__('os'), 'shape': (1,), }"),
            "unknown header key 'evil'");
        row("negative dimension",
            header("{'descr': '<f4', 'fortran_order': False, 'shape': (-1,), }"), "non-negative");
        row("missing shape", header("{'descr': '<f4', 'fortran_order': False, }"), "lacks");
        row("data too short",
            header("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }") + "1234",
            "claims 12 bytes of data, the file has 4");
        row("data too long",
            header("{'descr': '|u1', 'fortran_order': False, 'shape': (1,), }") + "12",
            "claims 1 bytes");
        std::string truncated = header("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }");
        row("truncated header", truncated.substr(0, 40), "truncated");
    }
    void refusesBadFiles()
    {
        QFETCH(QByteArray, data);
        QFETCH(QString, reason);
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "bad.npy");
        writeFileAtomic(file, std::string_view(data.constData(), std::size_t(data.size())));
        try {
            readNpy(file);
            QFAIL("bad .npy accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
            QVERIFY(QString::fromUtf8(e.what()).startsWith(QString::fromStdString(file.string())));
        }
        QVERIFY_THROWS_EXCEPTION(
            Error, parseNpy(std::as_bytes(std::span(data.constData(), std::size_t(data.size())))));
    }

    void everyTruncationIsAnError()
    {
        const std::string data = readFixture("i8_fortran.npy");
        for (std::size_t n = 0; n < data.size(); ++n)
            QVERIFY_THROWS_EXCEPTION(Error, parseNpy(bytesOf(data).first(n)));
    }
};

QTEST_GUILESS_MAIN(TestNpy)
#include "tst_npy.moc"
