// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"
#include "db/connection.h"
#include "db/evalrunrepository.h"
#include "db/project.h"

#include "testsupport.h"

using namespace hp;

class TestEvalRunRepository : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void storesAndListsRuns()
    {
        QTemporaryDir dir;
        db::Project p = db::Project::create(test::path(dir, "p.handprobe"));
        p.connection().exec("INSERT INTO models (kind, method, name, path) "
                            "VALUES ('states', 'tsc+ohc', 'tsc-ohc', 'states/tsc-ohc.pt')");
        const std::int64_t model = p.connection().lastInsertId();
        db::EvalRunRepository runs(p.connection());
        const auto states = runs.add({"states", "test", R"({"labels":"/d/labels.csv"})",
                                      R"({"ap":{"open":0.5,"close":0.25},"mAP":0.375})", model});
        const auto roi = runs.add({"roi", "val", "{}", R"({"ap":{"1234":{"0":0.1,"20":null}}})"});
        QCOMPARE(runs.count(), 2);
        QCOMPARE(int(runs.list().size()), 2);
        QCOMPARE(int(runs.list("roi").size()), 1);
        QCOMPARE(runs.list("roi")[0].id, roi);
        QVERIFY(runs.list("gao").empty());
        const auto row = runs.find(states);
        QVERIFY(row);
        QCOMPARE(row->benchmark, std::string("states"));
        QCOMPARE(row->modelName, std::string("tsc-ohc"));
        QCOMPARE(row->modelPath, std::string("states/tsc-ohc.pt"));
        QVERIFY(!row->createdAt.empty());
        QVERIFY(!runs.find(roi + 1));
        std::vector<std::int64_t> visited;
        runs.forEach([&](const db::EvalRunRecord& r) { visited.push_back(r.id); });
        QCOMPARE(visited, (std::vector<std::int64_t>{states, roi}));
        QVERIFY_THROWS_EXCEPTION(db::Error, runs.add({"mystery", "test", "{}", "{}"}));
    }

    void typedValues_data()
    {
        QTest::addColumn<QString>("benchmark");
        QTest::addColumn<QString>("inputs");
        QTest::addColumn<QString>("result");
        QTest::addColumn<QString>("method");
        QTest::addColumn<double>("mAP");     // NaN: none
        QTest::addColumn<QStringList>("ap"); // category/variant=value ("-": none)
        QTest::addColumn<QStringList>("sources");
        QTest::addColumn<QString>("curves");

        QTest::newRow("states: probe model, mAP, labels file")
            << "states"
            << R"({"labels":"/d/l.csv","mode":"--checkpoint/--features"})"
            << R"({"ap":{"close":0.5,"open":0.25},"mAP":0.375,"probe":{"model":"tsc"}})"
            << "tsc" << 0.375 << QStringList{"close/=0.5", "open/=0.25"}
            << QStringList{"labels=/d/l.csv"} << "";
        QTest::newRow("roi: two slacks, a null AP, curves file, method from pred")
            << "roi"
            << R"({"gt":"/g","pred":"/h/roi/","blur":25,"curves":"/e/c.json"})"
            << R"({"ap":{"1234":{"0":0.1,"20":0.2},"2":{"0":null}}})"
            << "roi" << qQNaN() << QStringList{"1234/0=0.1", "1234/20=0.2", "2/0=-"}
            << QStringList{"curves=/e/c.json", "gt=/g", "pred=/h/roi/"} << "/e/c.json";
        QTest::newRow("gao chance: no pred, method chance")
            << "gao"
            << R"({"dataset":"/gao","pred":"","chance":true})"
            << R"({"ap":{"G01":0.1},"mAP":0.1,"chance":true})"
            << "chance" << 0.1 << QStringList{"G01/=0.1"} << QStringList{"dataset=/gao"} << "";
    }

    void typedValues()
    {
        QFETCH(QString, benchmark);
        QFETCH(QString, inputs);
        QFETCH(QString, result);
        db::EvalRunRecord run;
        run.benchmark = benchmark.toStdString();
        run.inputs = inputs.toStdString();
        run.result = result.toStdString();
        const db::EvalRunValues v = db::evalRunValues(run);
        QTEST(QString::fromStdString(v.method), "method");
        QFETCH(double, mAP);
        QCOMPARE(v.mAP.has_value(), !qIsNaN(mAP));
        if (v.mAP)
            QCOMPARE(*v.mAP, mAP);
        QStringList ap;
        for (const db::EvalApValue& a : v.ap)
            ap << QStringLiteral("%1/%2=%3")
                      .arg(QString::fromStdString(a.category), QString::fromStdString(a.variant),
                           a.ap ? QString::number(*a.ap) : QStringLiteral("-"));
        QTEST(ap, "ap");
        QStringList sources;
        for (const auto& [name, path] : v.sources)
            sources << QString::fromStdString(name + "=" + path);
        QTEST(sources, "sources");
        QTEST(QString::fromStdString(v.curvesFile), "curves");
    }

    void badJsonIsNamed()
    {
        db::EvalRunRecord run;
        run.id = 7;
        run.result = "{truncated";
        try {
            db::evalRunValues(run);
            QFAIL("no exception");
        } catch (const core::InvalidArgument& e) {
            QCOMPARE(QString::fromUtf8(e.what()),
                     QStringLiteral("eval run 7: result is not a JSON object"));
        }
    }
};

QTEST_GUILESS_MAIN(TestEvalRunRepository)
#include "tst_evalrunrepository.moc"
