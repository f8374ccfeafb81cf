// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/handmotion.h"

#include "pythonoracle.h"
#include "testsupport.h"

#include <cmath>
#include <numbers>

using namespace hp::core;

class TestHandMotion : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void motionRelativeToTheObject()
    {
        // Object centre (0.5, 0.5), 0.2 x 0.4; hand centre (0.4, 0.7), 0.1 x 0.1.
        const Box object{0.4, 0.3, 0.6, 0.7};
        const Box hand{0.35, 0.65, 0.45, 0.75};
        const HandMotion m = *handMotion(object, hand);
        QVERIFY(std::abs(m[0] - 0.5) < 1e-12);               // (0.5 - 0.4) / 0.2
        QVERIFY(std::abs(m[1] + 0.5) < 1e-12);               // (0.5 - 0.7) / 0.4
        QVERIFY(std::abs(m[2] - 0.5) < 1e-12);               // 0.1 / 0.2
        QVERIFY(std::abs(m[3] - 0.25) < 1e-12);              // 0.1 / 0.4
        QVERIFY(!handMotion(Box{0.5, 0.3, 0.5, 0.7}, hand)); // zero-width object
    }

    void candidatesWithinAQuarterOfTheStrip()
    {
        const std::vector<int> valid{0, 3, 7, 9, 15};
        // L = 20: reach 5.
        QCOMPARE(handCandidates(valid, 7, 20), (std::vector<int>{3, 7, 9}));
        QCOMPARE(handCandidates(valid, 0, 20), (std::vector<int>{0, 3}));
        // L = 3: reach 0, only the entry itself when it has a hand.
        QCOMPARE(handCandidates(valid, 3, 3), (std::vector<int>{3}));
        QVERIFY(handCandidates(valid, 4, 3).empty());
    }

    void poseUsesNeighboursAndRepeatsAtTheEnds()
    {
        std::vector<Box> objects(6, Box{0.4, 0.4, 0.6, 0.6});
        std::vector<std::optional<Box>> hands(6);
        hands[1] = Box{0.40, 0.40, 0.50, 0.50};
        hands[3] = Box{0.45, 0.45, 0.55, 0.55};
        hands[4] = Box{0.50, 0.50, 0.60, 0.60};
        const std::vector<int> valid{1, 3, 4};
        const auto middle = handPose(objects, hands, valid, 2, 3);
        QVERIFY(middle.has_value());
        QCOMPARE((*middle)[0], *handMotion(objects[2], *hands[3]));
        QCOMPARE((*middle)[1], *handMotion(objects[2], *hands[1]));
        QCOMPARE((*middle)[2], *handMotion(objects[2], *hands[4]));
        const auto first = handPose(objects, hands, valid, 0, 1);
        QCOMPARE((*first)[1], (*first)[0]); // h2 repeats ohh at the start
        const auto last = handPose(objects, hands, valid, 5, 4);
        QCOMPARE((*last)[2], (*last)[0]);
        QVERIFY(!handPose(objects, hands, valid, 2, 2)); // ohh without a hand
    }

    void encodingOrder()
    {
        const HandMotion c{0.5, -0.25, 1.0, 0.125};
        const auto pe = encodeHandMotion(c);
        static_assert(kHandMotionEncodingSize == 100);
        for (int j = 0; j < 4; ++j)
            QCOMPARE(pe[std::size_t(j)], float(c[std::size_t(j)]));
        // For frequency i and coordinate j: sin at 4 + 8i + 2j, cos right after.
        for (int i = 0; i < 12; ++i)
            for (int j = 0; j < 4; ++j) {
                const double x = std::ldexp(std::numbers::pi, i) * c[std::size_t(j)];
                QVERIFY(std::abs(pe[std::size_t(4 + 8 * i + 2 * j)] - std::sin(x)) < 2e-3);
                QVERIFY(std::abs(pe[std::size_t(5 + 8 * i + 2 * j)] - std::cos(x)) < 2e-3);
            }
    }

    // The reference's PosEncodingNeRF in torch (float32), on the same inputs.
    void encodingAgreesWithTorch()
    {
        HP_REQUIRE_PYTHON("torch numpy");
        const std::vector<HandMotion> inputs{
            {0.5, -0.25, 1.0, 0.125}, {0.0312, 1.7, -3.1, 0.9}, {-0.77, 0.0, 2.25, 0.333}};
        QByteArray input;
        for (const HandMotion& c : inputs)
            input += QStringLiteral("%1 %2 %3 %4\n")
                         .arg(c[0], 0, 'g', 17)
                         .arg(c[1], 0, 'g', 17)
                         .arg(c[2], 0, 'g', 17)
                         .arg(c[3], 0, 'g', 17)
                         .toUtf8();
        const QString script = QStringLiteral(
            "import sys, numpy as np, torch\n"
            "for line in sys.stdin:\n"
            "    coords = torch.tensor([[float(v) for v in line.split()]], dtype=torch.float32)\n"
            "    out = coords\n"
            "    for i in range(12):\n"
            "        for j in range(4):\n"
            "            c = coords[..., j]\n"
            "            s = torch.unsqueeze(torch.sin((2 ** i) * np.pi * c), -1)\n"
            "            k = torch.unsqueeze(torch.cos((2 ** i) * np.pi * c), -1)\n"
            "            out = torch.cat((out, s, k), axis=-1)\n"
            "    print(' '.join(repr(float(v)) for v in out[0]))\n");
        QByteArray out;
        QString error;
        QVERIFY2(hp::test::runPython({"-c", script}, input, out, error), qPrintable(error));
        const QList<QByteArray> lines = out.trimmed().split('\n');
        QCOMPARE(lines.size(), qsizetype(inputs.size()));
        for (std::size_t k = 0; k < inputs.size(); ++k) {
            const QList<QByteArray> values = lines[qsizetype(k)].split(' ');
            QCOMPARE(values.size(), qsizetype(kHandMotionEncodingSize));
            const auto pe = encodeHandMotion(inputs[k]);
            for (int v = 0; v < kHandMotionEncodingSize; ++v)
                QVERIFY2(std::abs(pe[std::size_t(v)] - values[v].toFloat()) < 1e-6f,
                         qPrintable(QStringLiteral("input %1 value %2: %3 vs torch %4")
                                        .arg(k)
                                        .arg(v)
                                        .arg(pe[std::size_t(v)])
                                        .arg(QString::fromUtf8(values[v]))));
        }
    }
};

QTEST_GUILESS_MAIN(TestHandMotion)
#include "tst_handmotion.moc"
