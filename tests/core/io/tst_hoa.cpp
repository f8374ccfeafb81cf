// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/io/hoa.h"
#include "core/io/pickle.h"

#include "iotestutil.h"

#include <cmath>
#include <limits>
#include <random>

using namespace hp::core;
using hp::test::bytesOf;

namespace {

double f32(double v)
{
    return double(float(v));
}

HandDetection hand(double l, double t, double r, double b, double score, HandState state, double dx,
                   double dy, HandSide side)
{
    return {{f32(l), f32(t), f32(r), f32(b)}, float(score), state, {f32(dx), f32(dy)}, side};
}

ObjectDetection object(double l, double t, double r, double b, double score)
{
    return {{f32(l), f32(t), f32(r), f32(b)}, float(score)};
}

/// The frames make_fixtures.py writes into hoa_p*.pkl.
std::vector<FrameDetections> expectedFrames()
{
    return {
        {"P01_01", 1, {}, {}},
        {"P01_01",
         2,
         {hand(0.1, 0.2, 0.3, 0.4, 0.9, HandState::PortableObject, 0.05, -0.02, HandSide::Right)},
         {object(0.2, 0.25, 0.5, 0.6, 0.7)}},
        {"P01_01",
         3,
         {hand(0.5, 0.5, 0.75, 1.0, 0.5, HandState::NoContact, 0, 0, HandSide::Left),
          hand(0.0, 0.1, 0.2, 0.3, 0.125, HandState::StationaryObject, -1, 1, HandSide::Right)},
         {object(0, 0, 1, 1, 0.01), object(0.3, 0.3, 0.4, 0.4, 0)}},
    };
}

FrameDetections randomFrame(std::mt19937& rng, int frameNumber)
{
    std::uniform_real_distribution<float> unit(0, 1);
    std::uniform_int_distribution<int> count(0, 3);
    FrameDetections f{"P02_109", frameNumber, {}, {}};
    for (int k = count(rng); k > 0; --k)
        f.hands.push_back(hand(unit(rng), unit(rng), unit(rng), unit(rng), unit(rng),
                               HandState(count(rng)), unit(rng) - 0.5, unit(rng) - 0.5,
                               HandSide(count(rng) % 2)));
    for (int k = count(rng); k > 0; --k)
        f.objects.push_back(object(unit(rng), unit(rng), unit(rng), unit(rng), unit(rng)));
    return f;
}

std::string hex(const std::string& bytes)
{
    return QByteArray(bytes.data(), qsizetype(bytes.size())).toHex().toStdString();
}

template <std::size_t N>
std::string lit(const char (&text)[N])
{
    return std::string(text, N - 1);
}

} // namespace

class TestHoa : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void readsPythonWrittenPickles_data()
    {
        QTest::addColumn<QString>("file");
        QTest::newRow("protocol 2 (bytes via _codecs.encode)") << "hoa_p2.pkl";
        QTest::newRow("protocol 4") << "hoa_p4.pkl";
    }
    void readsPythonWrittenPickles()
    {
        QFETCH(QString, file);
        const auto frames = readHoaPickle(hp::test::ioFixture(qPrintable(file)));
        const auto expected = expectedFrames();
        QCOMPARE(frames.size(), expected.size());
        for (std::size_t k = 0; k < frames.size(); ++k)
            QVERIFY2(frames[k] == expected[k], qPrintable(QStringLiteral("frame %1").arg(k)));
    }

    /// encodeDetections writes the same bytes as Python protobuf for the same message.
    void encoderMatchesPythonProtobuf()
    {
        const auto raw = readHoaPickleRaw(hp::test::ioFixture("hoa_p4.pkl"));
        QCOMPARE(raw.size(), std::size_t(3));
        for (const std::string& bytes : raw)
            QCOMPARE(hex(encodeDetections(decodeDetections(bytesOf(bytes)))), hex(bytes));
    }

    void roundTripsRandomFrames()
    {
        std::mt19937 rng(7);
        for (int k = 1; k <= 500; ++k) {
            const FrameDetections f = randomFrame(rng, k);
            const std::string bytes = encodeDetections(f);
            QVERIFY(decodeDetections(bytesOf(bytes)) == f);
        }
        FrameDetections negative{"", -3, {}, {}};
        QCOMPARE(decodeDetections(bytesOf(encodeDetections(negative))).frameNumber, -3);
    }

    void rejectsBadMessages_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("reason");
        auto row = [](const char* name, const std::string& b, const char* reason) {
            QTest::newRow(name) << QByteArray(b.data(), qsizetype(b.size())) << reason;
        };
        row("truncated varint", "\x10\x80", "truncated varint");
        row("varint of 11 bytes", "\x10\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\x01", "varint");
        row("varint overflowing 64 bits", "\x10\xff\xff\xff\xff\xff\xff\xff\xff\xff\x7f",
            "overflows 64 bits");
        row("frame_number as fixed32", lit("\x15\x00\x00\x00\x00"),
            "frame_number (2) has wire type 5, expected 0");
        row("hands as varint", "\x18\x01", "hands (3) has wire type 0, expected 2");
        row("video_id as fixed64", lit("\x09\x00\x00\x00\x00\x00\x00\x00\x00"),
            "video_id (1) has wire type 1");
        row("length past the end", lit("\x1a\x05\x00"), "runs past the end");
        row("unknown field as group", "\x4b", "groups");
        row("wire type 6", "\x1e", "invalid wire type 6");
        row("field number 0", lit("\x00\x01"), "field number 0");
        row("hand state 7", "\x1a\x02\x18\x07", "hand 0: hand.state 7 is not a known value");
        row("hand side 2", "\x1a\x02\x28\x02", "hand.side 2");
        row("truncated bbox float", "\x22\x04\x0a\x02\x0d\x01", "object 0: truncated fixed32");
        row("bbox.left as varint", "\x22\x04\x0a\x02\x08\x01", "bbox.left (1) has wire type 0");
    }
    void rejectsBadMessages()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, reason);
        try {
            decodeDetections(
                std::as_bytes(std::span(bytes.constData(), std::size_t(bytes.size()))));
            QFAIL("bad message accepted");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("at byte")), e.what());
        }
    }

    void skipsUnknownFields()
    {
        // Field 9 (varint), 10 (fixed64), 11 (bytes), 12 (fixed32), then frame_number 5.
        const std::string bytes = lit("\x48\x96\x01\x51\x01\x02\x03\x04\x05\x06\x07\x08"
                                      "\x5a\x02xy\x65\x01\x02\x03\x04\x10\x05");
        QCOMPARE(decodeDetections(bytesOf(bytes)).frameNumber, 5);
    }

    /// Corrupting any byte of a real message gives a value or a clean error, never a crash.
    void corruptedBytesNeverCrash()
    {
        const auto raw = readHoaPickleRaw(hp::test::ioFixture("hoa_p4.pkl"));
        int errors = 0;
        for (const std::string& original : raw)
            for (std::size_t k = 0; k < original.size(); ++k)
                for (const int value : {0x00, 0x7f, 0x80, 0xff}) {
                    std::string bytes = original;
                    bytes[k] = char(value);
                    try {
                        decodeDetections(bytesOf(bytes));
                    } catch (const Error&) {
                        ++errors;
                    }
                    try {
                        decodeDetections(bytesOf(bytes).first(k));
                    } catch (const Error&) {
                        ++errors;
                    }
                }
        QVERIFY(errors > 0);
    }

    void errorsNameFileAndFrame()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "P01_01.pkl");
        writeFileAtomic(
            file, writePickle(PyValue::list({PyValue::bytes(encodeDetections(expectedFrames()[0])),
                                             PyValue::bytes("\x10\x80")})));
        try {
            readHoaPickle(file);
            QFAIL("bad frame accepted");
        } catch (const FileError& e) {
            const QString message = QString::fromUtf8(e.what());
            QVERIFY2(message.startsWith(QString::fromStdString(file.string()) +
                                        ": frame 2 (index 1): "
                                        "truncated varint"),
                     e.what());
        }
        writeFileAtomic(file, writePickle(PyValue::dict({})));
        QVERIFY_THROWS_EXCEPTION(FileError, readHoaPickleRaw(file));
        writeFileAtomic(file, writePickle(PyValue::list({PyValue::integer(3)})));
        try {
            readHoaPickleRaw(file);
            QFAIL("list of int accepted");
        } catch (const FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("entry 0 is int")),
                     e.what());
        }
    }

    /// Python's pickle and protobuf read what writeHoaPickle writes, and serialize it back to
    /// the same bytes.
    void pythonReadsWrittenPickle()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "P02_109.pkl");
        std::mt19937 rng(11);
        std::vector<FrameDetections> frames;
        for (int k = 1; k <= 200; ++k)
            frames.push_back(randomFrame(rng, k));
        frames[3].hands.push_back(
            hand(-0.0, 0.5, 0.5, 0.5, 0.5, HandState::SelfContact, -0.0, 0, HandSide::Left));
        writeHoaPickle(file, frames);
        const QString script = QStringLiteral(
            "import pickle, sys; sys.path.insert(0, sys.argv[2]); from hoaproto import Detections\n"
            "raw = pickle.load(open(sys.argv[1], 'rb'))\n"
            "assert isinstance(raw, list) and all(type(r) is bytes for r in raw)\n"
            "for r in raw:\n"
            "    d = Detections(); d.ParseFromString(r)\n"
            "    print(d.SerializeToString().hex(), d.frame_number, len(d.hands), "
            "len(d.objects))\n");
        HP_RUN_PYTHON(out, QStringLiteral("google.protobuf"), QStringLiteral("-c"), script,
                      QString::fromStdString(file.string()),
                      QString::fromStdString(hp::test::ioFixture("").string()));
        const QStringList lines = out.trimmed().split(QLatin1Char('\n'));
        QCOMPARE(lines.size(), int(frames.size()));
        for (std::size_t k = 0; k < frames.size(); ++k) {
            const QString expected =
                QStringLiteral("%1 %2 %3 %4")
                    .arg(QString::fromStdString(hex(encodeDetections(frames[k]))))
                    .arg(frames[k].frameNumber)
                    .arg(frames[k].hands.size())
                    .arg(frames[k].objects.size());
            QCOMPARE(lines[int(k)], expected);
        }
    }

    void checkDetectionsCounts_data()
    {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const double inf = std::numeric_limits<double>::infinity();
        QTest::addColumn<double>("l");
        QTest::addColumn<double>("t");
        QTest::addColumn<double>("r");
        QTest::addColumn<double>("b");
        QTest::addColumn<QString>("problem");
        QTest::newRow("valid") << 0.1 << 0.2 << 0.3 << 0.4 << "";
        QTest::newRow("degenerate but valid") << 0.5 << 0.5 << 0.5 << 0.5 << "";
        QTest::newRow("NaN") << nan << 0.2 << 0.3 << 0.4 << "NaN/inf";
        QTest::newRow("infinite") << 0.1 << 0.2 << inf << 0.4 << "NaN/inf";
        QTest::newRow("negative") << -0.1 << 0.2 << 0.3 << 0.4 << "negative";
        QTest::newRow("inverted x") << 0.3 << 0.2 << 0.1 << 0.4 << "inverted";
        QTest::newRow("inverted y") << 0.1 << 0.4 << 0.3 << 0.2 << "inverted";
        QTest::newRow("above one") << 0.1 << 0.2 << 1.5 << 0.4 << "above-1";
    }
    void checkDetectionsCounts()
    {
        QFETCH(double, l);
        QFETCH(double, t);
        QFETCH(double, r);
        QFETCH(double, b);
        QFETCH(QString, problem);
        FrameDetections f = expectedFrames()[1];
        f.objects.push_back({{l, t, r, b}, 0.5f});
        DetectionCheck check;
        checkDetections(expectedFrames()[2], 0, check);
        checkDetections(f, 7, check);
        QCOMPARE(check.ok(), problem.isEmpty());
        QCOMPARE(check.total(), problem.isEmpty() ? 0 : 1);
        if (!problem.isEmpty()) {
            QCOMPARE(check.firstBadFrame, std::int64_t(7));
            QVERIFY2(QString::fromStdString(check.summary()).contains(problem),
                     check.summary().c_str());
            QVERIFY(QString::fromStdString(check.summary()).contains(QStringLiteral("object 1")));
        }
    }
};

QTEST_GUILESS_MAIN(TestHoa)
#include "tst_hoa.moc"
