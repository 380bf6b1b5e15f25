// Costmap cores: footprint parsing, inflation against the formula, obstacle marking and
// clearing, rolling windows, bounded updates equal to full ones.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/layers.hpp"
#include "panther_inflation.hpp"

using namespace coverage_nav::nav;

namespace {

struct Stack {
  std::shared_ptr<StaticLayer> stat = std::make_shared<StaticLayer>(StaticLayerParams{});
  std::shared_ptr<ObstacleLayer> obs = std::make_shared<ObstacleLayer>(false);
  std::shared_ptr<InflationLayer> infl = std::make_shared<InflationLayer>(panther(0.40));
  LayeredCostmap lc{false, false};
  Stack(int n, double res) {
    lc.addLayer(stat);
    lc.addLayer(obs);
    lc.addLayer(infl);
    lc.resize(n, n, res, 0.0, 0.0);
  }
};

}  // namespace

TEST(Footprint, ParsesPantherAndGivesRadii) {
  Polygon fp;
  std::string err;
  ASSERT_TRUE(parseFootprint("[[0.40, 0.42], [-0.40, 0.42], [-0.40, -0.42], [0.40, -0.42]]", fp, err)) << err;
  ASSERT_EQ(fp.size(), 4u);
  EXPECT_NEAR(inscribedRadius(fp), 0.40, 1e-9);
  EXPECT_NEAR(circumscribedRadius(fp), std::hypot(0.40, 0.42), 1e-9);
  const Polygon padded = padFootprint(fp, 0.05);
  EXPECT_NEAR(inscribedRadius(padded), 0.45, 1e-9);
}

TEST(Footprint, RefusesMalformedTextWithReason) {
  Polygon fp;
  std::string err;
  EXPECT_FALSE(parseFootprint("[[0.4, 0.4], [0.4]]", fp, err));
  EXPECT_NE(err.find("','"), std::string::npos) << err;
  EXPECT_FALSE(parseFootprint("[[0.4, 0.4], [-0.4, 0.4]]", fp, err));
  EXPECT_NE(err.find("at least 3"), std::string::npos) << err;
  EXPECT_FALSE(parseFootprint("0.4, 0.4", fp, err));
  EXPECT_FALSE(parseFootprint("[[a, 1], [1, 2], [3, 4]]", fp, err));
  EXPECT_FALSE(parseFootprint("[[1, 1], [1, 2], [3, 4]] x", fp, err));
}

TEST(Inflation, CostsFollowTheFormula) {
  Stack s(100, 0.05);
  std::vector<int8_t> occ(100 * 100, 0);
  occ[50 * 100 + 50] = 100;
  s.stat->setMap(100, 100, 0.05, 0.0, 0.0, occ);
  s.lc.update(0, 0);
  const Costmap2D& cm = s.lc.costmap();
  const InflationParams p = panther(0.40);
  EXPECT_EQ(cm.cost(50, 50), kLethal);
  for (int dx = 1; dx < 30; ++dx) {
    const double d = dx * 0.05;
    int expected;
    if (d <= p.inscribed_radius) expected = kInscribed;
    else if (d > p.inflation_radius) expected = 0;
    else expected = static_cast<int>(252.0 * std::exp(-p.cost_scaling_factor * (d - p.inscribed_radius)));
    EXPECT_EQ(cm.cost(50 + dx, 50), expected) << "d=" << d;
    EXPECT_EQ(cm.cost(50, 50 - dx), expected) << "d=" << d;
  }
  // Diagonal distance uses the Euclidean metric.
  const double dd = std::hypot(10, 10) * 0.05;
  EXPECT_EQ(cm.cost(60, 60), static_cast<int>(252.0 * std::exp(-3.0 * (dd - 0.40))));
}

TEST(Inflation, ShouldNotCreateUnknownsAndKeepsUnknownBelowInscribed) {
  auto stat = std::make_shared<StaticLayer>(StaticLayerParams{});
  auto infl = std::make_shared<InflationLayer>(panther(0.40));
  LayeredCostmap lc(false, true);
  lc.addLayer(stat);
  lc.addLayer(infl);
  lc.resize(60, 60, 0.05, 0, 0);
  std::vector<int8_t> occ(60 * 60, 0);
  for (int x = 0; x < 60; ++x) occ[36 * 60 + x] = -1;  // an unknown row 0.30 m away
  occ[30 * 60 + 30] = 100;
  stat->setMap(60, 60, 0.05, 0, 0, occ);
  lc.update(0, 0);
  const Costmap2D& cm = lc.costmap();
  int unknown = 0;
  for (auto c : cm.data()) unknown += c == kNoInformation;
  // Cells of the row within the inscribed radius (|dx| <= 5) become 253, the rest stay unknown.
  EXPECT_EQ(unknown, 60 - 11);
  EXPECT_EQ(cm.cost(30, 36), kInscribed);
  EXPECT_EQ(cm.cost(36, 36), kNoInformation);  // 0.42 m: an inflated cost < 253 leaves it unknown
  EXPECT_EQ(cm.cost(30, 37), kInscribed);      // known cells next to it are inflated as usual
}

// Brute force: every cell against every lethal cell (what the old kernel stamping did).
std::vector<uint8_t> bruteForceInflation(const Costmap2D& painted, const InflationLayer& infl) {
  const int nx = painted.sizeX(), ny = painted.sizeY();
  const double res = painted.resolution();
  const uint8_t floor = infl.params().inflate_unknown ? 1 : kInscribed;
  std::vector<std::pair<int, int>> lethal;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (painted.cost(x, y) == kLethal) lethal.push_back({x, y});
  std::vector<uint8_t> out = painted.data();
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      double best = 1e9;
      for (const auto& l : lethal) best = std::min(best, std::hypot(l.first - x, l.second - y) * res);
      const uint8_t c = lethal.empty() ? 0 : infl.costAt(best);
      uint8_t& cell = out[y * nx + x];
      if (cell == kNoInformation) {
        if (c >= floor) cell = c;
      } else if (cell < c) {
        cell = c;
      }
    }
  }
  return out;
}

TEST(Inflation, DistanceTransformEqualsBruteForceOnRandomScenes) {
  std::mt19937 rng(11);
  const double resolutions[] = {0.05, 0.1, 0.03};
  const double radii[] = {1.0, 0.55, 0.37};
  int scenes = 0;
  for (double res : resolutions) {
    for (double radius : radii) {
      for (bool inflate_unknown : {false, true}) {
        InflationParams p = panther(0.40);
        p.inflation_radius = radius;
        p.inscribed_radius = std::min(0.40, radius * 0.6);
        p.inflate_unknown = inflate_unknown;
        auto stat = std::make_shared<StaticLayer>(StaticLayerParams{});
        auto infl = std::make_shared<InflationLayer>(p);
        auto plain = std::make_shared<StaticLayer>(StaticLayerParams{});
        LayeredCostmap lc(false, true), raw(false, true);
        lc.addLayer(stat);
        lc.addLayer(infl);
        raw.addLayer(plain);
        const int nx = 70, ny = 55;
        lc.resize(nx, ny, res, 0, 0);
        raw.resize(nx, ny, res, 0, 0);
        std::vector<int8_t> occ(nx * ny, 0);
        std::uniform_int_distribution<int> cell(0, nx * ny - 1), kind(0, 9);
        for (int k = 0; k < 25; ++k) occ[cell(rng)] = 100;               // scattered obstacles
        for (int x = 5; x < 40; ++x) occ[20 * nx + x] = 100;             // a wall
        for (int k = 0; k < 300; ++k) if (kind(rng) < 6) occ[cell(rng)] = -1;  // unknown cells
        stat->setMap(nx, ny, res, 0, 0, occ);
        plain->setMap(nx, ny, res, 0, 0, occ);
        lc.update(0, 0);
        raw.update(0, 0);
        const std::vector<uint8_t> expected = bruteForceInflation(raw.costmap(), *infl);
        int differ = 0;
        for (size_t i = 0; i < expected.size(); ++i) differ += expected[i] != lc.costmap().data()[i];
        EXPECT_EQ(differ, 0) << "res " << res << " radius " << radius << " inflate_unknown " << inflate_unknown;
        ++scenes;
      }
    }
  }
  EXPECT_EQ(scenes, 18);
}

TEST(ObstacleLayer, RepeatedScanRepaintsNothingAndChangesStayLocal) {
  Stack s(200, 0.05);
  Observation o;
  o.origin = {5.0, 5.0};
  o.obstacle_range = 4.0;
  o.raytrace_range = 4.5;
  for (int k = 0; k < 90; ++k) {
    const double a = 2 * M_PI * k / 90;
    o.hits.push_back({5.0 + 3.0 * std::cos(a), 5.0 + 3.0 * std::sin(a)});
  }
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  s.obs->addObservation(o);
  s.lc.update(0, 0);  // the first update after resize paints everything; this one is bounded
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  EXPECT_TRUE(s.lc.lastBounds().empty()) << "the same scan again changes no cell";
  // One return moves: only its neighbourhood (two cells + the 1.0 m inflation margin) is repainted.
  o.hits[0] = {8.5, 5.0};
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  const CellBounds& b = s.lc.lastBounds();
  ASSERT_FALSE(b.empty());
  EXPECT_LE(b.x1 - b.x0, 2 * 20 + 12);
  EXPECT_LE(b.y1 - b.y0, 2 * 20 + 2);
}

TEST(ObstacleLayer, MarksReturnsAndRaytraceClears) {
  Stack s(100, 0.05);
  Observation o;
  o.origin = {1.0, 2.5};
  o.hits = {{4.0, 2.5}};
  o.obstacle_range = 4.0;
  o.raytrace_range = 5.0;
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  EXPECT_EQ(s.lc.costmap().worldCost(4.0, 2.5), kLethal);
  // A longer ray along the same line clears it (the obstacle moved away).
  o.hits = {{4.9, 2.5}};
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  EXPECT_EQ(s.obs->grid().worldCost(4.0, 2.5), kFreeSpace);
  EXPECT_EQ(s.lc.costmap().worldCost(4.9, 2.5), kLethal);
  EXPECT_LT(s.lc.costmap().worldCost(3.0, 2.5), kInscribed);
}

TEST(ObstacleLayer, IgnoresReturnsBeyondObstacleRangeAndFreeRaysClear) {
  Stack s(100, 0.05);
  Observation o;
  o.origin = {0.5, 0.5};
  o.hits = {{3.9, 0.5}};
  o.obstacle_range = 3.0;
  s.obs->addObservation(o);
  s.lc.update(0, 0);
  EXPECT_EQ(s.lc.costmap().worldCost(3.9, 0.5), 0);
  Observation mark = o;
  mark.hits = {{2.0, 2.0}};
  s.obs->addObservation(mark);
  s.lc.update(0, 0);
  ASSERT_EQ(s.lc.costmap().worldCost(2.0, 2.0), kLethal);
  Observation clear = o;
  clear.hits.clear();
  clear.free_ends = {{4.0, 4.0}};  // inf_is_valid ray through (2, 2)
  s.obs->addObservation(clear);
  s.lc.update(0, 0);
  EXPECT_EQ(s.lc.costmap().worldCost(2.0, 2.0), 0);
}

TEST(LayeredCostmap, RollingWindowKeepsObstaclesInPlace) {
  auto obs = std::make_shared<ObstacleLayer>(false);
  auto infl = std::make_shared<InflationLayer>(panther(0.40));
  LayeredCostmap lc(true, false);
  lc.addLayer(obs);
  lc.addLayer(infl);
  lc.resize(120, 120, 0.05, -3.0, -3.0);
  lc.update(0.0, 0.0);
  Observation o;
  o.origin = {0.0, 0.0};
  o.hits = {{2.02, 1.02}};
  obs->addObservation(o);
  lc.update(0.0, 0.0);
  ASSERT_EQ(lc.costmap().worldCost(2.02, 1.02), kLethal);
  lc.update(1.3, 0.7);  // the robot moved: the window follows
  EXPECT_NEAR(lc.costmap().originX(), 1.3 - 3.0, 0.051);
  EXPECT_EQ(lc.costmap().worldCost(2.02, 1.02), kLethal);
  EXPECT_EQ(lc.costmap().worldCost(0.5, 1.02), 0);
}

TEST(LayeredCostmap, BoundedUpdateEqualsFullRecompute) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.5, 9.5);
  Stack a(200, 0.05);
  std::vector<int8_t> occ(200 * 200, 0);
  for (int k = 0; k < 30; ++k) occ[static_cast<int>(u(rng) * 20) * 200 + static_cast<int>(u(rng) * 20)] = 100;
  a.stat->setMap(200, 200, 0.05, 0, 0, occ);
  a.lc.update(0, 0);
  for (int k = 0; k < 10; ++k) {
    Observation o;
    o.origin = {5.0, 5.0};
    o.obstacle_range = 3.0;
    o.raytrace_range = 3.5;
    for (int j = 0; j < 20; ++j) o.hits.push_back({u(rng), u(rng)});
    a.obs->addObservation(o);
    a.lc.update(0, 0);  // bounded
  }
  const CellBounds& last = a.lc.lastBounds();
  EXPECT_LT((last.x1 - last.x0) * (last.y1 - last.y0), 200 * 200) << "the update was bounded";
  const std::vector<uint8_t> bounded = a.lc.costmap().data();
  a.infl->reset();  // forces a repaint of everything
  a.lc.update(0, 0);
  EXPECT_EQ(bounded, a.lc.costmap().data());
}

TEST(Costmap, OccupancyTranslationMatchesCostmap2d) {
  EXPECT_EQ(costToOccupancy(kLethal), 100);
  EXPECT_EQ(costToOccupancy(kInscribed), 99);
  EXPECT_EQ(costToOccupancy(kNoInformation), -1);
  EXPECT_EQ(costToOccupancy(0), 0);
  EXPECT_EQ(costToOccupancy(252), 98);
  EXPECT_EQ(costToOccupancy(1), 1);
}
