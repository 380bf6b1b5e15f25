// Unit tests of the virtual walls: polygon checks, analytic ranges, points along the edges.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "coverage_nav/virtual_boundary.h"

using namespace coverage_nav;

namespace {

const float kInfF = std::numeric_limits<float>::infinity();

Polygon2 square(double h) { return {{-h, -h}, {h, -h}, {h, h}, {-h, h}}; }

// Distance from an inside point to the square [-h, h]^2 along direction phi.
double insideDistance(double h, double x, double y, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(c) > 1e-12) t = std::min(t, ((c > 0 ? h : -h) - x) / c);
  if (std::abs(s) > 1e-12) t = std::min(t, ((s > 0 ? h : -h) - y) / s);
  return t;
}

VirtualBoundary boundary(Polygon2 poly) {
  std::string why;
  EXPECT_TRUE(validatePolygon(poly, why)) << why;
  VirtualBoundary vb;
  vb.setPolygon(poly);
  return vb;
}

}  // namespace

TEST(PolygonCheck, RefusesFewVerticesSelfIntersectionAndZeroArea) {
  std::string why;
  Polygon2 two = {{0, 0}, {1, 0}};
  EXPECT_FALSE(validatePolygon(two, why));
  EXPECT_NE(why.find("3"), std::string::npos);
  Polygon2 bowtie = {{0, 0}, {4, 3}, {4, 0}, {0, 1}};  // crossing edges, non-zero area
  EXPECT_FALSE(validatePolygon(bowtie, why));
  EXPECT_NE(why.find("intersect"), std::string::npos);
  Polygon2 flat = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_FALSE(validatePolygon(flat, why));
  Polygon2 nan = {{0, 0}, {1, 0}, {std::nan(""), 1}};
  EXPECT_FALSE(validatePolygon(nan, why));
}

TEST(PolygonCheck, AcceptsAClosedRingAndAConcavePolygon) {
  std::string why;
  Polygon2 closed = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}};
  EXPECT_TRUE(validatePolygon(closed, why)) << why;
  EXPECT_EQ(closed.size(), 4u);
  Polygon2 ell = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_TRUE(validatePolygon(ell, why)) << why;
}

TEST(VirtualBoundary, SquareAreaGivesAnalyticRangesWithin1cm) {
  const VirtualBoundary vb = boundary(square(5.0));
  ScanParams sp;
  const Pose2 robot{1.0, 2.0, 0.3};
  std::vector<float> ranges(sp.size(), kInfF);
  vb.boundScan(sp, robot, ranges);
  for (int i = 0; i < sp.size(); ++i) {
    const double phi = robot.yaw + sp.angle_min + i * sp.angle_increment;
    EXPECT_NEAR(ranges[i], insideDistance(5.0, robot.x, robot.y, phi), 0.01) << i;
  }
}

TEST(VirtualBoundary, KeepsTheNearerMeasuredReturnAndReplacesNan) {
  const VirtualBoundary vb = boundary(square(5.0));
  ScanParams sp;
  std::vector<float> ranges(sp.size(), kInfF);
  ranges[180] = 2.0f;  // an obstacle straight ahead, nearer than the wall at 5 m
  ranges[0] = 9.0f;    // a return beyond the wall (the wall hides it)
  ranges[90] = std::numeric_limits<float>::quiet_NaN();
  vb.boundScan(sp, Pose2{}, ranges);
  EXPECT_FLOAT_EQ(ranges[180], 2.0f);
  EXPECT_NEAR(ranges[0], 5.0, 0.01);
  EXPECT_NEAR(ranges[90], 5.0, 0.01);  // bin 90 looks along -y
}

TEST(VirtualBoundary, KeepsATooCloseBinTooClose) {
  // -inf (REP-117: too close, an obstacle in the body filter's padding) is nearer than any
  // wall: the wall must not replace it, or the costmap clears the ray through the obstacle.
  const VirtualBoundary vb = boundary(square(5.0));
  ScanParams sp;
  std::vector<float> ranges(sp.size(), kInfF);
  ranges[180] = -kInfF;
  vb.boundScan(sp, Pose2{}, ranges);
  EXPECT_TRUE(std::isinf(ranges[180]) && ranges[180] < 0.f);
  EXPECT_NEAR(ranges[181], 5.0, 0.01);
}

TEST(VirtualBoundary, WallOffsetPutsTheWallBeyondTheEdge) {
  VirtualBoundary vb = boundary(square(5.0));
  vb.setWallOffset(0.025);
  ScanParams sp;
  std::vector<float> ranges(sp.size(), kInfF);
  ranges[0] = 5.01f;  // a return between the edge and the offset wall: kept
  vb.boundScan(sp, Pose2{}, ranges);
  EXPECT_NEAR(ranges[180], 5.025, 0.005);
  EXPECT_FLOAT_EQ(ranges[0], 5.01f);
  vb.setWallOffset(-1.0);  // refused as negative: no offset
  std::fill(ranges.begin(), ranges.end(), kInfF);
  vb.boundScan(sp, Pose2{}, ranges);
  EXPECT_NEAR(ranges[180], 5.0, 0.005);
}

TEST(VirtualBoundary, RobotOutsideTheAreaStillSeesTheWalls) {
  const VirtualBoundary vb = boundary(square(5.0));
  ScanParams sp;
  const Pose2 robot{8.0, 0.0, M_PI};  // 3 m outside the x = 5 edge, facing the area
  std::vector<float> ranges(sp.size(), kInfF);
  vb.boundScan(sp, robot, ranges);
  EXPECT_NEAR(ranges[180], 3.0, 0.01);  // straight ahead
  for (int i = 150; i <= 210; ++i) {
    const double a = sp.angle_min + i * sp.angle_increment;
    EXPECT_NEAR(ranges[i], 3.0 / std::cos(a), 0.01) << i;
  }
  EXPECT_TRUE(std::isinf(ranges[0]));  // looking away: no wall
}

TEST(VirtualBoundary, WallsBeyondRangeMaxAreNotAdded) {
  const VirtualBoundary vb = boundary(square(50.0));
  ScanParams sp;  // range_max 35 m
  std::vector<float> ranges(sp.size(), kInfF);
  vb.boundScan(sp, Pose2{}, ranges);
  for (float r : ranges) EXPECT_TRUE(std::isinf(r));
  pcl::PointCloud<pcl::PointXYZ> pts;
  vb.wallPoints(sp, Pose2{}, ranges, 0.05, pts);
  EXPECT_TRUE(pts.empty());
}

TEST(VirtualBoundary, WallPointsLieOnTheEdgesAndNotBehindObstacles) {
  const VirtualBoundary vb = boundary(square(5.0));
  ScanParams sp;
  const Pose2 robot{1.0, 2.0, 0.3};
  std::vector<float> ranges(sp.size(), kInfF);
  for (int i = 170; i <= 190; ++i) ranges[i] = 1.0f;  // an obstacle hides part of a wall
  vb.boundScan(sp, robot, ranges);
  pcl::PointCloud<pcl::PointXYZ> pts;
  vb.wallPoints(sp, robot, ranges, 0.05, pts);
  EXPECT_GT(pts.size(), 700u);  // perimeter 40 m at 5 cm, less the hidden part
  EXPECT_LT(pts.size(), 801u);
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  for (const auto& p : pts.points) {
    const double mx = robot.x + c * p.x - s * p.y, my = robot.y + s * p.x + c * p.y;
    EXPECT_NEAR(std::max(std::abs(mx), std::abs(my)), 5.0, 0.01);
    const double a = std::atan2(p.y, p.x);
    EXPECT_FALSE(std::abs(a) < 0.15) << "wall point behind the obstacle at " << a;
  }
}

TEST(VirtualBoundary, NoPolygonLeavesTheScanUnchanged) {
  VirtualBoundary vb;
  ScanParams sp;
  std::vector<float> ranges(sp.size(), 3.0f);
  vb.boundScan(sp, Pose2{}, ranges);
  for (float r : ranges) EXPECT_FLOAT_EQ(r, 3.0f);
}

TEST(VirtualBoundary, RandomPolygonsAndPosesNeverGiveNanOrRangesBelowRangeMin) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-20.0, 20.0);
  ScanParams sp;
  int accepted = 0;
  for (int it = 0; it < 300; ++it) {
    Polygon2 poly(3 + rng() % 6);
    for (auto& v : poly) v = Eigen::Vector2d(coord(rng), coord(rng));
    std::string why;
    if (!validatePolygon(poly, why)) continue;
    ++accepted;
    VirtualBoundary vb;
    vb.setPolygon(poly);
    std::vector<float> ranges(sp.size(), kInfF);
    const Pose2 pose{coord(rng), coord(rng), coord(rng)};
    vb.boundScan(sp, pose, ranges);
    for (float r : ranges) EXPECT_TRUE(std::isinf(r) || (r >= sp.range_min && r <= sp.range_max)) << r;
    pcl::PointCloud<pcl::PointXYZ> pts;
    vb.wallPoints(sp, pose, ranges, 0.1, pts);
    for (const auto& p : pts.points) EXPECT_TRUE(std::isfinite(p.x) && std::hypot(p.x, p.y) <= sp.range_max + 1e-3);
  }
  EXPECT_GT(accepted, 50);  // random polygons are often self-intersecting: many are refused
}
