// SPDX-License-Identifier: GPL-3.0-or-later
// The torch.save reader: values written by Python decode exactly, and damaged or hostile files
// give one clear error line (never a crash).
#include "core/base/error.h"
#include "core/base/files.h"
#include "ml/models/detail/torchfile.h"

#include "testsupport.h"

#include <torch/torch.h>

#include <random>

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
};

QTEST_GUILESS_MAIN(TestTorchFile)
#include "tst_torchfile.moc"
