// The correlative scan matcher: recovers known offsets to sub-centimetre accuracy, scores
// the true pose high and a wrong place low, and its branch and bound finds exactly what an
// exhaustive search of the same lattice finds.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/localizer/testing/synthetic.hpp"
#include "coverage_nav/slam/scan_matcher.hpp"
#include "coverage_nav/slam/scan_preparation.hpp"

using namespace coverage_nav::slam;
using coverage_nav::localizer::synthetic::GridMap;
using coverage_nav::localizer::synthetic::makeCorridor;
using coverage_nav::localizer::synthetic::makeRoom;
using coverage_nav::localizer::synthetic::simulateScan;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<Point2> scanPoints(const GridMap& map, const Pose2D& at, std::mt19937_64& rng) {
  PreparedScan scan;
  EXPECT_EQ(prepareScan(simulateScan(map, at, 360, 35.0, 0.015, rng), RangeLimits{}, scan), "");
  return scan.points;
}

std::vector<Point2> inMap(const std::vector<Point2>& points, const Pose2D& at) {
  std::vector<Point2> out;
  for (const Point2& p : points) out.push_back(transformPoint(at, p));
  return out;
}

struct RoomCase : ::testing::Test {
  GridMap room = makeRoom(12.0, 10.0, 0.05);
  std::mt19937_64 rng{7};
  Pose2D truth{6.0, 5.0, 0.4};  // it and the submap poses behind it clear of the boxes
};

}  // namespace

TEST_F(RoomCase, RecoversAKnownOffsetAgainstAKeyframe) {
  const ScanMatcher matcher(inMap(scanPoints(room, truth, rng), truth), 0.05, 0.1, 0.4);
  const std::vector<Point2> scan = scanPoints(room, truth, rng);  // same place, new noise
  const Pose2D prior{truth.x + 0.3, truth.y + 0.2, truth.yaw + 5.0 * kDeg};
  const MatchResult m = matcher.match(scan, prior, SearchWindow{});
  ASSERT_TRUE(m.found);
  EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.01);
  EXPECT_LT(std::fabs(angleDiff(m.pose.yaw, truth.yaw)), 0.5 * kDeg);
  EXPECT_GT(m.response, 0.8);
}

TEST_F(RoomCase, RecoversAKnownOffsetAgainstASubmapSeenFromElsewhere) {
  std::vector<Point2> submap;
  for (int k = 1; k <= 5; ++k) {  // keyframes behind the robot, as the SLAM front end has
    const Pose2D at{truth.x - 0.25 * k, truth.y - 0.1 * k, truth.yaw - 0.05 * k};
    const std::vector<Point2> pts = inMap(scanPoints(room, at, rng), at);
    submap.insert(submap.end(), pts.begin(), pts.end());
  }
  const ScanMatcher matcher(submap, 0.05, 0.1, 0.4);
  const std::vector<Point2> scan = scanPoints(room, truth, rng);
  for (const Pose2D& error : {Pose2D{0.3, 0.2, 5.0 * kDeg}, Pose2D{-0.27, 0.31, -4.0 * kDeg},
                              Pose2D{0.013, -0.021, 0.3 * kDeg}}) {
    const Pose2D prior{truth.x + error.x, truth.y + error.y, truth.yaw + error.yaw};
    const MatchResult m = matcher.match(scan, prior, SearchWindow{});
    ASSERT_TRUE(m.found);
    EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.01);
    EXPECT_LT(std::fabs(angleDiff(m.pose.yaw, truth.yaw)), 0.5 * kDeg);
  }
}

TEST_F(RoomCase, ResponseIsHighAtTheTruePoseAndLowAtAWrongPlace) {
  const ScanMatcher matcher(inMap(scanPoints(room, truth, rng), truth), 0.05, 0.1, 0.4);
  const std::vector<Point2> scan = scanPoints(room, truth, rng);
  EXPECT_GT(matcher.response(scan, truth), 0.8);
  EXPECT_LT(matcher.response(scan, Pose2D{8.0, 6.5, -1.2}), 0.3);
  EXPECT_LT(matcher.response(scan, Pose2D{truth.x + 0.5, truth.y - 0.5, truth.yaw}), 0.3);
  // A scan taken at another place finds nothing convincing in a window round this one.
  const std::vector<Point2> elsewhere = scanPoints(room, Pose2D{9.0, 7.5, 2.0}, rng);
  EXPECT_FALSE(matcher.match(elsewhere, truth, SearchWindow{}, 0.6).found);
}

TEST_F(RoomCase, BranchAndBoundFindsTheExhaustiveSearchsOptimum) {
  const ScanMatcher matcher(inMap(scanPoints(room, truth, rng), truth), 0.05, 0.1, 0.3);
  const LikelihoodGrid& grid = matcher.grid();
  int depth = 0;
  while ((1 << depth) < 2 * 6 + 1) ++depth;
  const PrecomputedGrids pooled(grid, depth);
  const std::vector<Point2> scan = scanPoints(room, truth, rng);
  const Pose2D prior{truth.x + 0.17, truth.y - 0.12, truth.yaw + 0.03};
  SearchWindow w;
  w.linear = 0.3;
  w.angular = 0.06;
  w.angle_step_min = w.angle_step_max = 0.01;
  const DiscreteMatch bb = branchAndBound(grid, pooled, scan, prior, w, 0.0);
  ASSERT_TRUE(bb.found);
  // Every lattice pose, scored the way the leaves are: nearest-cell quantised values.
  double best = -1.0;
  for (int a = -6; a <= 6; ++a)
    for (int y = -6; y <= 6; ++y)
      for (int x = -6; x <= 6; ++x) {
        const Pose2D at{prior.x + x * 0.05, prior.y + y * 0.05, prior.yaw + a * 0.01};
        double s = 0.0;
        for (const Point2& p : scan) {
          const Point2 q = transformPoint(at, p);
          s += pooled.at(0, grid.cellX(q.x), grid.cellY(q.y));
        }
        best = std::max(best, s / (255.0 * scan.size()));
      }
  EXPECT_NEAR(bb.score, best, 1e-9);
}

TEST(ScanMatcherCovariance, IsLargerAlongAFeaturelessCorridorThanAcrossIt) {
  const GridMap corridor = makeCorridor(40.0, 3.0, 0.05);
  std::mt19937_64 rng(3);
  const Pose2D truth{28.7, 2.5, 0.0};  // 4.5 m from the nearest recesses, out of reach
  RangeLimits limits;
  limits.max_usable_range = 3.0;
  PreparedScan ref, cur;
  ASSERT_EQ(prepareScan(simulateScan(corridor, truth, 360, 35.0, 0.015, rng), limits, ref), "");
  ASSERT_EQ(prepareScan(simulateScan(corridor, truth, 360, 35.0, 0.015, rng), limits, cur), "");
  const ScanMatcher matcher(inMap(ref.points, truth), 0.05, 0.1, 0.4);
  const MatchResult m = matcher.match(cur.points, truth, SearchWindow{});
  ASSERT_TRUE(m.found);
  EXPECT_LT(std::fabs(m.pose.y - truth.y), 0.01);  // across: well determined
  EXPECT_GT(m.covariance(0, 0), 25.0 * m.covariance(1, 1));
}

TEST(ScanMatcherEdges, EmptyInputsFindNothing) {
  const ScanMatcher empty({}, 0.05, 0.1, 0.4);
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(empty.match({{1.0, 0.0}}, Pose2D{}, SearchWindow{}).found);
  const ScanMatcher one({{1.0, 0.0}, {1.0, 0.1}}, 0.05, 0.1, 0.4);
  EXPECT_FALSE(one.match({}, Pose2D{}, SearchWindow{}).found);
}
