// SPDX-License-Identifier: GPL-3.0-or-later
// Heatmap overlays checked on pixels: colour maps, the renderer (opacity, threshold, NaN),
// the canvas composite in single, swipe and side-by-side modes, hover values, grasp selector.
#include "widgets/heatmaps/colormap.h"
#include "widgets/heatmaps/graspselector.h"
#include "widgets/heatmaps/heatmapcanvas.h"
#include "widgets/heatmaps/heatmapimage.h"
#include "widgets/heatmaps/overlayrenderer.h"

#include "testsupport.h"

#include <QSignalSpy>

#include <cmath>

using namespace hp::ui;

namespace {

HeatmapImage constant(int w, int h, float v)
{
    return {w, h, std::vector<float>(std::size_t(w) * std::size_t(h), v)};
}

/// Blends colour `c` with alpha `a` (0..255) over opaque `under`, as source-over does.
QRgb over(QRgb c, int a, QRgb under)
{
    const auto mix = [a](int top, int bottom) { return (top * a + bottom * (255 - a)) / 255; };
    return qRgb(mix(qRed(c), qRed(under)), mix(qGreen(c), qGreen(under)),
                mix(qBlue(c), qBlue(under)));
}

bool near(QRgb a, QRgb b, int tolerance = 3)
{
    return std::abs(qRed(a) - qRed(b)) <= tolerance &&
           std::abs(qGreen(a) - qGreen(b)) <= tolerance &&
           std::abs(qBlue(a) - qBlue(b)) <= tolerance;
}

QString hex(QRgb c)
{
    return QStringLiteral("#%1").arg(c & 0xffffff, 6, 16, QLatin1Char('0'));
}

/// Sizes `canvas` to 400x200 and shows a 200x100 frame of one colour under its overlay.
void showPlainFrame(HeatmapCanvas& canvas, QColor colour)
{
    canvas.resize(400, 200);
    QImage frame(200, 100, QImage::Format_RGB32);
    frame.fill(colour);
    canvas.setFrame(frame);
}

} // namespace

class TestHeatmapOverlay : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void colormapEnds_data()
    {
        QTest::addColumn<QString>("map");
        QTest::addColumn<double>("t");
        QTest::addColumn<uint>("rgb");
        QTest::newRow("viridis low") << "viridis" << 0.0 << 0x440154u;
        QTest::newRow("viridis middle") << "viridis" << 0.5 << 0x21918cu;
        QTest::newRow("viridis high") << "viridis" << 1.0 << 0xfde725u;
        QTest::newRow("inferno low") << "inferno" << 0.0 << 0x000004u;
        QTest::newRow("inferno high") << "inferno" << 1.0 << 0xfcffa4u;
        QTest::newRow("jet low is dark blue") << "jet" << 0.0 << 0x000080u;
        QTest::newRow("jet middle is green-ish") << "jet" << 0.5 << 0x80ff80u;
        QTest::newRow("jet high is dark red") << "jet" << 1.0 << 0x800000u;
        QTest::newRow("clamped above 1") << "viridis" << 7.0 << 0xfde725u;
        QTest::newRow("NaN is the low end") << "inferno" << double(NAN) << 0x000004u;
    }
    void colormapEnds()
    {
        QFETCH(QString, map);
        QFETCH(double, t);
        QFETCH(uint, rgb);
        const auto parsed = parseColormap(map);
        QVERIFY(parsed);
        const QRgb c = colormapColour(*parsed, t);
        QVERIFY2(near(c, rgb, 3), qPrintable(hex(c))); // table index rounding
        QCOMPARE(qAlpha(c), 255);
    }

    void colormapNamesRoundTrip()
    {
        QCOMPARE(colormapNames().size(), 3);
        for (const QString& name : colormapNames())
            QCOMPARE(colormapName(*parseColormap(name.toUpper())), name);
        QVERIFY(!parseColormap(QStringLiteral("rainbow")));
    }

    void rendererPixels_data()
    {
        QTest::addColumn<float>("value");
        QTest::addColumn<double>("threshold");
        QTest::addColumn<double>("opacity");
        QTest::addColumn<bool>("drawn");
        QTest::addColumn<double>("t");
        QTest::newRow("top of the range, half opaque") << 1.0f << 0.0 << 0.5 << true << 1.0;
        QTest::newRow("middle, opaque") << 0.5f << 0.0 << 1.0 << true << 0.5;
        QTest::newRow("below the threshold") << 0.2f << 0.3 << 1.0 << false << 0.0;
        QTest::newRow("at the threshold") << 0.3f << 0.3 << 0.8 << true << 0.3;
        QTest::newRow("NaN: no value") << float(NAN) << 0.0 << 1.0 << false << 0.0;
        QTest::newRow("above the range is clamped") << 3.0f << 0.0 << 1.0 << true << 1.0;
    }
    void rendererPixels()
    {
        QFETCH(float, value);
        QFETCH(double, threshold);
        QFETCH(double, opacity);
        QFETCH(bool, drawn);
        QFETCH(double, t);
        OverlayStyle style;
        style.threshold = threshold;
        style.opacity = opacity;
        const QImage img = renderHeatmap(constant(4, 3, value), style);
        QCOMPARE(img.size(), QSize(4, 3));
        QCOMPARE(img.format(), QImage::Format_ARGB32_Premultiplied);
        const QRgb px = img.convertToFormat(QImage::Format_ARGB32).pixel(2, 1);
        if (!drawn) {
            QCOMPARE(qAlpha(px), 0);
            return;
        }
        QCOMPARE(qAlpha(px), int(std::lround(255 * opacity)));
        QVERIFY2(near(px, colormapColour(Colormap::Viridis, t), 3), qPrintable(hex(px)));
    }

    void rendererRangeAndEmpty()
    {
        OverlayStyle style;
        style.minimum = 10;
        style.maximum = 20;
        style.colormap = Colormap::Jet;
        style.opacity = 1;
        HeatmapImage heat{3, 1, {10, 15, 20}};
        const QImage img = renderHeatmap(heat, style);
        QVERIFY(near(img.pixel(0, 0), colormapColour(Colormap::Jet, 0)));
        QVERIFY(near(img.pixel(1, 0), colormapColour(Colormap::Jet, 0.5)));
        QVERIFY(near(img.pixel(2, 0), colormapColour(Colormap::Jet, 1)));
        QVERIFY(renderHeatmap(HeatmapImage{}, style).isNull());
        QVERIFY(renderHeatmap(HeatmapImage{2, 2, {1, 2}}, style).isNull()); // size mismatch
        const auto [lo, hi] = heatmapRange(HeatmapImage{3, 1, {NAN, -2, 5}});
        QCOMPARE(lo, -2.0);
        QCOMPARE(hi, 5.0);
    }

    void canvasCompositesOverFrame()
    {
        HeatmapCanvas canvas;
        showPlainFrame(canvas, QColor(200, 200, 200));
        // A coarse 4x2 preview: left half 0, right half 1.
        HeatmapImage heat{4, 2, {0, 0, 1, 1, 0, 0, 1, 1}};
        OverlayStyle style;
        style.opacity = 0.5;
        canvas.setOverlayStyle(style);
        canvas.setHeatmap(0, heat, QStringLiteral("coarse"));
        const QRectF pane = canvas.paneRect(0);
        QCOMPARE(pane, QRectF(0, 0, 400, 200)); // the 2:1 frame fills the 2:1 widget
        const QImage shot = canvas.grab().toImage();
        const QRgb grey = qRgb(200, 200, 200);
        const QRgb left = shot.pixel(80, 150), right = shot.pixel(320, 150);
        QVERIFY2(near(left, over(colormapColour(Colormap::Viridis, 0), 128, grey), 4),
                 qPrintable(hex(left)));
        QVERIFY2(near(right, over(colormapColour(Colormap::Viridis, 1), 128, grey), 4),
                 qPrintable(hex(right)));

        // Refine in place: the same call with the full-resolution map.
        canvas.setHeatmap(0, constant(200, 100, 1.0f), QStringLiteral("refined"));
        QVERIFY(near(canvas.grab().toImage().pixel(80, 150),
                     over(colormapColour(Colormap::Viridis, 1), 128, grey), 4));
    }

    void canvasSwipeAndSideBySide()
    {
        HeatmapCanvas canvas;
        showPlainFrame(canvas, Qt::black);
        OverlayStyle style;
        style.opacity = 1;
        style.colormap = Colormap::Jet;
        canvas.setOverlayStyle(style);
        canvas.setHeatmap(0, constant(20, 10, 0.0f), QStringLiteral("A"));
        canvas.setHeatmap(1, constant(20, 10, 1.0f), QStringLiteral("B"));
        canvas.setCompare(HeatmapCanvas::Compare::Swipe);
        canvas.setSwipePosition(0.25);
        QImage shot = canvas.grab().toImage();
        QVERIFY(near(shot.pixel(50, 150), colormapColour(Colormap::Jet, 0)));  // left of split: A
        QVERIFY(near(shot.pixel(300, 150), colormapColour(Colormap::Jet, 1))); // right: B
        int layer = -1;
        canvas.framePoint(QPointF(300, 150), &layer);
        QCOMPARE(layer, 1);

        canvas.setCompare(HeatmapCanvas::Compare::SideBySide);
        const QRectF a = canvas.paneRect(0), b = canvas.paneRect(1);
        QVERIFY(a.right() <= b.left() + 0.5);
        QCOMPARE(a.width(), 200.0);
        shot = canvas.grab().toImage();
        // Above the colour bar in the bottom-right corner.
        QVERIFY(near(shot.pixel(int(a.center().x()), int(a.bottom() - 40)),
                     colormapColour(Colormap::Jet, 0)));
        QVERIFY(near(shot.pixel(int(b.center().x()), int(b.bottom() - 40)),
                     colormapColour(Colormap::Jet, 1)));
    }

    void canvasHoverReportsValue()
    {
        HeatmapCanvas canvas;
        canvas.resize(400, 200);
        HeatmapImage heat{4, 2, {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, NAN}};
        QImage frame(400, 200, QImage::Format_RGB32);
        frame.fill(Qt::white);
        canvas.setFrame(frame);
        canvas.setHeatmap(0, heat);
        canvas.show();
        QVERIFY(QTest::qWaitForWindowExposed(&canvas));
        QSignalSpy spy(&canvas, &HeatmapCanvas::hovered);
        QTest::mouseMove(&canvas, QPoint(250, 150)); // heat cell (2, 1)
        QTRY_VERIFY(spy.count() >= 1);
        QCOMPARE(spy.last().at(1).toInt(), 0);
        QCOMPARE(spy.last().at(2).toDouble(), double(0.7f));
        QVERIFY(std::isnan(canvas.valueAt(0, QPointF(399, 199)))); // the NaN cell
        QVERIFY(std::isnan(canvas.valueAt(0, QPointF(-1, 5))));
        QVERIFY(std::isnan(canvas.valueAt(1, QPointF(10, 10)))); // no layer B
    }

    void stretchRanges_data()
    {
        QTest::addColumn<int>("stretch");
        QTest::addColumn<double>("lo");
        QTest::addColumn<double>("hi");
        // 0..99 with a NaN: ranks round(0.02 * 99) = 2 and round(0.98 * 99) = 97.
        QTest::newRow("fixed is 0..1") << int(Stretch::Fixed) << 0.0 << 1.0;
        QTest::newRow("min..max of the finite values") << int(Stretch::MinMax) << 0.0 << 99.0;
        QTest::newRow("2nd..98th percentile") << int(Stretch::Percentiles) << 2.0 << 97.0;
    }

    void stretchRanges()
    {
        QFETCH(int, stretch);
        QFETCH(double, lo);
        QFETCH(double, hi);
        HeatmapImage heat{101, 1, {}};
        for (int i = 99; i >= 0; --i) // unsorted
            heat.values.push_back(float(i));
        heat.values.push_back(NAN);
        const auto range = stretchRange(heat, Stretch(stretch));
        QCOMPARE(range.first, lo);
        QCOMPARE(range.second, hi);
        QCOMPARE(stretchRange(HeatmapImage{1, 1, {NAN}}, Stretch(stretch)),
                 std::make_pair(0.0, 1.0));
    }

    void canvasStretchesAFlatMap()
    {
        // A model predicting about 0.5 everywhere: on the fixed scale both halves are the
        // middle colour; stretched, they are the first and the last colour, and the colour bar
        // (bottom right) is drawn from the map's colours.
        HeatmapCanvas canvas;
        showPlainFrame(canvas, Qt::black);
        OverlayStyle style;
        style.opacity = 1;
        canvas.setOverlayStyle(style);
        HeatmapImage heat = constant(20, 10, 0.45f);
        for (int y = 0; y < 10; ++y)
            for (int x = 10; x < 20; ++x)
                heat.values[std::size_t(y * 20 + x)] = 0.55f;
        canvas.setHeatmap(0, heat, QStringLiteral("flat"));
        QImage shot = canvas.grab().toImage();
        QVERIFY(near(shot.pixel(100, 100), colormapColour(Colormap::Viridis, 0.45)));
        QVERIFY(near(shot.pixel(300, 100), colormapColour(Colormap::Viridis, 0.55)));
        QCOMPARE(canvas.mappedRange(), std::make_pair(0.0, 1.0));
        // The colour bar in the bottom-right corner holds (nearly: its end pixels are
        // interpolated) the first and last colours, which the map itself does not.
        const auto inCorner = [&shot](QRgb colour) {
            for (int y = 160; y < 200; ++y)
                for (int x = 240; x < 400; ++x)
                    if (near(shot.pixel(x, y), colour, 6))
                        return true;
            return false;
        };
        QVERIFY(inCorner(colormapColour(Colormap::Viridis, 0)));
        QVERIFY(inCorner(colormapColour(Colormap::Viridis, 1)));

        canvas.setStretch(Stretch::MinMax);
        QCOMPARE(canvas.mappedRange().first, double(0.45f));
        QCOMPARE(canvas.mappedRange().second, double(0.55f));
        shot = canvas.grab().toImage();
        QVERIFY2(near(shot.pixel(100, 100), colormapColour(Colormap::Viridis, 0)),
                 qPrintable(hex(shot.pixel(100, 100))));
        QVERIFY2(near(shot.pixel(300, 100), colormapColour(Colormap::Viridis, 1)),
                 qPrintable(hex(shot.pixel(300, 100))));
        // A new map A is stretched anew; B shares A's scale.
        canvas.setHeatmap(1, constant(20, 10, 1.0f));
        QCOMPARE(canvas.mappedRange().second, double(0.55f));
        canvas.setHeatmap(0, constant(20, 10, 0.2f));
        QCOMPARE(canvas.mappedRange(), std::make_pair(double(0.2f), double(0.2f)));
        canvas.setStretch(Stretch::Fixed);
        QCOMPARE(canvas.mappedRange(), std::make_pair(0.0, 1.0));
    }

    void graspSelectorLists33Grasps()
    {
        GraspSelector selector;
        QCOMPARE(selector.count(), 34);
        QCOMPARE(selector.grasp(), 0);
        QVERIFY(selector.itemText(1).contains(QStringLiteral("Large Diameter")));
        QVERIFY(selector.itemText(33).contains(QStringLiteral("Inferior Pincer")));
        QSignalSpy spy(&selector, &GraspSelector::graspChanged);
        selector.setGrasp(24);
        QCOMPARE(spy.count(), 1);
        QCOMPARE(spy.at(0).at(0).toInt(), 24);
        QVERIFY(!selector.itemIcon(24).isNull());
        QCOMPARE(graspFamily(1), GraspFamily::Power);
        QCOMPARE(graspFamily(24), GraspFamily::Precision);    // Tip Pinch
        QCOMPARE(graspFamily(16), GraspFamily::Intermediate); // Lateral
        // Families draw different pictograms.
        QVERIFY(graspPictogram(1).pixmap(24).toImage() != graspPictogram(24).pixmap(24).toImage());
    }
};

QTEST_MAIN(TestHeatmapOverlay)
#include "tst_heatmapoverlay.moc"
