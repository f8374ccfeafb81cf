// SPDX-License-Identifier: GPL-3.0-or-later
// The nearest-neighbour panel against the engine's query (object -> object, hand -> object,
// the one-per-video rule) and the evaluation dashboard against the stored runs (tables,
// run-vs-run deltas, source tooltips, curves files).
#include "core/neighbours/cosineindex.h"
#include "db/evalrunrepository.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/eval/evalruns.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/plots/evalplot.h"
#include "widgets/views/evalview.h"
#include "widgets/views/neighboursview.h"

#include "testsupport.h"

#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>

#include <random>

using namespace hp;
using namespace hp::ui;

namespace {

/// `rows` random 8-d embeddings of crops "T<r/4>/<r%4>" in 5 videos, as `embed` indexes them.
EmbeddingSet syntheticSet(int rows, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<float> normal;
    EmbeddingSet set;
    set.rows = rows;
    set.dim = 8;
    for (int i = 0; i < rows * set.dim; ++i)
        set.features.push_back(normal(rng));
    set.columns = {QStringLiteral("id"), QStringLiteral("track"), QStringLiteral("video"),
                   QStringLiteral("sample")};
    set.labels.resize(4);
    for (int r = 0; r < rows; ++r) {
        const QString track = QStringLiteral("T%1").arg(r / 4);
        set.labels[0] << QStringLiteral("%1/%2").arg(track).arg(r % 4);
        set.labels[1] << track;
        set.labels[2] << QStringLiteral("V%1").arg(r % 5);
        set.labels[3] << QString::number(r % 4);
    }
    return set;
}

/// The rows the grid lists, read back from the widgets.
std::vector<std::int64_t> listedRows(const NeighboursView& view)
{
    std::vector<std::int64_t> rows;
    for (int i = 0; i < view.grid()->count(); ++i)
        rows.push_back(view.grid()->item(i)->data(Qt::UserRole).toLongLong());
    return rows;
}

std::vector<std::int64_t> hitRows(const std::vector<core::NeighbourHit>& hits)
{
    std::vector<std::int64_t> rows;
    for (const core::NeighbourHit& h : hits)
        rows.push_back(h.row);
    return rows;
}

QString cellText(QTableWidget* table, int row, const QString& header)
{
    for (int c = 0; c < table->columnCount(); ++c)
        if (table->horizontalHeaderItem(c)->text() == header)
            return table->item(row, c) ? table->item(row, c)->text() : QString();
    return QStringLiteral("<no column %1>").arg(header);
}

} // namespace

class TestNeighboursEval : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void panelEqualsEngineQuery_data()
    {
        QTest::addColumn<int>("queryRow");
        QTest::addColumn<int>("k");
        QTest::addColumn<bool>("onePerVideo");
        QTest::addColumn<bool>("handToObject");
        QTest::newRow("object->object, k 5") << 3 << 5 << false << false;
        QTest::newRow("object->object, one per video") << 17 << 10 << true << false;
        QTest::newRow("k larger than the set") << 0 << 200 << false << false;
        QTest::newRow("hand->object") << 9 << 6 << false << true;
        QTest::newRow("hand->object, one per video") << 22 << 6 << true << true;
    }

    void panelEqualsEngineQuery()
    {
        QFETCH(int, queryRow);
        QFETCH(int, k);
        QFETCH(bool, onePerVideo);
        QFETCH(bool, handToObject);
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        NeighboursView view(session);
        const EmbeddingSet objects = syntheticSet(60, 1);
        const EmbeddingSet hands = syntheticSet(60, 2);
        view.setK(k);
        view.setOnePerVideo(onePerVideo);
        view.setEmbeddings(std::make_shared<NeighbourSet>(objects),
                           handToObject ? std::make_shared<NeighbourSet>(hands) : nullptr);
        QVERIFY(view.showNeighboursOfRow(queryRow));

        // The engine's query, built here from the raw rows.
        const core::CosineIndex index(objects.features, objects.rows, objects.dim);
        std::vector<std::int32_t> groups;
        for (int r = 0; r < objects.rows; ++r)
            groups.push_back(r % 5);
        core::NeighbourQuery q;
        q.k = k;
        q.excludeRow = queryRow; // the same crop: itself, or its object crop for a hand query
        if (onePerVideo) {
            q.groups = groups;
            q.onePerGroup = true;
            q.excludeGroup = queryRow % 5;
        }
        const EmbeddingSet& querySet = handToObject ? hands : objects;
        const auto expected = index.search(
            std::span<const float>(querySet.features).subspan(std::size_t(queryRow) * 8, 8), q);
        QVERIFY(!expected.empty());
        QCOMPARE(view.hits(), expected);
        QCOMPARE(listedRows(view), hitRows(expected));
        // Each tile shows the score and the crop.
        const core::NeighbourHit& best = expected.front();
        QVERIFY(view.grid()->item(0)->text().startsWith(QString::number(best.score, 'f', 3)));
        QVERIFY(view.grid()->item(0)->text().contains(objects.labels[0][best.row]));
        if (onePerVideo) {
            QSet<int> videos;
            for (const auto& h : expected) {
                QVERIFY(!videos.contains(int(h.row % 5)) && h.row % 5 != queryRow % 5);
                videos.insert(int(h.row % 5));
            }
        }
    }

    void queryByCropKey()
    {
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        NeighboursView view(session);
        view.setEmbeddings(std::make_shared<NeighbourSet>(syntheticSet(40, 3)));
        QVERIFY(view.showNeighbours({QStringLiteral("T2"), 1}));
        QVERIFY(!view.hits().empty());
        QVERIFY(std::none_of(view.hits().begin(), view.hits().end(),
                             [](const core::NeighbourHit& h) { return h.row == 9; }));
        QVERIFY(!view.showNeighbours({QStringLiteral("T99"), 0}));
        QVERIFY(view.status()->text().contains(QStringLiteral("T99/0")));
    }

    void dashboardShowsStoredRuns()
    {
        QTemporaryDir dir;
        const std::string file = test::path(dir, "p.handprobe");
        const QString curves = dir.filePath(QStringLiteral("roi-curves.json"));
        {
            QFile f(curves);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"curves":[{"category":"1234","name":"Overall","dilation":0,)"
                    R"("recall":[0,0.5,1],"precision":[1,0.8,0.4]}]})");
        }
        {
            db::Project p = db::Project::create(file);
            db::EvalRunRepository runs(p.connection());
            runs.add({"states", "test", R"({"labels":"/data/labels.csv"})",
                      R"({"ap":{"open":0.5,"close":0.25},"mAP":0.375,"probe":{"model":"tsc"}})"});
            runs.add({"states", "test", R"({"labels":"/data/labels.csv"})",
                      R"({"ap":{"open":0.75,"close":0.125,"peeled":0.5},"mAP":0.4583,)"
                      R"("probe":{"model":"tsc+ohc"}})"});
            runs.add(
                {"roi", "test",
                 QStringLiteral(R"({"pred":"/h/roi","curves":"%1"})").arg(curves).toStdString(),
                 R"({"ap":{"1234":{"0":0.048,"20":0.052},"1":{"0":null,"20":null}}})"});
        }
        JobRunner runner;
        LogModel log;
        ProjectSession session(&runner, &log);
        EvalView view(session);
        session.setProject(std::make_unique<db::Project>(db::Project::open(file)));

        QTableWidget* states = view.table(QStringLiteral("states"));
        QCOMPARE(states->rowCount(), 2);
        QCOMPARE(cellText(states, 0, QStringLiteral("Method")), QStringLiteral("tsc"));
        QCOMPARE(cellText(states, 0, QStringLiteral("mAP")), QStringLiteral("37.5"));
        QCOMPARE(cellText(states, 0, QStringLiteral("open")), QStringLiteral("50.0"));
        QCOMPARE(cellText(states, 0, QStringLiteral("peeled")), QStringLiteral("–"));
        QCOMPARE(cellText(states, 1, QStringLiteral("peeled")), QStringLiteral("50.0"));
        QVERIFY(states->item(0, 3)->toolTip().contains(QStringLiteral("labels: /data/labels.csv")));
        QTableWidget* roi = view.table(QStringLiteral("roi"));
        QCOMPARE(roi->rowCount(), 1);
        QCOMPARE(cellText(roi, 0, QStringLiteral("Overall 0%")), QStringLiteral("4.8"));
        QCOMPARE(cellText(roi, 0, QStringLiteral("Overall 1%")), QStringLiteral("5.2"));
        QCOMPARE(cellText(roi, 0, QStringLiteral("COCO Objects 0%")), QStringLiteral("–"));
        QCOMPARE(cellText(roi, 0, QStringLiteral("mAP")), QStringLiteral("<no column mAP>"));
        QCOMPARE(view.table(QStringLiteral("gao"))->rowCount(), 0);

        // Run-vs-run: B - A per category, mAP first.
        const QVector<EvalRunView> runs = view.runs(QStringLiteral("states"));
        QVERIFY(view.compare(runs[0].id, runs[1].id));
        QTableWidget* deltas = view.deltaTable();
        QCOMPARE(deltas->rowCount(), 4); // mAP, close, open, peeled
        QCOMPARE(deltas->item(0, 0)->text(), QStringLiteral("mAP"));
        QCOMPARE(deltas->item(0, 3)->text(), QStringLiteral("+8.3"));
        QCOMPARE(deltas->item(1, 0)->text(), QStringLiteral("close"));
        QCOMPARE(deltas->item(1, 3)->text(), QStringLiteral("-12.5"));
        QCOMPARE(deltas->item(2, 3)->text(), QStringLiteral("+25.0"));
        QCOMPARE(deltas->item(3, 3)->text(), QStringLiteral("–")); // only B has it
        QCOMPARE(view.plot()->seriesCount(0), 2);
        const QVector<EvalDelta> d = compareEvalRuns(runs[0], runs[1]);
        QCOMPARE(d[1].delta, 0.125 - 0.25);
        QVERIFY(qIsNaN(d[3].delta));
        QVERIFY(!view.compare(runs[0].id, view.runs(QStringLiteral("roi"))[0].id));

        // The ROI run draws its stored curves next to the bars.
        QVERIFY(view.compare(view.runs(QStringLiteral("roi"))[0].id, 0));
        QCOMPARE(view.plot()->panelCount(), 2);
        QCOMPARE(view.plot()->seriesCount(0), 1);
        QCOMPARE(view.deltaTable()->rowCount(), 0);
    }

    void badCurvesFileIsNamed()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("c.json"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"curves":[{"recall":[0,1],"precision":[1]}]})");
        f.close();
        QVector<RoiCurveData> curves;
        QString error;
        QVERIFY(!readRoiCurves(path, &curves, &error));
        QVERIFY2(error.startsWith(path + QStringLiteral(": curve")), qPrintable(error));
        QVERIFY(!readRoiCurves(dir.filePath(QStringLiteral("missing.json")), &curves, &error));
        QVERIFY(error.contains(QStringLiteral("missing.json")));
    }
};

QTEST_MAIN(TestNeighboursEval)
#include "tst_neighbourseval.moc"
