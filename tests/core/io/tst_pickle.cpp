// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "core/io/pickle.h"

#include "iotestutil.h"

#include <limits>

using namespace hp::core;
using hp::test::bytesOf;
using hp::test::readFixture;
using V = PyValue;

namespace {

V s(const char* text)
{
    return V::str(text);
}

V ints(std::initializer_list<std::int64_t> values)
{
    V::Items items;
    for (const std::int64_t v : values)
        items.push_back(V::integer(v));
    return V::tuple(std::move(items));
}

/// The value make_fixtures.py pickles as plain_p*.pkl.
V expectedPlain()
{
    std::string longBytes;
    for (int k = 0; k < 512; ++k)
        longBytes += char(k % 256);
    const V shared = V::list({V::integer(1), V::integer(2)});
    return V::dict({
        {s("none"), V()},
        {s("true"), V::boolean(true)},
        {s("false"), V::boolean(false)},
        {s("small"), V::integer(7)},
        {s("neg"), V::integer(-300)},
        {s("big"), V::integer(std::int64_t(1) << 40)},
        {s("min"), V::integer(std::numeric_limits<std::int64_t>::min())},
        {s("max"), V::integer(std::numeric_limits<std::int64_t>::max())},
        {s("long"), V::integer(-2147483649LL)},
        {s("float"), V::real(3.25)},
        {s("text"), s("h\xc3\xa9llo \xe2\x9c\x8b")},
        {s("bytes"), V::bytes(std::string("\x00\x01\xff"
                                          "abc",
                                          6))},
        {s("empty"), V::bytes("")},
        {s("long_bytes"), V::bytes(longBytes)},
        {s("tuples"),
         V::list({V::tuple({}), ints({1}), ints({1, 2}), ints({1, 2, 3}), ints({1, 2, 3, 4})})},
        {s("nested"), V::list({V::integer(1),
                               V::list({V::integer(2),
                                        V::list({V::integer(3), V::dict({{s("k"), s("v")}})})})})},
        {s("shared"), V::list({shared, shared})},
        {V::integer(7), s("int key")},
        {V::tuple({V::integer(1), s("a")}), s("tuple key")},
    });
}

/// A string literal with its embedded NUL bytes.
template <std::size_t N>
std::string lit(const char (&text)[N])
{
    return std::string(text, N - 1);
}

std::string pickle2(std::string body)
{
    return "\x80\x02" + body;
}

} // namespace

class TestPickle : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void readsPlainData_data()
    {
        QTest::addColumn<QString>("file");
        for (int p = 2; p <= 5; ++p)
            QTest::newRow(qPrintable(QStringLiteral("protocol %1").arg(p)))
                << QStringLiteral("plain_p%1.pkl").arg(p);
    }
    void readsPlainData()
    {
        QFETCH(QString, file);
        const std::string data = readFixture(qPrintable(file));
        const V value = readPickle(bytesOf(data));
        const V expected = expectedPlain();
        QCOMPARE(value.dictItems().size(), expected.dictItems().size());
        for (std::size_t k = 0; k < expected.dictItems().size(); ++k)
            QVERIFY2(value.dictItems()[k] == expected.dictItems()[k],
                     qPrintable(QStringLiteral("item %1 differs").arg(k)));
    }

    void readsNumpyArraysAndScalars_data()
    {
        QTest::addColumn<QString>("file");
        for (int p = 2; p <= 5; ++p)
            QTest::newRow(qPrintable(QStringLiteral("protocol %1").arg(p)))
                << QStringLiteral("numpy_p%1.pkl").arg(p);
    }
    void readsNumpyArraysAndScalars()
    {
        QFETCH(QString, file);
        const std::string data = readFixture(qPrintable(file));
        const V v = readPickle(bytesOf(data));

        const NdArray& u1 = v.at("u1").asArray();
        QCOMPARE(u1.shapeText(), std::string("(2, 3)"));
        QCOMPARE(std::vector<std::uint8_t>(u1.values<std::uint8_t>().begin(),
                                           u1.values<std::uint8_t>().end()),
                 (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5}));
        const auto i8 = v.at("i8").asArray().values<std::int64_t>();
        QCOMPARE(i8[1], std::int64_t(1) << 40);
        const auto f4 = v.at("f4").asArray().values<float>();
        QCOMPARE(f4[1], -1.25f);
        QCOMPARE(v.at("f8").asArray().values<double>()[0], 1e300);
        QCOMPARE(v.at("b1").asArray().dtype, DType::Bool);
        QCOMPARE(v.at("i4").asArray().values<std::int32_t>()[0], -5);
        // Fortran order is normalised to C order: element [i][j][k] = 12 i + 4 j + k.
        const NdArray& fortran = v.at("fortran").asArray();
        QCOMPARE(fortran.shapeText(), std::string("(2, 3, 4)"));
        const auto f = fortran.values<std::int64_t>();
        for (std::int64_t k = 0; k < 24; ++k)
            QCOMPARE(f[std::size_t(k)], k);
        QCOMPARE(v.at("bigendian").asArray().values<double>()[1], 2.5);
        QCOMPARE(v.at("zero_d").asArray().shapeText(), std::string("()"));
        QCOMPARE(v.at("zero_d").asArray().values<float>()[0], 3.5f);
        QCOMPARE(v.at("empty").asArray().elementCount(), std::int64_t(0));
        QCOMPARE(v.at("np_u8").asInt(), std::int64_t(200));
        QCOMPARE(v.at("np_i64").asInt(), std::int64_t(-9));
        QCOMPARE(v.at("np_f32").asNumber(), 0.25);
        QCOMPARE(v.at("np_f64").asNumber(), -2.5);
        QCOMPARE(v.at("np_bool").asBool(), true);
        QCOMPARE(v.at("np_str").asStr(), std::string("/data/0048/x\n"));
    }

    void refusesCallables_data()
    {
        QTest::addColumn<QByteArray>("data");
        QTest::addColumn<QString>("name");
        auto fixture = [](const char* file) {
            const std::string d = readFixture(file);
            return QByteArray(d.data(), qsizetype(d.size()));
        };
        auto bytes = [](const std::string& d) { return QByteArray(d.data(), qsizetype(d.size())); };
        QTest::newRow("os.system from Python, protocol 2")
            << fixture("exploit_os_system_p2.pkl") << "posix.system";
        QTest::newRow("os.system from Python, protocol 4")
            << fixture("exploit_os_system_p4.pkl") << "posix.system";
        QTest::newRow("GLOBAL os.system")
            << bytes(pickle2(lit("cos\nsystem\nX\x04\x00\x00\x00echo\x85R."))) << "os.system";
        QTest::newRow("STACK_GLOBAL builtins.eval") << bytes(lit("\x80\x04\x8c\x08"
                                                                 "builtins\x8c\x04"
                                                                 "eval\x93\x8c\x01"
                                                                 "1\x85R."))
                                                    << "builtins.eval";
        QTest::newRow("GLOBAL __builtin__.eval")
            << bytes(pickle2(lit("c__builtin__\neval\n."))) << "__builtin__.eval";
        QTest::newRow("subprocess.Popen")
            << bytes(pickle2(lit("csubprocess\nPopen\n)R."))) << "subprocess.Popen";
        QTest::newRow("subprocess.check_output")
            << bytes(pickle2(lit("csubprocess\ncheck_output\n)R."))) << "subprocess.check_output";
        QTest::newRow("builtins.getattr")
            << bytes(pickle2(lit("cbuiltins\ngetattr\n."))) << "builtins.getattr";
        QTest::newRow("INST os.system") << bytes("(ios\nsystem\n.") << "os.system";
        QTest::newRow("numpy module, other name")
            << bytes(pickle2(lit("cnumpy\nload\n."))) << "numpy.load";
        QTest::newRow("calling numpy.ndarray")
            << bytes(pickle2(lit("cnumpy\nndarray\n)R."))) << "ndarray";
        QTest::newRow("NEWOBJ") << bytes(pickle2(lit("cnumpy\ndtype\n)\x81."))) << "NEWOBJ";
    }
    void refusesCallables()
    {
        QFETCH(QByteArray, data);
        QFETCH(QString, name);
        const std::string pwned = "/tmp/handprobe-pwned";
        std::filesystem::remove(pwned);
        try {
            readPickle(std::as_bytes(std::span(data.constData(), std::size_t(data.size()))));
            QFAIL("a pickle with a callable was accepted");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(name), e.what());
        }
        QVERIFY(!std::filesystem::exists(pwned));
    }

    void rejectsMalformed_data()
    {
        QTest::addColumn<QByteArray>("data");
        QTest::addColumn<QString>("reason");
        auto row = [](const char* name, const std::string& d, const char* reason) {
            QTest::newRow(name) << QByteArray(d.data(), qsizetype(d.size())) << reason;
        };
        row("empty", "", "empty file");
        row("no STOP", "\x80\x04N", "no STOP");
        row("truncated length", "\x80\x04\x8e\x05\x00", "truncated");
        row("claims 4 EiB of bytes", lit("\x80\x04\x8e\x00\x00\x00\x00\x00\x00\x00\x40."),
            "truncated");
        row("memo get never put", "\x80\x04h\x05.", "memo entry 5");
        row("stack underflow", "\x80\x04t.", "MARK");
        row("append to int",
            "\x80\x04K\x01K\x02"
            "a.",
            "APPEND to a int");
        row("unknown opcode", "\x80\x04\xff.", "unknown pickle opcode 0xff");
        row("protocol 6", "\x80\x06N.", "protocol 6");
        row("int wider than 64 bits", "\x80\x04\x8a\x09\x01\x02\x03\x04\x05\x06\x07\x08\x09.",
            "wider than 64 bits");
        row("set", "\x80\x04\x8f.", "sets");
        row("list containing itself",
            lit("\x80\x04]\x94h\x00"
                "a."),
            "deeper than");
        row("unhashable key", "\x80\x04}]Ns.", "unhashable");
        std::string key = "\x80\x04}N";
        for (int k = 0; k < 70; ++k)
            key += "2\x86";
        row("exponential tuple key", key + "Ns.", "larger than 1 MiB");
        std::string deep = "\x80\x04";
        for (int k = 0; k < 5000; ++k)
            deep += ']';
        for (int k = 0; k < 4999; ++k)
            deep += 'a';
        row("5000 nested lists", deep + ".", "deeper than 100");
        // x = [x, x] 70 times: 2^70 values once expanded.
        std::string doubling = "\x80\x04N";
        for (int k = 0; k < 70; ++k)
            doubling += "2\x86";
        row("exponential sharing", doubling + ".", "more than");
        row("array data too short",
            pickle2(lit("cnumpy.core.multiarray\n_reconstruct\ncnumpy\nndarray\nK\x00\x85"
                        "C\x01"
                        "b"
                        "\x87R(K\x01K\x0a\x85"
                        "cnumpy\ndtype\nX\x02\x00\x00\x00"
                        "f8\x89\x88\x87R(K\x03X"
                        "\x01\x00\x00\x00<NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00tb\x89"
                        "C\x08"
                        "12345678tb.")),
            "needs 80");
        row("object array", pickle2(lit("cnumpy\ndtype\nX\x02\x00\x00\x00O8\x85R.")),
            "unsupported numpy dtype");
    }
    void rejectsMalformed()
    {
        QFETCH(QByteArray, data);
        QFETCH(QString, reason);
        try {
            readPickle(std::as_bytes(std::span(data.constData(), std::size_t(data.size()))));
            QFAIL("malformed pickle accepted");
        } catch (const Error& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
            QVERIFY2(QString::fromUtf8(e.what()).contains(QStringLiteral("(at byte ")), e.what());
        }
    }

    /// Every strict prefix of a real pickle is refused cleanly (no crash, no partial value).
    void everyTruncationIsAnError()
    {
        for (const char* file : {"plain_p2.pkl", "numpy_p4.pkl", "numpy_p5.pkl", "hoa_p2.pkl"}) {
            const std::string data = readFixture(file);
            for (std::size_t n = 0; n + 1 < data.size(); ++n) {
                bool threw = false;
                try {
                    readPickle(bytesOf(data).first(n));
                } catch (const Error&) {
                    threw = true;
                }
                QVERIFY2(threw,
                         qPrintable(QStringLiteral("%1 cut at %2 was accepted").arg(file).arg(n)));
            }
        }
    }

    /// Python's key equality: 1, 1.0 and True are one key; NaN and huge floats are keys of
    /// their own (and converting them must not overflow an integer).
    void floatDictKeys()
    {
        const V value = readPickle(bytesOf(writePickle(V::dict({
            {V::integer(1), s("int")},
            {V::real(std::numeric_limits<double>::quiet_NaN()), s("nan")},
            {V::real(1e300), s("huge")},
            {V::real(1.0), s("float one")},
            {V::boolean(true), s("true")},
        }))));
        QCOMPARE(value.dictItems().size(), std::size_t(3));
        QCOMPARE(value.dictItems()[0].key.asInt(), std::int64_t(1));
        QCOMPARE(value.dictItems()[0].value.asStr(), std::string("true"));
    }

    void limitsApply()
    {
        const std::string data = readFixture("plain_p4.pkl");
        PickleLimits tight;
        tight.maxBytes = 100;
        QVERIFY_THROWS_EXCEPTION(Error, readPickle(bytesOf(data), tight));
        tight = {};
        tight.maxDepth = 2;
        QVERIFY_THROWS_EXCEPTION(Error, readPickle(bytesOf(data), tight));
        tight = {};
        tight.maxObjects = 10;
        QVERIFY_THROWS_EXCEPTION(Error, readPickle(bytesOf(data), tight));
    }

    void writerRoundTrips()
    {
        V::DictItems items = expectedPlain().dictItems();
        items.push_back(
            {s("array"), V::array(NdArray::from<float>({2, 2}, std::vector<float>{1, 2, 3, 4}))});
        items.push_back(
            {s("bools"), V::array(NdArray{DType::Bool, {2}, {std::byte(1), std::byte(0)}})});
        const V value = V::dict(items);
        const std::string data = writePickle(value);
        QVERIFY(readPickle(bytesOf(data)) == value);
        V::Items many;
        for (int k = 0; k < 2500; ++k)
            many.push_back(V::integer(k * 1000003LL));
        const V list = V::list(many);
        QVERIFY(readPickle(bytesOf(writePickle(list))) == list);
    }

    void pythonReadsWhatWeWrite()
    {
        QTemporaryDir dir;
        const auto file = hp::test::path(dir, "out.pkl");
        const V value = V::dict({
            {s("list"),
             V::list({V::integer(-5), V::integer(1LL << 50), V::real(0.5), V(), V::boolean(true)})},
            {s("text"), s("caf\xc3\xa9")},
            {s("bytes"), V::bytes(std::string(300, 'x'))},
            {s("tuple"), ints({1, 2, 3, 4, 5})},
            {s("array"), V::array(NdArray::from<std::int64_t>(
                             {2, 3}, std::vector<std::int64_t>{0, 1, 2, 3, 4, -5}))},
        });
        writeFileAtomic(file, writePickle(value));
        HP_RUN_PYTHON(
            out, QStringLiteral("numpy"), QStringLiteral("-c"),
            QStringLiteral(
                "import pickle,sys; d=pickle.load(open(sys.argv[1],'rb')); "
                "a=d.pop('array'); print(sorted(d.items()), a.dtype, a.shape, a.tolist())"),
            QString::fromStdString(file.string()));
        QCOMPARE(
            out.trimmed(),
            QStringLiteral("[('bytes', b'%1'), ('list', [-5, 1125899906842624, 0.5, None, True]), "
                           "('text', 'café'), ('tuple', (1, 2, 3, 4, 5))] int64 (2, 3) "
                           "[[0, 1, 2], [3, 4, -5]]")
                .arg(QString(300, QLatin1Char('x'))));
    }
};

QTEST_GUILESS_MAIN(TestPickle)
#include "tst_pickle.moc"
