// SPDX-License-Identifier: GPL-3.0-or-later
// `handprobe eval roi|gao|states` end to end on ../shared/data (skipped when absent): the
// printed numbers, --json/--curves/--plot/--project, and the exit codes of bad invocations.
#include "db/connection.h"
#include "db/project.h"

#include "testsupport.h"

#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

using hp::test::runHandprobe;
namespace fs = std::filesystem;

namespace {

QString shared(const char* relative)
{
    return QString::fromStdString((hp::test::sharedDataDir() / relative).string());
}

QJsonObject jsonOf(const hp::test::ProcessResult& r)
{
    return QJsonDocument::fromJson(r.out.toUtf8()).object();
}

} // namespace

class TestEvalCli : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    QString m_pred; ///< the reference's synthetic predictor for every val frame

    QStringList roiArgs() const
    {
        return {"eval",     "roi",
                "--gt",     shared("epic-roi/roi-data"),
                "--frames", shared("epic-roi/annotated_frames.json"),
                "--pred",   m_pred,
                "--split",  "val"};
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_pred = m_dir.filePath(QStringLiteral("synthetic"));
        QDir().mkpath(m_pred);
        const fs::path frames = hp::test::sharedDataDir() / "epic-roi" / "annotated_frames.json";
        if (!fs::exists(frames))
            return;
        cv::Mat v(216, 384, CV_8UC1);
        for (int y = 0; y < v.rows; ++y)
            for (int x = 0; x < v.cols; ++x)
                v.at<unsigned char>(y, x) = static_cast<unsigned char>((7 * x + 13 * y) % 256);
        std::ifstream in(frames);
        const QJsonObject json =
            QJsonDocument::fromJson(
                QByteArray::fromStdString(std::string(std::istreambuf_iterator<char>(in), {})))
                .object();
        for (const QJsonValue& name : json.value(QStringLiteral("val_images")).toArray()) {
            const QString stem = name.toString().chopped(4);
            QVERIFY(cv::imwrite((m_pred + "/final_" + stem + ".png").toStdString(), v));
        }
    }

    void roiPrintsTableAndJson()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data");
        const auto table = runHandprobe(roiArgs());
        QCOMPARE(table.exitCode, 0);
        const QStringList lines = table.out.trimmed().split('\n');
        QCOMPARE(lines.size(), 2);
        QVERIFY2(lines[0].startsWith("method,split,Overall 0%,Overall 1%,COCO Objects 0%"),
                 qPrintable(lines[0]));
        // reference.md §6.3: 0.2522 / 0.2851 for this predictor, printed in % like Table 2.
        QVERIFY2(lines[1].startsWith("synthetic,val,25.2,28.5,"), qPrintable(lines[1]));

        const QString curves = m_dir.filePath(QStringLiteral("curves.json"));
        const QString plot = m_dir.filePath(QStringLiteral("roi.png"));
        const auto r = runHandprobe(roiArgs() << "--json"
                                              << "--curves" << curves << "--plot" << plot);
        QCOMPARE(r.exitCode, 0);
        const QJsonObject json = jsonOf(r);
        QCOMPARE(json["split"].toString(), QStringLiteral("val"));
        QVERIFY(std::abs(json["ap"]["1234"]["0"].toDouble() - 0.2522) < 5e-5);
        QVERIFY(std::abs(json["ap"]["1234"]["20"].toDouble() - 0.2851) < 5e-5);
        QCOMPARE(json["counts"]["1234"]["0"]["positives"].toInteger(), 644691);
        for (const char* c : {"1", "2", "3", "4"})
            QVERIFY(json["ap"][c]["20"].toDouble() > 0);

        QFile f(curves);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QJsonArray list = QJsonDocument::fromJson(f.readAll()).object()["curves"].toArray();
        QCOMPARE(list.size(), 10);
        QCOMPARE(list[0]["recall"].toArray().size(), list[0]["precision"].toArray().size());
        const QImage image(plot);
        QCOMPARE(image.size(), QSize(1500, 600));
    }

    void roiMissingPredictions()
    {
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data");
        QTemporaryDir dir;
        QVERIFY(QFile::copy(m_pred + "/final_P03_24_frame_0000030403.png",
                            dir.filePath("final_P03_24_frame_0000030403.png")));
        QStringList args = roiArgs();
        args[args.indexOf("--pred") + 1] = dir.path();
        const auto r = runHandprobe(args);
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("31 prediction file(s) missing for the val split") &&
                     r.err.contains("--allow-missing"),
                 qPrintable(r.err));
        QCOMPARE(r.err.trimmed().count('\n'), 0); // one line
        const auto partial = runHandprobe(args << "--allow-missing"
                                               << "--json");
        QCOMPARE(partial.exitCode, 0);
        QCOMPARE(jsonOf(partial)["frames"].toInt(), 1);
        QCOMPARE(jsonOf(partial)["missing"].toArray().size(), 31);
        QVERIFY(partial.err.contains("warning: 31 frame(s) without predictions"));
    }

    void gaoChanceIsThePapers()
    {
        HP_REQUIRE_SHARED_DATA("gao/test");
        const auto r = runHandprobe(
            {"eval", "gao", "--dataset", shared("gao"), "--split", "test", "--chance", "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject json = jsonOf(r);
        QCOMPARE(QString::number(json["mAP"].toDouble(), 'f', 4), QStringLiteral("0.3016"));
        QCOMPARE(json["objects"].toInt(), 360);
        QCOMPARE(json["ap"].toObject().size(), 7);

        QTemporaryDir dir;
        const QString project = dir.filePath(QStringLiteral("p.handprobe"));
        QCOMPARE(runHandprobe({"project", "create", project}).exitCode, 0);
        const QString plot = dir.filePath(QStringLiteral("gao.pdf"));
        const auto table = runHandprobe({"eval", "gao", "--dataset", shared("gao"), "--split",
                                         "val", "--chance", "--project", project, "--plot", plot});
        QCOMPARE(table.exitCode, 0);
        QVERIFY2(table.out.contains("G01,Large Diameter,70,53.8,53.8"), qPrintable(table.out));
        QVERIFY2(table.out.contains("mAP,,,130 objects,25.3"), qPrintable(table.out));
        QVERIFY(QFileInfo(plot).size() > 1000);
        hp::db::Project p = hp::db::Project::open(project.toStdString());
        QCOMPARE(p.connection().queryInt("SELECT count(*) FROM eval_runs WHERE benchmark = 'gao' "
                                         "AND split = 'val'"),
                 std::int64_t(1));
        const QJsonObject stored =
            QJsonDocument::fromJson(
                QByteArray::fromStdString(p.connection().queryText("SELECT result FROM eval_runs")))
                .object();
        QCOMPARE(QString::number(stored["mAP"].toDouble(), 'f', 4), QStringLiteral("0.2527"));
    }

    void statesScores()
    {
        HP_REQUIRE_SHARED_DATA("epic-states/epic-states-annotations.csv");
        // Every test crop scored by its own labels: a perfect ranking, so every AP is 1.
        QTemporaryDir dir;
        const QString scores = dir.filePath(QStringLiteral("scores.csv"));
        {
            QFile in(shared("epic-states/epic-states-annotations.csv"));
            QVERIFY(in.open(QIODevice::ReadOnly));
            QFile out(scores);
            QVERIFY(out.open(QIODevice::WriteOnly));
            const QStringList states = {"close",     "cooked", "cut", "inhand",   "open",
                                        "outofhand", "peeled", "raw", "unpeeled", "whole"};
            out.write("file," + states.join(',').toUtf8() + "\n");
            QSet<QString> seen;
            in.readLine();
            while (!in.atEnd()) {
                const QString line = QString::fromUtf8(in.readLine()).trimmed();
                const int q1 = line.indexOf('"');
                QString labels, rest;
                QStringList parts = line.split(',');
                if (q1 >= 0) {
                    const int q2 = line.indexOf('"', q1 + 1);
                    labels = line.mid(q1 + 1, q2 - q1 - 1);
                    parts = line.mid(q2 + 2).split(',');
                } else {
                    labels = parts[2];
                    parts = parts.mid(3);
                }
                const QString file = parts[0];
                if (parts[1] != "test" || seen.contains(file))
                    continue;
                seen.insert(file);
                QStringList row{file};
                for (const QString& s : states)
                    row << (labels.split(',').contains(s) ? "0.9" : "0.1");
                out.write(row.join(',').toUtf8() + "\n");
            }
        }
        const QString labels = shared("epic-states/epic-states-annotations.csv");
        const auto r = runHandprobe({"eval", "states", "--labels", labels, "--scores", scores,
                                     "--split", "test", "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject json = jsonOf(r);
        QCOMPARE(json["ap"].toObject().size(), 10);
        // Duplicated crops with conflicting labels keep a few APs just under 1.
        QVERIFY2(json["mAP"].toDouble() > 0.99, qPrintable(r.out));
        QCOMPARE(json["counts"]["open"]["positives"].toInt(), 1459);
        const QString plot = dir.filePath(QStringLiteral("states.svg"));
        const auto table = runHandprobe({"eval", "states", "--labels", labels, "--scores", scores,
                                         "--split", "test", "--plot", plot});
        QVERIFY2(table.out.startsWith("state,positives,negatives,AP\nclose,633,1454,"),
                 qPrintable(table.out));
        QFile svg(plot);
        QVERIFY(svg.open(QIODevice::ReadOnly));
        const QByteArray text = svg.readAll();
        QVERIFY(text.contains("<svg") && text.contains("AP per state"));
    }

    void badInvocations_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<int>("exitCode");
        QTest::addColumn<QString>("message");
        QTest::newRow("roi without --gt")
            << QStringList{"eval", "roi", "--frames", "f.json", "--pred", ".", "--split", "val"}
            << 2 << "--gt";
        QTest::newRow("roi with a bad split")
            << QStringList{"eval", "roi",    "--gt", ".",       "--frames",
                           "f",    "--pred", ".",    "--split", "train"}
            << 2 << "--split: expected val or test";
        QTest::newRow("roi weight without Mask R-CNN")
            << QStringList{"eval",   "roi", "--gt",    ".",   "--frames",           "f",
                           "--pred", ".",   "--split", "val", "--mask-rcnn-weight", "1"}
            << 2 << "--mask-rcnn-weight needs --mask-rcnn";
        QTest::newRow("gao without predictions")
            << QStringList{"eval", "gao", "--dataset", ".", "--split", "val"} << 2
            << "give --pred DIR, or --chance";
        QTest::newRow("states without a source")
            << QStringList{"eval", "states", "--labels", "x.csv", "--split", "test"} << 2
            << "say where the scores come from: --scores";
        QTest::newRow("missing frames file")
            << QStringList{"eval",         "roi",    "--gt", ".",       "--frames",
                           "nowhere.json", "--pred", ".",    "--split", "val"}
            << 1 << "nowhere.json: no such file";
    }
    void badInvocations()
    {
        QFETCH(QStringList, args);
        QFETCH(int, exitCode);
        QFETCH(QString, message);
        const auto r = runHandprobe(args);
        QCOMPARE(r.exitCode, exitCode);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
    }

    void plotNeedsAKnownFormat()
    {
        HP_REQUIRE_SHARED_DATA("gao/val");
        const auto r = runHandprobe({"eval", "gao", "--dataset", shared("gao"), "--split", "val",
                                     "--chance", "--plot", m_dir.filePath("x.bmp")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains("x.bmp: the plot file must end in"), qPrintable(r.err));
    }
};

QTEST_GUILESS_MAIN(TestEvalCli)
#include "tst_evalcli.moc"
