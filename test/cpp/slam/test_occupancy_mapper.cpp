// The occupancy raster: hits occupied, the cells beams crossed free, the rest unknown; beams
// with no return clear only up to maxUrange; gmapping's occ_thresh as a hit share.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/localizer/testing/synthetic.hpp"
#include "coverage_nav/slam/occupancy_mapper.hpp"

using namespace coverage_nav::slam;
using coverage_nav::localizer::synthetic::makeRoom;
using coverage_nav::localizer::synthetic::simulateScan;

namespace {

int8_t cellAt(const OccupancyGridData& g, double x, double y) {
  const int ix = g.geometry.cellX(x), iy = g.geometry.cellY(y);
  return g.geometry.contains(ix, iy) ? g.data[g.geometry.index(ix, iy)] : int8_t{-2};
}

std::shared_ptr<const PreparedScan> prepared(const RangeScan& scan, double max_usable = 20.0) {
  auto p = std::make_shared<PreparedScan>();
  RangeLimits limits;
  limits.max_usable_range = max_usable;
  EXPECT_EQ(prepareScan(scan, limits, *p), "");
  return p;
}

}  // namespace

TEST(OccupancyMapper, OneScanInARoomIsTrinaryAndGrowsTheGrid) {
  const auto room = makeRoom(12.0, 10.0, 0.05);
  std::mt19937_64 rng(2);
  const Pose2D at{3.0, 2.0, 0.3};
  MapperParams params;
  params.xmin = params.ymin = 0.0;
  params.xmax = params.ymax = 5.0;  // smaller than the room: the data must grow it
  const OccupancyGridData g =
      buildOccupancyGrid({{at, prepared(simulateScan(room, at, 720, 35.0, 0.005, rng))}}, params);
  EXPECT_GE(g.geometry.width * g.geometry.resolution, 11.9);
  EXPECT_GE(g.geometry.height * g.geometry.resolution, 9.9);
  EXPECT_EQ(g.data.size(), static_cast<size_t>(g.geometry.width) * g.geometry.height);
  for (int8_t v : g.data) EXPECT_TRUE(v == -1 || v == 0 || v == 100);
  EXPECT_EQ(cellAt(g, 3.5, 2.0), 0);     // between the robot and the walls: free
  // makeRoom's walls fill the cells up to 0.25 m: their inner faces are the cells 0.2..0.25.
  EXPECT_EQ(cellAt(g, 0.225, 2.0), 100);  // the west wall
  EXPECT_EQ(cellAt(g, 6.0, 0.225), 100);  // the south wall
  EXPECT_EQ(cellAt(g, 6.0, 0.075), -1);   // inside the wall: never seen
}

TEST(OccupancyMapper, BeamsWithoutReturnClearOnlyUpToMaxUrange) {
  RangeScan s;
  s.angle_min = 0.0;
  s.angle_increment = 1.0;  // beams far apart: each one's cells are its own
  s.range_min = 0.3;
  s.range_max = 35.0;
  s.ranges = {std::numeric_limits<float>::infinity(), 2.0f};  // a return keeps the scan usable
  MapperParams params;
  const OccupancyGridData g = buildOccupancyGrid({{Pose2D{}, prepared(s, 8.0)}}, params);
  EXPECT_EQ(cellAt(g, 7.9, 0.01), 0);
  EXPECT_EQ(cellAt(g, 8.2, 0.01), -1);
  EXPECT_EQ(cellAt(g, 2.0 * std::cos(1.0), 2.0 * std::sin(1.0)), 100);
  EXPECT_EQ(cellAt(g, 1.0 * std::cos(1.0), 1.0 * std::sin(1.0)), 0);
}

TEST(OccupancyMapper, OccThreshIsTheShareOfBeamsThatEndInACell) {
  // Four keyframes look at a cell 2 m ahead: one sees a hit there, three see through it.
  RangeScan hit, through;
  hit.angle_min = through.angle_min = 0.0;
  hit.angle_increment = through.angle_increment = 0.1;
  hit.range_min = through.range_min = 0.3;
  hit.range_max = through.range_max = 35.0;
  hit.ranges = {2.02f};
  through.ranges = {4.02f};
  std::vector<MapKeyframe> k = {{Pose2D{}, prepared(hit)}};
  for (int i = 0; i < 3; ++i) k.push_back({Pose2D{}, prepared(through)});
  MapperParams params;
  params.occ_thresh = 0.2;  // 1 hit in 4: 25 % > 20 %: occupied
  EXPECT_EQ(cellAt(buildOccupancyGrid(k, params), 2.02, 0.0), 100);
  params.occ_thresh = 0.3;  // 25 % < 30 %: free
  EXPECT_EQ(cellAt(buildOccupancyGrid(k, params), 2.02, 0.0), 0);
}
