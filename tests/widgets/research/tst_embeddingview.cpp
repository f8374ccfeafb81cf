// SPDX-License-Identifier: GPL-3.0-or-later
// The embedding map: loading embeddings with their label CSV, PCA and t-SNE maps computed as
// jobs off the GUI thread, colouring, lasso selection into the crop grid, hover.
#include "core/base/error.h"
#include "core/io/npy.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/plots/embeddingplot.h"
#include "widgets/views/embeddingview.h"

#include "testsupport.h"

#include <QComboBox>
#include <QListWidget>
#include <QSignalSpy>

#include <random>

using namespace hp;
using namespace hp::ui;

namespace {

/// Two well separated clusters of 60 points in 8-D; writes X.npy and X.csv (state, image).
QString writeSet(const QTemporaryDir& dir, int csvRows)
{
    std::mt19937 rng(3);
    std::normal_distribution<float> normal;
    std::vector<float> values;
    for (int r = 0; r < 120; ++r)
        for (int d = 0; d < 8; ++d)
            values.push_back(normal(rng) * 0.3f + (r < 60 ? -3.0f : 3.0f));
    const QString npy = dir.filePath(QStringLiteral("X.npy"));
    core::writeNpy(npy.toStdString(), core::NdArray::from<float>({120, 8}, values));
    QFile csv(dir.filePath(QStringLiteral("X.csv")));
    if (!csv.open(QIODevice::WriteOnly))
        return {};
    csv.write("state,image\n");
    for (int r = 0; r < csvRows; ++r)
        csv.write(r < 60 ? "open,crops/a.png\n" : "\"closed, shut\",crops/b.png\n");
    return npy;
}

} // namespace

class TestEmbeddingView : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void loadsEmbeddingsWithLabels()
    {
        QTemporaryDir dir;
        const EmbeddingSet set = loadEmbeddingSet(writeSet(dir, 120));
        QCOMPARE(set.rows, 120);
        QCOMPARE(set.dim, 8);
        QCOMPARE(set.columns, QStringList{QStringLiteral("state")});
        QCOMPARE(set.labels[0][70], QStringLiteral("closed, shut"));
        QCOMPARE(set.images[0], dir.filePath(QStringLiteral("crops/a.png")));
        QStringList names;
        const QVector<int> cats = set.categories(0, &names);
        QCOMPARE(names, (QStringList{QStringLiteral("closed, shut"), QStringLiteral("open")}));
        QCOMPARE(cats[0], 1);
        QCOMPARE(cats[119], 0);
    }

    /// A fresh file is coloured by its first grouping column, not by a per-row id.
    void defaultColourSkipsPerRowIds()
    {
        EmbeddingSet set;
        set.rows = 4;
        set.columns = {QStringLiteral("row"), QStringLiteral("video"), QStringLiteral("track")};
        set.labels = {{"0", "1", "2", "3"}, {"P01", "P01", "P02", "P02"}, {"a", "b", "c", "d"}};
        QCOMPARE(set.defaultColourColumn(), 1);
        set.labels[1] = {"v0", "v1", "v2", "v3"};
        QCOMPARE(set.defaultColourColumn(), -1);
    }

    void refusesMismatchedLabels()
    {
        QTemporaryDir dir;
        const QString npy = writeSet(dir, 100);
        try {
            loadEmbeddingSet(npy);
            QFAIL("no error");
        } catch (const core::FileError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).endsWith(
                         QStringLiteral("X.csv: 100 rows, the embeddings have 120")),
                     e.what());
        }
    }

    void mapsSelectsAndShowsCrops_data()
    {
        QTest::addColumn<int>("method");
        QTest::newRow("PCA") << 0;
        QTest::newRow("t-SNE") << 1;
    }
    void mapsSelectsAndShowsCrops()
    {
        QFETCH(int, method);
        QTemporaryDir dir;
        const QString npy = writeSet(dir, 120);
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        EmbeddingView view(session);
        view.resize(1000, 700);
        QSignalSpy ready(&view, &EmbeddingView::layoutReady);
        QVERIFY(view.openEmbeddings(npy));
        QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 20000); // the PCA map comes first
        if (method == 1) {
            view.methodBox()->setCurrentIndex(1);
            view.computeLayout();
            QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 2, 60000);
        }
        EmbeddingPlot* plot = view.plot();
        QCOMPARE(plot->pointCount(), 120);
        QCOMPARE(plot->graphCount(), 2); // one scatter per state
        // A lasso around the left half of the map takes exactly one cluster.
        const QVector<float>& xy = plot->coordinates();
        double meanX = 0;
        for (int i = 0; i < 120; ++i)
            meanX += xy[2 * i] / 120.0;
        QSignalSpy selected(plot, &EmbeddingPlot::selectionChanged);
        const QVector<int> left = plot->selectInPolygon(
            QPolygonF({{-1e9, -1e9}, {meanX, -1e9}, {meanX, 1e9}, {-1e9, 1e9}}));
        QCOMPARE(left.size(), 60);
        const bool firstCluster = left[0] < 60;
        for (int i : left)
            QCOMPARE(i < 60, firstCluster);
        QCOMPARE(view.grid()->count(), 60);
        QCOMPARE(selected.count(), 1);
        QCOMPARE(plot->graphCount(), 3); // two states and the selection ring
        // Colouring off: one scatter for all points, plus the selection ring.
        view.colourBox()->setCurrentIndex(0);
        QCOMPARE(plot->graphCount(), 1);
    }
};

QTEST_MAIN(TestEmbeddingView)
#include "tst_embeddingview.moc"
