// Keep-out layer: cells outside the coverage polygon are lethal (and inflated), inside
// ones untouched; off without a polygon; bad polygons refused; a rolling window keeps the
// area fixed in the world while it moves.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "coverage_nav/navigation/keepout.hpp"
#include "panther_inflation.hpp"

using namespace coverage_nav::nav;

namespace {

// A concave (L-shaped) area inside a 10 x 10 m grid at 0.05 m.
const Polygon kL{{1.0, 1.0}, {8.0, 1.0}, {8.0, 4.0}, {4.0, 4.0}, {4.0, 8.5}, {1.0, 8.5}};

struct Scene {
  std::shared_ptr<ObstacleLayer> obs = std::make_shared<ObstacleLayer>(false);
  std::shared_ptr<KeepOutLayer> keep = std::make_shared<KeepOutLayer>();
  std::shared_ptr<InflationLayer> infl = std::make_shared<InflationLayer>(panther());
  LayeredCostmap lc;
  Scene(bool rolling, int n, double origin) : lc(rolling, false) {
    lc.addLayer(obs);
    lc.addLayer(keep);
    lc.addLayer(infl);
    lc.resize(n, n, 0.05, origin, origin);
  }
};

}  // namespace

TEST(KeepOut, CellsOutsideThePolygonAreLethalInsideUntouched) {
  Scene s(false, 200, 0.0);
  ASSERT_TRUE(s.keep->setArea(kL));
  s.lc.update(0, 0);
  const Costmap2D& cm = s.lc.costmap();
  int lethal = 0, wrong = 0;
  for (int y = 0; y < cm.sizeY(); ++y) {
    for (int x = 0; x < cm.sizeX(); ++x) {
      double wx, wy;
      cm.mapToWorld(x, y, wx, wy);
      const bool outside = !insidePolygon(kL, wx, wy);
      lethal += cm.cost(x, y) == kLethal;
      wrong += outside != (cm.cost(x, y) == kLethal);
    }
  }
  EXPECT_EQ(wrong, 0);
  // Area outside the L: 100 m^2 - (7 x 3 + 3 x 4.5) = 65.5 m^2 = 26200 cells.
  EXPECT_NEAR(lethal, 26200, 200);
  // Inflation keeps the footprint inside: within 0.42 m of the edge the cost is inscribed,
  // at 0.7 m it follows the formula, in the middle of the wide part it is free.
  EXPECT_EQ(cm.worldCost(2.5, 1.2), kInscribed);
  EXPECT_EQ(cm.worldCost(3.0, 8.3), kInscribed);     // under the top edge
  EXPECT_EQ(cm.worldCost(3.8, 6.0), kInscribed);     // left of the inner (concave) edge
  // Cell centre y = 1.725, nearest lethal cell centre y = 0.975: d = 0.75 m.
  const int expected = static_cast<int>(252.0 * std::exp(-3.0 * (0.75 - 0.42)));
  EXPECT_EQ(cm.worldCost(2.5, 1.7), expected);
  EXPECT_EQ(cm.worldCost(2.5, 2.5), kFreeSpace);
  EXPECT_EQ(cm.worldCost(6.0, 7.0), kLethal);        // the notch of the L
}

TEST(KeepOut, OffWithoutAreaAndClearingRemovesIt) {
  Scene s(false, 200, 0.0);
  s.lc.update(0, 0);
  for (uint8_t c : s.lc.costmap().data()) ASSERT_EQ(c, kFreeSpace);
  ASSERT_TRUE(s.keep->setArea(kL));
  s.lc.update(0, 0);
  EXPECT_EQ(s.lc.costmap().worldCost(9.0, 9.0), kLethal);
  s.keep->clearArea();
  s.lc.update(0, 0);
  for (uint8_t c : s.lc.costmap().data()) ASSERT_EQ(c, kFreeSpace);
  // Clear costmaps (reset) keeps the area: it is not sensor data.
  ASSERT_TRUE(s.keep->setArea(kL));
  s.lc.resetLayers();
  s.lc.update(0, 0);
  EXPECT_EQ(s.lc.costmap().worldCost(9.0, 9.0), kLethal);
}

TEST(KeepOut, UnchangedAreaRepaintsNothing) {
  Scene s(false, 200, 0.0);
  ASSERT_TRUE(s.keep->setArea(kL));
  s.lc.update(0, 0);
  Polygon nudged = kL;
  nudged[0].x += 5e-5;  // below the tolerance: the same area
  ASSERT_TRUE(s.keep->setArea(nudged));
  s.lc.update(0, 0);
  EXPECT_TRUE(s.lc.lastBounds().empty());
  nudged[0] = {0.5, 0.5};  // a real move: repainted
  ASSERT_TRUE(s.keep->setArea(nudged));
  s.lc.update(0, 0);
  EXPECT_FALSE(s.lc.lastBounds().empty());
  EXPECT_NE(s.lc.costmap().worldCost(0.9, 0.95), kLethal);
  EXPECT_EQ(s.lc.costmap().worldCost(0.9, 0.45), kLethal);
}

TEST(KeepOut, BadPolygonsAreRefusedWithReasonAndThePreviousAreaKept) {
  KeepOutLayer k;
  std::string why;
  EXPECT_FALSE(k.setArea({{0, 0}, {1, 0}}, &why));
  EXPECT_NE(why.find("at least 3"), std::string::npos) << why;
  EXPECT_FALSE(k.active());
  ASSERT_TRUE(k.setArea(kL));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(k.setArea({{0, 0}, {1, nan}, {1, 1}}, &why));
  EXPECT_NE(why.find("vertex 1"), std::string::npos) << why;
  EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  EXPECT_FALSE(k.setArea({{0, 0}, {1, 1}, {2, 2}}, &why));
  EXPECT_NE(why.find("zero area"), std::string::npos) << why;
  ASSERT_EQ(k.area().size(), kL.size());
  EXPECT_DOUBLE_EQ(k.area()[1].x, 8.0);
}

TEST(KeepOut, RollingWindowKeepsTheAreaFixedInTheWorld) {
  // A local 6 x 6 m window in the frame of the area, sliding along the bottom of the L.
  Scene s(true, 120, 0.0);
  ASSERT_TRUE(s.keep->setArea(kL));
  for (double rx = 2.0; rx <= 7.0; rx += 0.35) {
    s.lc.update(rx, 2.0);
    const Costmap2D& cm = s.lc.costmap();
    ASSERT_NEAR(cm.originX(), rx - 3.0, 0.051);
    int wrong = 0;
    for (int y = 0; y < cm.sizeY(); ++y) {
      for (int x = 0; x < cm.sizeX(); ++x) {
        double wx, wy;
        cm.mapToWorld(x, y, wx, wy);
        wrong += !insidePolygon(kL, wx, wy) != (cm.cost(x, y) == kLethal);
      }
    }
    EXPECT_EQ(wrong, 0) << "robot at x = " << rx;
    EXPECT_EQ(cm.worldCost(rx, 0.9), kLethal);       // below the bottom edge
    EXPECT_EQ(cm.worldCost(rx, 2.5), kFreeSpace);    // 1.5 m inside
  }
}

TEST(KeepOut, GoalCheckUsesTheDistanceToTheEdge) {
  EXPECT_NEAR(signedDistanceInside(kL, 2.0, 2.0), 1.0, 1e-9);
  EXPECT_NEAR(signedDistanceInside(kL, 3.5, 6.0), 0.5, 1e-9);    // 0.5 m left of the inner edge
  EXPECT_NEAR(signedDistanceInside(kL, 6.0, 6.0), -2.0, 1e-9);   // in the notch, 2 m from (6, 4)
  EXPECT_NEAR(signedDistanceInside(kL, 9.0, 5.0), -std::hypot(1.0, 1.0), 1e-9);
  KeepOutLayer k;
  EXPECT_FALSE(k.blocks(6.0, 6.0, 0.4)) << "off: blocks nothing";
  ASSERT_TRUE(k.setArea(kL));
  EXPECT_TRUE(k.blocks(6.0, 6.0, 0.4));
  EXPECT_TRUE(k.blocks(3.7, 6.0, 0.42));   // inside, but the footprint would cross the edge
  EXPECT_FALSE(k.blocks(3.5, 6.0, 0.42));
}
