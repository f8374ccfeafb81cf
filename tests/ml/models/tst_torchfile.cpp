// SPDX-License-Identifier: GPL-3.0-or-later
// The torch.save reader: values written by Python decode exactly, and damaged or hostile files
// give one clear error line (never a crash).
#include "core/base/error.h"
#include "core/base/files.h"
#include "ml/models/detail/torchfile.h"

#include "testsupport.h"

#include <torch/csrc/jit/serialization/pickle.h>
#include <torch/torch.h>

#include <csignal>
#include <random>

#include <sys/resource.h>

using namespace hp::ml::detail;
using Kind = PickleValue::Kind;
namespace fs = std::filesystem;

class TestTorchFile : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    QString m_skip;

    fs::path file(const char* name) const { return hp::test::path(m_dir, name); }

    /// Decoding must either succeed or throw FileError; anything else fails the test.
    static bool decodesOrRefuses(std::string bytes, QString& error)
    {
        try {
            decodeTorchFile(std::move(bytes), "mutated.pth");
            return true;
        } catch (const hp::core::FileError& e) {
            error = QString::fromUtf8(e.what());
            return !error.contains('\n') && error.startsWith(QStringLiteral("mutated.pth: "));
        }
    }

private Q_SLOTS:
    void initTestCase()
    {
        QProcess python;
        python.start(
            QStringLiteral("/usr/bin/python3"),
            {QStringLiteral(HP_SOURCE_DIR "/tests/ml/models/torchfilereference.py"), m_dir.path()});
        if (!python.waitForStarted(10000)) {
            m_skip = QStringLiteral("/usr/bin/python3 not installed");
            return;
        }
        QVERIFY(python.waitForFinished(60000));
        if (python.exitCode() != 0)
            m_skip = QStringLiteral("python3-torch missing: ") +
                     QString::fromUtf8(python.readAllStandardError()).trimmed();
    }

    void decodesPythonValues_data()
    {
        QTest::addColumn<QString>("name");
        QTest::newRow("zip container") << "values.pth";
        QTest::newRow("legacy stream") << "values_legacy.pth";
    }
    void decodesPythonValues()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        const TorchFile f = readTorchFile(file(name.toUtf8().constData()));
        QVERIFY(f.root.isDict());
        QCOMPARE(f.root.find("int")->integer, int64_t(7));
        QCOMPARE(f.root.find("negative")->integer, int64_t(-300000));
        QCOMPARE(f.root.find("wide")->integer, int64_t(1) << 40);
        QCOMPARE(f.root.find("float")->real, 1.5);
        QCOMPARE(QString::fromStdString(f.root.find("text")->text), QStringLiteral("h\u00e9llo"));
        QCOMPARE(int(f.root.find("list")->items->size()), 3);
        QCOMPARE(int(f.root.find("tuple")->kind), int(Kind::Tuple));
        QCOMPARE(int(f.root.find("none")->kind), int(Kind::None));
        QCOMPARE(int(f.root.find("flag")->kind), int(Kind::Bool));
        QVERIFY(!f.root.find("absent"));

        const torch::Tensor half = f.tensor(*f.root.find("half"), "half");
        QCOMPARE(half.scalar_type(), torch::kHalf);
        QCOMPARE(half[1].item<float>(), -2.0f);
        const torch::Tensor lng = f.tensor(*f.root.find("long"), "long");
        QCOMPARE(lng.scalar_type(), torch::kLong);
        QCOMPARE(lng[0][1].item<int64_t>(), int64_t(-2));
        const torch::Tensor base = f.tensor(*f.root.find("base"), "base");
        const torch::Tensor view = f.tensor(*f.root.find("view"), "view");
        QVERIFY(torch::equal(view, base.t().slice(0, 1)));
        QVERIFY(view.is_contiguous());
        QCOMPARE(f.tensor(*f.root.find("empty"), "empty").size(1), int64_t(5));
        QCOMPARE(int(namedTensors(f, f.root, "values").size()), 5);
    }

    void refusesNonTorchFiles_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("message");
        QTest::newRow("empty") << QByteArray() << "not a PyTorch file";
        QTest::newRow("text") << QByteArray("hello world") << "not a PyTorch file";
        QTest::newRow("zip magic only") << QByteArray("PK\x03\x04") << "damaged zip";
        QTest::newRow("pickle of an int")
            << QByteArray::fromHex("80024b072e") << "not a PyTorch file";
    }
    void refusesNonTorchFiles()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, message);
        QString error;
        QVERIFY(!decodesOrRefuses(bytes.toStdString(), error) || !error.isEmpty());
        QVERIFY2(error.contains(message), qPrintable(error));
    }

    void survivesTruncation_data()
    {
        QTest::addColumn<QString>("name");
        QTest::newRow("zip container") << "values.pth";
        QTest::newRow("legacy stream") << "values_legacy.pth";
    }
    void survivesTruncation()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        const std::string bytes = hp::core::readFile(file(name.toUtf8().constData()));
        int refused = 0;
        for (std::size_t cut = 0; cut < bytes.size();
             cut += std::max<std::size_t>(1, bytes.size() / 300)) {
            QString error;
            QVERIFY2(decodesOrRefuses(bytes.substr(0, cut), error), qPrintable(error));
            refused += error.isEmpty() ? 0 : 1;
        }
        QVERIFY(refused > 250);
    }

    void survivesCorruption_data()
    {
        QTest::addColumn<QString>("name");
        QTest::newRow("zip container") << "values.pth";
        QTest::newRow("legacy stream") << "values_legacy.pth";
    }
    void survivesCorruption()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        const std::string bytes = hp::core::readFile(file(name.toUtf8().constData()));
        std::mt19937 rng(3);
        std::uniform_int_distribution<std::size_t> pos(0, bytes.size() - 1);
        std::uniform_int_distribution<int> value(0, 255);
        for (int trial = 0; trial < 2000; ++trial) {
            std::string mutated = bytes;
            for (int k = 0; k < 1 + trial % 3; ++k)
                mutated[pos(rng)] = char(value(rng));
            QString error;
            QVERIFY2(decodesOrRefuses(std::move(mutated), error), qPrintable(error));
        }
    }
    void writesWhatPickleSaveWrites()
    {
        c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
        root.insert("format", std::string("test"));
        root.insert("step", std::int64_t(7));
        root.insert("weights", tensorDict({{"a", torch::arange(12, torch::kFloat).view({3, 4})},
                                           {"b", torch::full({5}, 2.5, torch::kDouble)}}));
        const std::string blob = std::string("\x00archive\xff", 9) + " bytes";
        root.insert("blob", byteView(blob));
        const fs::path out = file("written.pt");
        writeTorchFile(out, c10::IValue(root));

        // The streaming writer produces LibTorch's own bytes, so torch.load reads it too.
        const std::vector<char> expected = torch::pickle_save(c10::IValue(root));
        QCOMPARE(hp::core::readFile(out), std::string(expected.begin(), expected.end()));

        const TorchFile back = readTorchFile(out);
        QCOMPARE(requiredField(back, "step", Kind::Int).integer, 7);
        QCOMPARE(back.blob(requiredField(back, "blob", Kind::Tensor), "blob"), blob);
        const NamedTensors weights =
            namedTensors(back, requiredField(back, "weights", Kind::Dict), "weights");
        QCOMPARE(weights.size(), std::size_t(2));
        QVERIFY(torch::equal(weights[0].second, torch::arange(12, torch::kFloat).view({3, 4})));
        QVERIFY(torch::equal(weights[1].second, torch::full({5}, 2.5, torch::kDouble)));
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError, requiredField(back, "missing", Kind::Int));
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError,
                                 back.blob(requiredField(back, "step", Kind::Int), "step"));
    }

    void tensorsAreReadWhenAskedFor()
    {
        c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
        root.insert("weights", tensorDict({{"a", torch::ones({1 << 16})}}));
        root.insert("view", torch::arange(10, torch::kFloat).slice(0, 2, 8, 2));
        const fs::path out = file("lazy.pt");
        writeTorchFile(out, c10::IValue(root));
        const TorchFile opened = readTorchFile(out);
        QVERIFY(torch::equal(opened.tensor(requiredField(opened, "view", Kind::Tensor), "view"),
                             torch::tensor({2.f, 4.f, 6.f})));
        // Cut in place after opening (another program): a clear error, not a crash.
        fs::resize_file(out, fs::file_size(out) / 2);
        const PickleValue& weights = requiredField(opened, "weights", Kind::Dict);
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError, namedTensors(opened, weights, "weights"));
    }

    void failedWriteNamesTheFileAndKeepsTheOldOne()
    {
        const fs::path out = file("kept.pt");
        hp::core::writeFileAtomic(out, "previous");
        c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
        root.insert("weights", tensorDict({{"a", torch::ones({4})}}));
        // A directory where the temp file would go: the write fails before the rename.
        QVERIFY_THROWS_EXCEPTION(hp::core::FileError,
                                 writeTorchFile(file("no-such-dir") / "x.pt", c10::IValue(root)));
        QCOMPARE(hp::core::readFile(out), std::string("previous"));

        // A full disk in the middle of the tensor data (a file-size limit stands in for it):
        // the error leaves the zip writer without unwinding through it and names the file.
        root.insert_or_assign("weights", tensorDict({{"a", torch::ones({1 << 20})}}));
        rlimit saved{};
        QCOMPARE(getrlimit(RLIMIT_FSIZE, &saved), 0);
        const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = saved;
        small.rlim_cur = 1 << 20;
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
        QString error;
        try {
            writeTorchFile(out, c10::IValue(root));
        } catch (const hp::core::FileError& e) {
            error = QString::fromUtf8(e.what());
        }
        setrlimit(RLIMIT_FSIZE, &saved);
        std::signal(SIGXFSZ, previousHandler);
        QVERIFY2(error.contains(QString::fromStdString(out.string())), qPrintable(error));
        QCOMPARE(hp::core::readFile(out), std::string("previous"));
    }
};

QTEST_GUILESS_MAIN(TestTorchFile)
#include "tst_torchfile.moc"
