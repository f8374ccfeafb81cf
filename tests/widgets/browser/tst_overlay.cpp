// SPDX-License-Identifier: GPL-3.0-or-later
// Overlay painting: each layer's pixels appear at the known box positions and disappear when
// the layer is toggled off or the score threshold hides the box; the same through the player
// on a synthetic flat-grey video and the legend's check boxes.
#include "core/base/error.h"
#include "widgets/video/overlaylegend.h"
#include "widgets/video/overlaypainter.h"
#include "widgets/video/videoplayer.h"
#include "widgets/video/videoview.h"

#include "browserfixtures.h"
#include "testsupport.h"

#include <QCheckBox>
#include <QPainter>
#include <QSlider>

using namespace hp;

namespace {

constexpr int kW = 400;
constexpr int kH = 300;

/// The overlay of frame 15 of simpleAnnotations painted on black.
QImage paint(const ui::OverlayOptions& options, int highlighted = -1)
{
    const auto annotations = test::simpleAnnotations(30);
    QImage image(kW, kH, QImage::Format_RGB32);
    image.fill(Qt::black);
    QPainter painter(&image);
    const QRectF rect(0, 0, kW, kH);
    ui::paintOverlay(painter, rect, rect, ui::overlayFor(*annotations, 15, highlighted), options);
    return image;
}

/// True when the pixel's colour is close to `colour` (anti-aliased edges blend a little).
bool near(QRgb pixel, const QColor& colour, int tolerance = 60)
{
    return std::abs(qRed(pixel) - colour.red()) + std::abs(qGreen(pixel) - colour.green()) +
               std::abs(qBlue(pixel) - colour.blue()) <=
           tolerance;
}

/// Whether a pixel of column `x`, rows [y - 6, y + 6], is near `colour`: the plain object box
/// is dashed, so a single probe may fall in a gap.
bool columnNear(const QImage& image, QPoint at, const QColor& colour)
{
    for (int dy = -6; dy <= 6; ++dy)
        if (near(image.pixel(at.x(), at.y() + dy), colour))
            return true;
    return false;
}

bool isBackground(QRgb pixel, QRgb background)
{
    return std::abs(qRed(pixel) - qRed(background)) + std::abs(qGreen(pixel) - qGreen(background)) +
               std::abs(qBlue(pixel) - qBlue(background)) <=
           12;
}

// Probe points (in a kW x kH image) on the edges of the boxes of simpleAnnotations, away
// from the tags: the left hand box's left edge (x 0.1), the object's right edge (x 0.55),
// the right hand's left edge (x 0.7, score 0.3), and a point on the hand -> object link.
const QPoint kHandEdge(int(0.1 * kW), int(0.7 * kH));
const QPoint kObjectEdge(int(0.55 * kW), int(0.7 * kH));
const QPoint kRightHandEdge(int(0.7 * kW), int(0.5 * kH));
const QPoint kLink(int(0.26 * kW), int(0.6 * kH));

} // namespace

class TestOverlay : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void layersPaintWhereTheBoxesAre_data()
    {
        QTest::addColumn<bool>("hands");
        QTest::addColumn<bool>("objects");
        QTest::addColumn<bool>("links");
        QTest::addColumn<bool>("trackIds");
        QTest::addColumn<double>("minScore");
        QTest::newRow("everything") << true << true << true << true << 0.2;
        QTest::newRow("hands only") << true << false << false << false << 0.2;
        QTest::newRow("objects without track ids") << false << true << false << false << 0.2;
        QTest::newRow("track ids without plain objects") << false << false << false << true << 0.2;
        QTest::newRow("links only") << false << false << true << false << 0.2;
        QTest::newRow("threshold hides the weak hand") << true << true << true << true << 0.5;
        QTest::newRow("threshold hides everything") << true << true << true << true << 0.95;
        QTest::newRow("nothing") << false << false << false << false << 0.0;
    }
    void layersPaintWhereTheBoxesAre()
    {
        QFETCH(bool, hands);
        QFETCH(bool, objects);
        QFETCH(bool, links);
        QFETCH(bool, trackIds);
        QFETCH(double, minScore);
        ui::OverlayOptions options{hands, objects, links, trackIds, minScore};
        const QImage image = paint(options);
        const QRgb black = qRgb(0, 0, 0);

        const bool handShown = hands && 0.9 >= minScore;
        QCOMPARE(near(image.pixel(kHandEdge), ui::sideColor(core::HandSide::Left)), handShown);
        QCOMPARE(isBackground(image.pixel(kHandEdge), black), !handShown);

        const bool weakHandShown = hands && 0.3 >= minScore;
        QCOMPARE(near(image.pixel(kRightHandEdge), ui::sideColor(core::HandSide::Right)),
                 weakHandShown);

        // A tracked object is drawn in the track colour when track ids are on, else in the
        // object colour.
        const bool objectShown = (objects || trackIds) && 0.8 >= minScore;
        const QColor objectColour = trackIds ? ui::trackColor() : ui::objectColor();
        QCOMPARE(isBackground(image.pixel(kObjectEdge), black), !objectShown);
        if (objectShown)
            QVERIFY(near(image.pixel(kObjectEdge), objectColour));

        const bool linkShown = links && 0.9 >= minScore && 0.8 >= minScore;
        QCOMPARE(isBackground(image.pixel(kLink), black), !linkShown);
    }

    void highlightedTrackIsEmphasised()
    {
        const ui::OverlayOptions options;
        const QImage plain = paint(options);
        const QImage highlighted = paint(options, 3);
        // Inside the object box: transparent normally, tinted when its track is highlighted.
        const QPoint inside(int(0.45 * kW), int(0.7 * kH));
        QVERIFY(isBackground(plain.pixel(inside), qRgb(0, 0, 0)));
        QVERIFY(!isBackground(highlighted.pixel(inside), qRgb(0, 0, 0)));
        QVERIFY(qRed(highlighted.pixel(inside)) > qGreen(highlighted.pixel(inside)));
    }

    void overlayForLooksUpTracks()
    {
        const auto annotations = test::simpleAnnotations(30);
        const ui::FrameOverlay early = ui::overlayFor(*annotations, 5, -1);
        QCOMPARE(int(early.detections.objects.size()), 0);
        QCOMPARE(int(early.detections.hands.size()), 1);
        const ui::FrameOverlay late = ui::overlayFor(*annotations, 25, 3);
        QCOMPARE(late.detections.frameNumber, 26);
        QCOMPARE(late.objectTrack, std::vector<int>{3});
        QCOMPARE(late.highlightedTrack, 3);
        QCOMPARE(annotations->trackOfObject(25, 0), 0);
        QCOMPARE(annotations->trackOfObject(25, 1), -1);
        QCOMPARE(annotations->trackOfObject(9, 0), -1);
    }

    void detectionsStoreIsCompactAndExact()
    {
        ui::VideoDetections d;
        core::FrameDetections f;
        f.hands.push_back(test::hand({0.125, 0.25, 0.5, 0.75}, core::HandSide::Right,
                                     core::HandState::StationaryObject, 0.5f, {-0.25, 0.5}));
        f.objects.push_back({{0.0, 0.5, 1.0, 1.0}, 0.25f});
        d.add(3, f);
        d.add(7, {});
        QCOMPARE(d.frameCount(), qint64(8));
        QCOMPARE(int(d.hands(2).size()), 0);
        const core::FrameDetections back = d.frame(3);
        QCOMPARE(back.hands.size(), std::size_t(1));
        QCOMPARE(back.hands[0], f.hands[0]);
        QCOMPARE(back.objects[0], f.objects[0]);
        QCOMPARE(back.frameNumber, 4);
        QVERIFY(d.frame(100).hands.empty());
        try {
            d.add(7, f);
            QFAIL("accepted a frame out of order");
        } catch (const core::InvalidArgument& e) {
            QVERIFY(QString::fromUtf8(e.what()).contains(QStringLiteral("not after frame 7")));
        }
        d.resize(20);
        QCOMPARE(d.frameCount(), qint64(20));
    }

    void playerTogglesChangeThePaintedFrame()
    {
        QTemporaryDir dir;
        const auto video = test::writeFlatVideo(test::path(dir, "grey.mp4"), 30);
        ui::VideoPlayer player(false);
        player.resize(700, 520);
        player.show();
        ui::VideoSource source;
        source.path = QString::fromStdString(video.string());
        player.openVideo(source, 15);
        QTRY_COMPARE_WITH_TIMEOUT(player.displayedFrame(), qint64(15), 10000);
        player.setAnnotations(test::simpleAnnotations(30));
        ui::VideoView* view = player.view();
        const QRectF frame = view->imageRect();
        QVERIFY(frame.width() > 100);
        const auto at = [&](double x, double y) {
            return QPoint(int(frame.left() + x * frame.width()),
                          int(frame.top() + y * frame.height()));
        };
        const QPoint handEdge = at(0.1, 0.7);
        const QPoint objectEdge = at(0.55, 0.7);
        const QPoint background = at(0.8, 0.9);
        const QImage before = view->grab().toImage();
        const QRgb grey = before.pixel(background);
        QVERIFY(qAbs(qRed(grey) - 128) < 12);
        QVERIFY(near(before.pixel(handEdge), ui::sideColor(core::HandSide::Left)));
        QVERIFY(near(before.pixel(objectEdge), ui::trackColor()));

        // Unchecking "Hands" in the legend removes the hand box, and only it.
        player.legend()->toggle(QStringLiteral("hands"))->setChecked(false);
        const QImage noHands = view->grab().toImage();
        QVERIFY(isBackground(noHands.pixel(handEdge), grey));
        QVERIFY(near(noHands.pixel(objectEdge), ui::trackColor()));

        // Unchecking "Track ids" turns the tracked box into a plain object box.
        player.legend()->toggle(QStringLiteral("tracks"))->setChecked(false);
        QVERIFY(columnNear(view->grab().toImage(), objectEdge, ui::objectColor()));

        // The threshold slider hides the object (score 0.8).
        player.legend()->thresholdSlider()->setValue(85);
        QVERIFY(isBackground(view->grab().toImage().pixel(objectEdge), grey));
        player.legend()->thresholdSlider()->setValue(20);
        player.legend()->toggle(QStringLiteral("hands"))->setChecked(true);
        QVERIFY(near(view->grab().toImage().pixel(handEdge), ui::sideColor(core::HandSide::Left)));
        QCOMPARE(player.legend()->options().minScore, 0.2);
    }
};

QTEST_MAIN(TestOverlay)
#include "tst_overlay.moc"
