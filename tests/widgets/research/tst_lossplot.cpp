// SPDX-License-Identifier: GPL-3.0-or-later
// Loss curves: the bias-corrected moving average, overlaid runs, PNG and CSV export.
#include "widgets/plots/lossplot.h"

#include "testsupport.h"

#include <QFile>
#include <QImage>

#include <cmath>

using namespace hp::ui;

class TestLossPlot : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void smoothing_data()
    {
        QTest::addColumn<QVector<double>>("values");
        QTest::addColumn<double>("weight");
        QTest::addColumn<QVector<double>>("expected");
        QTest::newRow("weight 0 is the raw series")
            << QVector<double>{3, 1, 2} << 0.0 << QVector<double>{3, 1, 2};
        QTest::newRow("a constant stays constant (bias corrected)")
            << QVector<double>{5, 5, 5} << 0.9 << QVector<double>{5, 5, 5};
        QTest::newRow("half weight")
            << QVector<double>{0, 2} << 0.5 << QVector<double>{0, 1.0 / 0.75};
        QTest::newRow("NaN repeats the last smoothed value")
            << QVector<double>{NAN, 4, NAN, 4} << 0.5 << QVector<double>{NAN, 4, 4, 4};
        QTest::newRow("empty") << QVector<double>{} << 0.5 << QVector<double>{};
    }
    void smoothing()
    {
        QFETCH(QVector<double>, values);
        QFETCH(double, weight);
        QFETCH(QVector<double>, expected);
        const QVector<double> got = smoothSeries(values, weight);
        QCOMPARE(got.size(), expected.size());
        for (qsizetype i = 0; i < got.size(); ++i) {
            if (std::isnan(expected[i]))
                QVERIFY(std::isnan(got[i]));
            else
                QVERIFY2(
                    std::abs(got[i] - expected[i]) < 1e-12,
                    qPrintable(QStringLiteral("%1: %2 vs %3").arg(i).arg(got[i]).arg(expected[i])));
        }
    }

    void overlaysRunsAndExports()
    {
        LossPlot plot;
        plot.resize(600, 400);
        MetricRun a{QStringLiteral("#1 tsc"), {0, 1, 2, 3}, {4, 3, 2.5, 2}, Qt::blue};
        MetricRun b{QStringLiteral("#2 \"acp\", lr 1e-4"), {0, 1, 2}, {5, 4, 3}, Qt::red};
        plot.setPlaceholderText(QStringLiteral("no curves yet"));
        QCOMPARE(plot.shownPlaceholder(), QStringLiteral("no curves yet"));
        plot.setRuns({a, b});
        QCOMPARE(plot.graphCount(), 4);
        QVERIFY(plot.shownPlaceholder().isEmpty());
        plot.setSmoothing(0);
        QTemporaryDir dir;
        QString error;
        const QString csv = dir.filePath(QStringLiteral("loss.csv"));
        QVERIFY2(plot.saveCsv(csv, &error), qPrintable(error));
        QFile file(csv);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QStringList lines =
            QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 1 + 4 + 3);
        QCOMPARE(lines[0], QStringLiteral("run,step,value,smoothed"));
        QCOMPARE(lines[1], QStringLiteral("#1 tsc,0,4,4"));
        QCOMPARE(lines[5], QStringLiteral("\"#2 \"\"acp\"\", lr 1e-4\",0,5,5"));
        const QString png = dir.filePath(QStringLiteral("loss.png"));
        QVERIFY2(plot.savePng(png, {640, 360}, &error), qPrintable(error));
        const QImage image(png);
        QCOMPARE(image.size(), QSize(640, 360));
        // Something other than the background was drawn: the curves' colours appear.
        bool blue = false, red = false;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const QRgb p = image.pixel(x, y);
                blue = blue || (qBlue(p) > 200 && qRed(p) < 60 && qGreen(p) < 60);
                red = red || (qRed(p) > 200 && qBlue(p) < 60 && qGreen(p) < 60);
            }
        QVERIFY(blue && red);
        QVERIFY(!plot.saveCsv(dir.filePath(QStringLiteral("missing/dir/x.csv")), &error));
        QVERIFY(error.contains(QStringLiteral("x.csv")));
    }

    /// A run with one value so far is drawn (as a dot): a line of one point paints nothing.
    void singlePointRunIsDrawn()
    {
        LossPlot plot;
        plot.setRuns({MetricRun{QStringLiteral("#3 first step"), {0}, {4.5}, Qt::blue}});
        QTemporaryDir dir;
        const QString png = dir.filePath(QStringLiteral("one.png"));
        QString error;
        QVERIFY2(plot.savePng(png, {320, 200}, &error), qPrintable(error));
        const QImage image(png);
        // The axes centre on the lone point; the legend (with its line sample) is in a corner.
        int blue = 0;
        const QRect centre(image.width() / 2 - 40, image.height() / 2 - 40, 80, 80);
        for (int y = centre.top(); y <= centre.bottom(); ++y)
            for (int x = centre.left(); x <= centre.right(); ++x) {
                const QRgb p = image.pixel(x, y);
                blue += qBlue(p) > 200 && qRed(p) < 60 && qGreen(p) < 60;
            }
        QVERIFY2(blue >= 12, qPrintable(QString::number(blue)));
    }
};

QTEST_MAIN(TestLossPlot)
#include "tst_lossplot.moc"
