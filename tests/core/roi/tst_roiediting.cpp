// SPDX-License-Identifier: GPL-3.0-or-later
// The editing geometry behind the ROI canvas tools: picking, snapping, vertex insert/delete.
#include "core/roi/roiediting.h"

#include "testsupport.h"

using namespace hp;
using core::RoiRegion;
using core::RoiShape;
using core::Vec2;

namespace {

std::vector<RoiRegion> frame()
{
    return {
        {RoiShape::Polygon, 1, "", 25, false, {{0, 0}, {100, 0}, {100, 100}, {0, 100}}},
        {RoiShape::Polyline, 2, "", 20, false, {{200, 50}, {300, 50}}},
        {RoiShape::Polygon, 3, "", 25, false, {{50, 50}, {150, 50}, {150, 150}}},
    };
}

} // namespace

class TestRoiEditing : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void picksTopmostRegion_data()
    {
        QTest::addColumn<double>("x");
        QTest::addColumn<double>("y");
        QTest::addColumn<int>("region");
        QTest::newRow("inside the square only") << 10.0 << 10.0 << 0;
        QTest::newRow("overlap: the later polygon") << 90.0 << 60.0 << 2;
        QTest::newRow("on the strip") << 250.0 << 58.0 << 1;
        QTest::newRow("beside the strip") << 250.0 << 61.0 << -1;
        QTest::newRow("nowhere") << 400.0 << 400.0 << -1;
    }
    void picksTopmostRegion()
    {
        QFETCH(double, x);
        QFETCH(double, y);
        QFETCH(int, region);
        const auto regions = frame();
        const auto hit = core::regionAt(regions, {x, y});
        QCOMPARE(hit ? int(*hit) : -1, region);
    }

    void findsVerticesAndEdges()
    {
        const auto regions = frame();
        const auto v = core::nearestVertex(regions, {103, 2}, 8);
        QVERIFY(v);
        QCOMPARE(v->region, std::size_t(0));
        QCOMPARE(v->vertex, std::size_t(1));
        QVERIFY(!core::nearestVertex(regions, {120, 20}, 8));
        // The closing edge of the square (vertex 3 -> 0) counts; the strip has one edge.
        const auto e = core::nearestEdge(regions, {-3, 40}, 5);
        QVERIFY(e);
        QCOMPARE(e->edge, std::size_t(3));
        QCOMPARE(e->point, (Vec2{0, 40}));
        const auto s = core::nearestEdge(regions, {250, 52}, 5);
        QVERIFY(s);
        QCOMPARE(s->region, std::size_t(1));
        QCOMPARE(s->edge, std::size_t(0));
    }

    void snapsToOtherRegionsOnly()
    {
        const auto regions = frame();
        QCOMPARE(core::snapToVertex(regions, {148, 48}, 6), (Vec2{150, 50}));
        QCOMPARE(core::snapToVertex(regions, {148, 48}, 6, std::size_t(2)), (Vec2{148, 48}));
        QCOMPARE(core::snapToVertex(regions, {130, 30}, 6), (Vec2{130, 30}));
    }

    void insertsAndRemovesVertices()
    {
        const RoiRegion square = frame()[0];
        const RoiRegion five = core::insertVertex(square, 3, {0, 50});
        QCOMPARE(five.points.size(), std::size_t(5));
        QCOMPARE(five.points[4], (Vec2{0, 50}));
        const auto four = core::removeVertex(five, 4);
        QVERIFY(four);
        QVERIFY(*four == square);
        const RoiRegion triangle = frame()[2];
        QVERIFY(!core::removeVertex(triangle, 0)); // would leave 2 points
        const auto dot = core::removeVertex(frame()[1], 0);
        QVERIFY(dot);
        QCOMPARE(dot->points.size(), std::size_t(1));
        QVERIFY(!core::removeVertex(*dot, 0));
    }
};

QTEST_GUILESS_MAIN(TestRoiEditing)
#include "tst_roiediting.moc"
