// SPDX-License-Identifier: GPL-3.0-or-later
// NT-Xent and the triplet loss (reference.md §3.2, §3.7): hand-computed cases, the literal
// construction of the reference's logits, finite gradients, and a loss that decreases when a
// network overfits a tiny set.
#include "ml/states/detail/heads.h"
#include "ml/states/detail/losses.h"

#include "testsupport.h"

#include <torch/torch.h>

#include <cmath>

using namespace hp::ml;
using namespace hp::ml::detail;

namespace {

/// The reference's NTXentLoss written out: R = cat(z_j, z_i), positives S[a, a±N], negatives
/// every other b != a, logits = [pos, negs...] / τ, CrossEntropy(target 0, sum) / 2N.
torch::Tensor literalNtXent(const torch::Tensor& zi, const torch::Tensor& zj, double tau)
{
    const int64_t n = zi.size(0);
    const torch::Tensor r = torch::cat({zj, zi}, 0).to(torch::kDouble);
    torch::Tensor total = torch::zeros({}, torch::kDouble);
    for (int64_t a = 0; a < 2 * n; ++a) {
        const int64_t partner = a < n ? a + n : a - n;
        std::vector<torch::Tensor> logits;
        auto cosine = [&](int64_t b) {
            return (r[a] * r[b]).sum() / torch::clamp_min(r[a].norm() * r[b].norm(), 1e-8);
        };
        logits.push_back(cosine(partner) / tau);
        for (int64_t b = 0; b < 2 * n; ++b)
            if (b != a && b != partner)
                logits.push_back(cosine(b) / tau);
        const torch::Tensor row = torch::stack(logits);
        total = total - torch::log_softmax(row, 0)[0];
    }
    return total / double(2 * n);
}

} // namespace

class TestLosses : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1); // tests run side by side on 2 cores
        torch::manual_seed(0);
    }

    void ntXentHandComputed_data()
    {
        QTest::addColumn<int>("example");
        QTest::addColumn<double>("expected");
        // One pair: 2N - 2 = 0 negatives, so each row's softmax is over its positive alone.
        QTest::newRow("single pair has no negatives") << 0 << 0.0;
        // z_i = z_j = (e1, e2): each row has cos 1 with its partner and 0 with both negatives,
        // so every row contributes -log(e^10 / (e^10 + 2)) = log(1 + 2 e^-10).
        QTest::newRow("orthogonal pairs") << 1 << std::log1p(2 * std::exp(-10.0));
        // z_i = (e1, e2), z_j = (e2, e1): each positive has cos 0 and one negative has cos 1:
        // -log(1 / (1 + e^10 + 1)) = log(2 + e^10).
        QTest::newRow("swapped pairs") << 2 << std::log(2 + std::exp(10.0));
    }
    void ntXentHandComputed()
    {
        QFETCH(int, example);
        QFETCH(double, expected);
        torch::Tensor zi, zj;
        const torch::Tensor e = torch::eye(2, torch::kDouble);
        if (example == 0) {
            zi = torch::tensor({{0.3, -1.2, 2.0}}, torch::kDouble);
            zj = torch::tensor({{-0.5, 0.1, 0.7}}, torch::kDouble);
        } else if (example == 1) {
            zi = e.clone();
            zj = e.clone();
        } else {
            zi = e.clone();
            zj = e.flip({0});
        }
        const double loss = ntXentLoss(zi, zj).item<double>();
        QVERIFY2(std::abs(loss - expected) < 1e-9, qPrintable(QString::number(loss, 'g', 12)));
    }

    void ntXentEqualsLiteralConstruction_data()
    {
        QTest::addColumn<int>("n");
        QTest::addColumn<int>("dim");
        QTest::addColumn<double>("tau");
        QTest::newRow("N=5, d=7") << 5 << 7 << 0.1;
        QTest::newRow("N=2, d=128") << 2 << 128 << 0.1;
        QTest::newRow("N=9, d=3, tau 0.5") << 9 << 3 << 0.5;
    }
    void ntXentEqualsLiteralConstruction()
    {
        QFETCH(int, n);
        QFETCH(int, dim);
        QFETCH(double, tau);
        const torch::Tensor zi = torch::randn({n, dim}, torch::kDouble);
        const torch::Tensor zj = torch::randn({n, dim}, torch::kDouble);
        const double fast = ntXentLoss(zi, zj, tau).item<double>();
        const double literal = literalNtXent(zi, zj, tau).item<double>();
        QVERIFY2(std::abs(fast - literal) < 1e-10,
                 qPrintable(QStringLiteral("%1 vs %2").arg(fast).arg(literal)));
        // Cosine similarity: scaling the inputs changes nothing; the views are symmetric.
        QVERIFY(std::abs(ntXentLoss(3 * zi, 0.5 * zj, tau).item<double>() - fast) < 1e-10);
        QVERIFY(std::abs(ntXentLoss(zj, zi, tau).item<double>() - fast) < 1e-10);
    }

    void ntXentGradientsFinite()
    {
        torch::Tensor zi = torch::randn({6, 16}, torch::requires_grad());
        torch::Tensor zj = torch::randn({6, 16}, torch::requires_grad());
        {
            torch::NoGradGuard g;
            zj[2].zero_(); // a zero vector: the 1e-8 floor keeps it finite
        }
        const torch::Tensor loss = ntXentLoss(zi, zj);
        loss.backward();
        QVERIFY(std::isfinite(loss.item<double>()));
        QVERIFY(torch::isfinite(zi.grad()).all().item<bool>());
        QVERIFY(torch::isfinite(zj.grad()).all().item<bool>());
        QVERIFY(zi.grad().abs().sum().item<double>() > 0);
    }

    void tripletHandComputed()
    {
        const torch::Tensor a = torch::tensor({{0.0, 0.0}, {1.0, 1.0}}, torch::kDouble);
        const torch::Tensor p = torch::tensor({{1.0, 0.0}, {1.0, 1.0}}, torch::kDouble);
        const torch::Tensor n = torch::tensor({{0.0, 2.0}, {1.0, 2.0}}, torch::kDouble);
        // Row 0: max(0, 2 + 1 - 4) = 0; row 1: max(0, 2 + 0 - 1) = 1; mean 0.5.
        QCOMPARE(tripletLoss(a, p, n).item<double>(), 0.5);
    }

    void lossDecreasesOnTinyOverfitSet()
    {
        // Two views of 8 fixed images (the second slightly noisy): the network must learn to
        // match them, so the NT-Xent loss has to fall well below its starting value.
        torch::manual_seed(3);
        ProjectionNet net(ResNetDepth::ResNet18, 1);
        torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(2e-3));
        const torch::Tensor images = torch::randn({8, 3, 32, 32});
        const torch::Tensor noisy = images + 0.1 * torch::randn({8, 3, 32, 32});
        double first = 0, last = 0;
        for (int step = 0; step < 12; ++step) {
            adam.zero_grad();
            const torch::Tensor loss =
                ntXentLoss(net->project(net->embed(images), 0), net->project(net->embed(noisy), 0));
            loss.backward();
            adam.step();
            (step == 0 ? first : last) = loss.item<double>();
        }
        QVERIFY2(last < 0.5 * first, qPrintable(QStringLiteral("%1 -> %2").arg(first).arg(last)));
    }

    void headShapes()
    {
        torch::manual_seed(0);
        HandPoseNet hand(ResNetDepth::ResNet18);
        hand->eval();
        const torch::Tensor out =
            hand->forward(torch::randn({3, 3, 32, 32}), torch::randn({3, 100}));
        QCOMPARE(out.sizes().vec(), (std::vector<int64_t>{3, 128}));
        FeatureExtractor fe(ResNetDepth::ResNet18);
        fe->eval();
        const torch::Tensor emb = fe->forward(torch::randn({2, 3, 64, 64}));
        QCOMPARE(emb.size(1), int64_t(512));
        QVERIFY(emb.min().item<float>() >= 0); // ends with ReLU
    }
};

QTEST_GUILESS_MAIN(TestLosses)
#include "tst_losses.moc"
