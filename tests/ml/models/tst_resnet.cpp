// SPDX-License-Identifier: GPL-3.0-or-later
// ResNet-18/50 against torchvision: a state dict saved from Python loads into our modules and
// gives the same outputs on the same input.
#include "core/base/error.h"
#include "ml/models/detail/resnet.h"
#include "ml/models/detail/statedict.h"
#include "ml/models/detail/torchfile.h"
#include "ml/models/resnet.h"

#include "testsupport.h"

#include <torch/torch.h>

using namespace hp::ml;
using namespace hp::ml::detail;
namespace fs = std::filesystem;

class TestResNet : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    QString m_skip;

    fs::path file(const char* name) const { return hp::test::path(m_dir, name); }

private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1); // tests run side by side on 2 cores
        if (!QFileInfo::exists(QStringLiteral("/usr/bin/python3"))) {
            m_skip = QStringLiteral("/usr/bin/python3 not installed");
            return;
        }
        QProcess python;
        python.start(
            QStringLiteral("/usr/bin/python3"),
            {QStringLiteral(HP_SOURCE_DIR "/tests/ml/models/resnetreference.py"), m_dir.path()});
        QVERIFY(python.waitForFinished(120000));
        if (python.exitCode() != 0) {
            const QString err = QString::fromUtf8(python.readAllStandardError());
            if (err.contains(QStringLiteral("No module named")))
                m_skip = QStringLiteral("python3-torch/torchvision missing: ") + err.trimmed();
            else
                QFAIL(qPrintable(err));
        }
    }

    void matchesTorchvision_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("depth");
        QTest::newRow("resnet18") << "resnet18" << int(ResNetDepth::ResNet18);
        QTest::newRow("resnet50") << "resnet50" << int(ResNetDepth::ResNet50);
    }
    void matchesTorchvision()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        QFETCH(int, depth);
        const std::string stem = name.toStdString();
        const TorchFile io = readTorchFile(file((stem + "_io.pth").c_str()));
        const torch::Tensor x = io.tensor(*io.root.find("x"), "x");

        ResNet classifier(ResNetOptions{ResNetDepth(depth), 1000});
        loadResNetWeights(*classifier, file((stem + ".pth").c_str()));
        classifier->eval();
        torch::NoGradGuard noGrad;
        const double logitDiff =
            (classifier->forward(x) - io.tensor(*io.root.find("logits"), "logits"))
                .abs()
                .max()
                .item<double>();
        QVERIFY2(logitDiff <= 1e-4, qPrintable(QString::number(logitDiff)));

        ResNet trunk(ResNetOptions{ResNetDepth(depth), 0});
        loadResNetWeights(*trunk, file((stem + ".pth").c_str()));
        trunk->eval();
        const torch::Tensor pooled = trunk->forward(x);
        QCOMPARE(pooled.size(1), int64_t(resnetFeatureDim(ResNetDepth(depth))));
        const double pooledDiff =
            (pooled - io.tensor(*io.root.find("pooled"), "pooled")).abs().max().item<double>();
        QVERIFY2(pooledDiff <= 1e-4, qPrintable(QString::number(pooledDiff)));
        // The BN buffers came from the file, not the defaults.
        QCOMPARE(moduleState(*trunk).back().second.item<int64_t>(), int64_t(7));
    }

    void inspectsWeights()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        const ResNetWeightsInfo r50 = inspectResNetWeights(file("resnet50.pth"));
        QCOMPARE(int(r50.depth), int(ResNetDepth::ResNet50));
        QVERIFY(r50.hasFc);
        QCOMPARE(r50.fcClasses, 1000);
        // torchvision resnet50: 161 parameters + 159 BN buffers.
        QCOMPARE(int(r50.tensors), 320);
        const ResNetWeightsInfo r18 = inspectResNetWeights(file("resnet18_legacy.pth"));
        QCOMPARE(int(r18.depth), int(ResNetDepth::ResNet18));
        QCOMPARE(int(r18.tensors), 122);
    }

    void loadsOtherSaveForms_data()
    {
        QTest::addColumn<QString>("name");
        QTest::newRow("legacy (pre-1.6) format") << "resnet18_legacy.pth";
        QTest::newRow("checkpoint with state_dict and module. prefix") << "resnet18_wrapped.pth";
    }
    void loadsOtherSaveForms()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        ResNet reference(ResNetOptions{ResNetDepth::ResNet18, 1000});
        loadResNetWeights(*reference, file("resnet18.pth"));
        ResNet other(ResNetOptions{ResNetDepth::ResNet18, 1000});
        loadResNetWeights(*other, file(name.toUtf8().constData()));
        const auto a = moduleState(*reference);
        const auto b = moduleState(*other);
        QCOMPARE(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i)
            QVERIFY2(torch::equal(a[i].second, b[i].second), a[i].first.c_str());
    }

    void refusesWrongFiles_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("depth");
        QTest::addColumn<QString>("message");
        QTest::newRow("resnet18 weights into resnet50")
            << "resnet18.pth" << int(ResNetDepth::ResNet50)
            << "resnet18.pth: layer1.0.conv1.weight has shape";
        QTest::newRow("resnet50 weights into resnet18")
            << "resnet50.pth" << int(ResNetDepth::ResNet18) << "has shape";
        QTest::newRow("TorchScript archive")
            << "resnet18_script.pt" << int(ResNetDepth::ResNet18) << "TorchScript";
        QTest::newRow("input file without weights")
            << "resnet18_io.pth" << int(ResNetDepth::ResNet18) << "missing conv1.weight";
    }
    void refusesWrongFiles()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(QString, name);
        QFETCH(int, depth);
        QFETCH(QString, message);
        ResNet model(ResNetOptions{ResNetDepth(depth), 0});
        try {
            loadResNetWeights(*model, file(name.toUtf8().constData()));
            QFAIL("loaded a wrong file");
        } catch (const hp::core::FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(message), e.what());
            QVERIFY(!QString::fromUtf8(e.what()).contains('\n'));
        }
    }

    void randomInitIsTorchvisions()
    {
        torch::manual_seed(1);
        ResNet model(ResNetOptions{ResNetDepth::ResNet50, 10});
        for (const auto& [name, tensor] : moduleState(*model)) {
            if (name == "conv1.weight") {
                // Kaiming normal, fan_out = 64 * 7 * 7: std = sqrt(2 / 3136).
                QVERIFY(std::abs(tensor.std().item<double>() - std::sqrt(2.0 / 3136)) < 0.002);
            } else if (name == "bn1.weight") {
                QVERIFY(torch::all(tensor == 1).item<bool>());
            } else if (name == "layer1.0.bn3.bias") {
                QVERIFY(torch::all(tensor == 0).item<bool>());
            }
        }
        const torch::Tensor map = model->featureMap(torch::zeros({1, 3, 128, 128}));
        QCOMPARE(map.sizes().vec(), (std::vector<int64_t>{1, 2048, 4, 4}));
    }
};

QTEST_GUILESS_MAIN(TestResNet)
#include "tst_resnet.moc"
