// NavFn-style planner: shortest paths on test maps, none where none exists, bad goals.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage_nav/navigation/navfn.hpp"

using namespace coverage_nav::nav;

namespace {

double pathLength(const Path2D& p) {
  double len = 0.0;
  for (size_t i = 1; i < p.size(); ++i) len += distance(p[i - 1].x, p[i - 1].y, p[i].x, p[i].y);
  return len;
}

Costmap2D openMap() { return Costmap2D(200, 200, 0.05, 0.0, 0.0, kFreeSpace); }

// A wall along x = 5 m from y = 0 to y = 7 m (one gap above it).
Costmap2D wallMap() {
  Costmap2D cm = openMap();
  for (int y = 0; y < 140; ++y)
    for (int x = 98; x < 102; ++x) cm.setCost(x, y, kLethal);
  return cm;
}

void expectCollisionFree(const Costmap2D& cm, const Path2D& p) {
  for (const auto& q : p) ASSERT_LT(cm.worldCost(q.x, q.y), kInscribed) << q.x << "," << q.y;
}

}  // namespace

TEST(Navfn, StraightLineInOpenSpaceIsShortest) {
  const Costmap2D cm = openMap();
  for (bool dijkstra : {true, false}) {
    NavfnParams p;
    p.use_dijkstra = dijkstra;
    NavfnPlanner planner(p);
    Path2D path;
    ASSERT_EQ(planner.makePlan(cm, {1.0, 1.0, 0.0}, {8.0, 6.0, 1.0}, path), NavfnPlanner::Status::Ok);
    const double ideal = std::hypot(7.0, 5.0);
    EXPECT_LT(pathLength(path), ideal * 1.03);
    EXPECT_GE(pathLength(path), ideal * 0.99);
    EXPECT_DOUBLE_EQ(path.back().x, 8.0);
    EXPECT_DOUBLE_EQ(path.back().yaw, 1.0);
    EXPECT_DOUBLE_EQ(path.front().x, 1.0);
  }
}

TEST(Navfn, GoesAroundAWallOnTheShortestWay) {
  const Costmap2D cm = wallMap();
  NavfnPlanner planner;
  Path2D path;
  ASSERT_EQ(planner.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, path), NavfnPlanner::Status::Ok);
  expectCollisionFree(cm, path);
  // Shortest: over the wall's upper corner (5, 7).
  const double ideal = 2.0 * std::hypot(3.0, 5.0);
  EXPECT_LT(pathLength(path), ideal * 1.04);
  EXPECT_GT(pathLength(path), ideal * 0.99);
}

TEST(Navfn, AStarMatchesDijkstraWithFewerExpansions) {
  const Costmap2D cm = wallMap();
  NavfnParams pa;
  pa.use_dijkstra = false;
  NavfnPlanner dijkstra, astar(pa);
  Path2D a, b;
  ASSERT_EQ(dijkstra.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, a), NavfnPlanner::Status::Ok);
  ASSERT_EQ(astar.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, b), NavfnPlanner::Status::Ok);
  EXPECT_NEAR(pathLength(a), pathLength(b), 0.03 * pathLength(a));
  EXPECT_LT(astar.expansions(), dijkstra.expansions());
  expectCollisionFree(cm, b);
}

TEST(Navfn, PrefersLowCostCells) {
  Costmap2D cm = openMap();
  // A band of high (but passable) cost between start and goal, with a cheap detour.
  for (int y = 0; y < 160; ++y)
    for (int x = 90; x < 110; ++x) cm.setCost(x, y, 200);
  NavfnPlanner planner;
  Path2D path;
  ASSERT_EQ(planner.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, path), NavfnPlanner::Status::Ok);
  double max_y = 0.0;
  for (const auto& q : path) max_y = std::max(max_y, q.y);
  EXPECT_GT(max_y, 7.9) << "the path should go round the expensive band";
}

TEST(Navfn, NoPathWhenTheGoalIsWalledIn) {
  Costmap2D cm = openMap();
  for (int k = 120; k <= 160; ++k) {
    cm.setCost(k, 120, kLethal);
    cm.setCost(k, 160, kLethal);
    cm.setCost(120, k, kLethal);
    cm.setCost(160, k, kLethal);
  }
  NavfnPlanner planner;
  Path2D path;
  EXPECT_EQ(planner.makePlan(cm, {1.0, 1.0, 0.0}, {7.0, 7.0, 0.0}, path), NavfnPlanner::Status::NoPath);
  EXPECT_TRUE(path.empty());
}

TEST(Navfn, RefusesGoalsOffTheMapOrInObstacles) {
  Costmap2D cm = wallMap();
  NavfnPlanner planner;
  Path2D path;
  EXPECT_EQ(planner.makePlan(cm, {1.0, 1.0, 0.0}, {12.0, 1.0, 0.0}, path), NavfnPlanner::Status::GoalOffMap);
  EXPECT_EQ(planner.makePlan(cm, {-1.0, 1.0, 0.0}, {2.0, 1.0, 0.0}, path), NavfnPlanner::Status::StartOffMap);
  EXPECT_EQ(planner.makePlan(cm, {1.0, 1.0, 0.0}, {5.0, 3.0, 0.0}, path), NavfnPlanner::Status::GoalInObstacle);
  // With a tolerance the goal moves to the nearest free cell beside the wall.
  NavfnParams p;
  p.default_tolerance = 0.3;
  planner.setParams(p);
  ASSERT_EQ(planner.makePlan(cm, {1.0, 1.0, 0.0}, {4.95, 3.0, 0.0}, path), NavfnPlanner::Status::Ok);
  EXPECT_LT(std::abs(path.back().x - 4.95), 0.2);
  EXPECT_LT(path.back().x, 5.0) << "the nearer side of the wall";
}

TEST(Navfn, UnknownCellsFollowAllowUnknown) {
  Costmap2D cm = openMap();
  for (int y = 0; y < 200; ++y)
    for (int x = 95; x < 105; ++x) cm.setCost(x, y, kNoInformation);
  NavfnPlanner planner;
  Path2D path;
  EXPECT_EQ(planner.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, path), NavfnPlanner::Status::Ok);
  NavfnParams p;
  p.allow_unknown = false;
  planner.setParams(p);
  EXPECT_EQ(planner.makePlan(cm, {2.0, 2.0, 0.0}, {8.0, 2.0, 0.0}, path), NavfnPlanner::Status::NoPath);
}

TEST(Navfn, StartInsideTheInscribedZoneCanLeaveIt) {
  Costmap2D cm = openMap();
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 50; ++x) cm.setCost(x, y, x < 40 ? kLethal : kInscribed);
  NavfnPlanner planner;
  Path2D path;
  EXPECT_EQ(planner.makePlan(cm, {2.2, 5.0, 0.0}, {8.0, 5.0, 0.0}, path), NavfnPlanner::Status::Ok);
}
