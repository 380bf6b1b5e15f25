// DWA local planner in crafted scenes: free space, an obstacle ahead, a tight spot,
// rotation to the goal yaw, and a closed loop that must reach the goal without
// touching anything and without swinging back and forth near it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <random>

#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/layers.hpp"

using namespace coverage_nav::nav;

namespace {

const Polygon kFootprint{{0.40, 0.42}, {-0.40, 0.42}, {-0.40, -0.42}, {0.40, -0.42}};

// An inflated 10 x 10 m costmap with the given lethal boxes [x0, y0, x1, y1] (m).
Costmap2D scene(const std::vector<std::array<double, 4>>& boxes) {
  auto stat = std::make_shared<StaticLayer>(StaticLayerParams{});
  InflationParams ip;
  ip.inflation_radius = 1.0;
  ip.cost_scaling_factor = 3.0;
  ip.inscribed_radius = inscribedRadius(kFootprint);
  auto infl = std::make_shared<InflationLayer>(ip);
  LayeredCostmap lc(false, false);
  lc.addLayer(stat);
  lc.addLayer(infl);
  lc.resize(200, 200, 0.05, 0.0, 0.0);
  std::vector<int8_t> occ(200 * 200, 0);
  for (const auto& b : boxes)
    for (int y = int(b[1] / 0.05); y < int(b[3] / 0.05); ++y)
      for (int x = int(b[0] / 0.05); x < int(b[2] / 0.05); ++x) occ[y * 200 + x] = 100;
  stat->setMap(200, 200, 0.05, 0, 0, occ);
  lc.update(0, 0);
  return lc.costmap();
}

// The same with lethal discs [cx, cy, r] (m): cells whose centre lies inside.
Costmap2D discScene(const std::vector<std::array<double, 3>>& discs) {
  std::vector<std::array<double, 4>> cells;
  for (const auto& d : discs)
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x)
        if (std::hypot((x + 0.5) * 0.05 - d[0], (y + 0.5) * 0.05 - d[1]) <= d[2])
          cells.push_back({x * 0.05 + 0.001, y * 0.05 + 0.001, (x + 1) * 0.05 + 0.001, (y + 1) * 0.05 + 0.001});
  return scene(cells);
}

DwaPlanner makePlanner() {
  DwaPlanner dwa;
  InflationParams ip;
  ip.inflation_radius = 1.0;
  ip.cost_scaling_factor = 3.0;
  ip.inscribed_radius = 0.40;
  InflationLayer infl(ip);
  dwa.setFootprint(kFootprint, infl.costAt(circumscribedRadius(kFootprint)));
  return dwa;
}

Path2D line(double x0, double y0, double x1, double y1, double yaw_end) {
  Path2D p;
  const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.025) + 1;
  const double yaw = std::atan2(y1 - y0, x1 - x0);
  for (int i = 0; i <= n; ++i) p.push_back({x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n, yaw});
  p.back().yaw = yaw_end;
  return p;
}

bool trajectoryClear(const DwaPlanner& dwa, const Costmap2D& cm) {
  for (const auto& q : dwa.best().poses)
    if (dwa.collides(cm, q)) return false;
  return true;
}

}  // namespace

TEST(Dwa, DrivesForwardAlongAFreePath) {
  const Costmap2D cm = scene({});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(2, 5, 8, 5, 0));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, {2, 5, 0}, {0.5, 0}, cmd), DwaPlanner::Status::Ok);
  EXPECT_NEAR(cmd.v, 0.6, 1e-6) << "full acceleration within the window";
  EXPECT_LT(std::abs(cmd.w), 0.05);
}

TEST(Dwa, TurnsAwayFromAnObstacleAheadWithoutCollision) {
  // Box right ahead; the plan bends round it to the left.
  const Costmap2D cm = scene({{{4.0, 4.4, 4.6, 5.6}}});
  DwaPlanner dwa = makePlanner();
  Path2D plan = line(2.0, 5.0, 3.2, 6.8, 0.0);
  const Path2D rest = line(3.2, 6.8, 8.0, 6.8, 0.0);
  plan.insert(plan.end(), rest.begin(), rest.end());
  dwa.setPlan(plan);
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, {2.0, 5.0, 0.0}, {0.8, 0.0}, cmd), DwaPlanner::Status::Ok);
  EXPECT_GT(cmd.w, 0.1) << "turns left towards the detour";
  EXPECT_TRUE(trajectoryClear(dwa, cm));
}

TEST(Dwa, BacksOrTurnsOutOfATightSpot) {
  // Nose 0.15 m from a wall; the plan leads back and round.
  const Costmap2D cm = scene({{{5.55, 0.0, 6.0, 10.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.0, 5.0, 2.0, 5.0, M_PI));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, {5.0, 5.0, 0.0}, {0.0, 0.0}, cmd), DwaPlanner::Status::Ok);
  EXPECT_LE(cmd.v, 1e-9) << "never drives into the wall";
  EXPECT_TRUE(trajectoryClear(dwa, cm));
  ASSERT_FALSE(dwa.best().poses.empty());
  EXPECT_LT(dwa.best().poses.back().x, 5.0 + 1e-6);
}

TEST(Dwa, FailsWhenBoxedIn) {
  const Costmap2D cm = scene({{{4.2, 4.0, 4.3, 6.0}}, {{5.7, 4.0, 5.8, 6.0}}, {{4.2, 4.0, 5.8, 4.1}},
                              {{4.2, 5.9, 5.8, 6.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.0, 5.0, 8.0, 5.0, 0.0));
  Twist2D cmd{1, 1};
  EXPECT_EQ(dwa.computeVelocity(cm, {5.0, 5.0, 0.0}, {0.0, 0.0}, cmd), DwaPlanner::Status::NoValidCommand);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_EQ(cmd.w, 0.0);
}

TEST(Dwa, RotatesInPlaceToTheGoalYawThenReportsReached) {
  const Costmap2D cm = scene({});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(3, 5, 5, 5, M_PI / 2));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, {5.0, 5.02, 0.0}, {0.0, 0.0}, cmd), DwaPlanner::Status::Ok);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_GT(cmd.w, 0.0);
  // Drifting out of the xy tolerance while turning keeps the latch: still only rotation.
  ASSERT_EQ(dwa.computeVelocity(cm, {5.2, 5.0, 1.0}, {0.0, 0.2}, cmd), DwaPlanner::Status::Ok);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_EQ(dwa.computeVelocity(cm, {5.0, 5.0, M_PI / 2 - 0.05}, {0.0, 0.05}, cmd),
            DwaPlanner::Status::GoalReached);
}

TEST(Dwa, OscillationGuardBlocksDirectionFlipsUntilTheRobotMoves) {
  OscillationGuard g;
  g.record({0, 0, 0}, {0.2, 0.0});
  g.record({0, 0, 0}, {-0.2, 0.0});
  EXPECT_FALSE(g.allowed({0.2, 0.0}));
  EXPECT_TRUE(g.allowed({-0.1, 0.3}));
  g.update({0.02, 0, 0}, 0.05, 0.2);
  EXPECT_FALSE(g.allowed({0.2, 0.0}));
  g.update({0.1, 0, 0}, 0.05, 0.2);
  EXPECT_TRUE(g.allowed({0.2, 0.0}));
}

TEST(Dwa, ClosedLoopReachesGoalRoundABoxWithoutSwingingBack) {
  const Costmap2D cm = scene({{{4.5, 3.5, 5.5, 5.5}}});
  DwaPlanner dwa = makePlanner();
  // A plan that passes the box on its upper side.
  Path2D plan = line(1.5, 4.5, 3.5, 6.6, 0);
  for (const Path2D& seg : {line(3.5, 6.6, 6.5, 6.6, 0), line(6.5, 6.6, 8.5, 4.5, -M_PI / 2)})
    plan.insert(plan.end(), seg.begin(), seg.end());
  dwa.setPlan(plan);
  Pose2D pose{1.5, 4.5, 0.0};
  Twist2D vel;
  int reverse_flips = 0;
  double t = 0.0;
  DwaPlanner::Status s = DwaPlanner::Status::Ok;
  for (; t < 60.0 && s != DwaPlanner::Status::GoalReached; t += 0.1) {
    Twist2D cmd;
    s = dwa.computeVelocity(cm, pose, vel, cmd);
    ASSERT_NE(s, DwaPlanner::Status::NoValidCommand) << "stuck at " << pose.x << "," << pose.y;
    if (cmd.v * vel.v < -1e-6) ++reverse_flips;
    vel = cmd;
    pose.x += vel.v * std::cos(pose.yaw) * 0.1;
    pose.y += vel.v * std::sin(pose.yaw) * 0.1;
    pose.yaw = wrapAngle(pose.yaw + vel.w * 0.1);
    ASSERT_FALSE(dwa.collides(cm, pose)) << "collision at t=" << t;
  }
  EXPECT_EQ(s, DwaPlanner::Status::GoalReached);
  EXPECT_LT(distance(pose.x, pose.y, 8.5, 4.5), 0.2);
  EXPECT_LT(std::abs(wrapAngle(pose.yaw + M_PI / 2)), 0.1);
  EXPECT_EQ(reverse_flips, 0);
  // About 9.5 m of path at <= 1 m/s plus a 0.5 rad turn: ideal 10 s.
  EXPECT_LT(t, 13.0);
}

namespace {

// Closed loop of the planner on a perfect base (commands become the velocity at once);
// returns the final status and fills the time taken and the time spent reversing.
DwaPlanner::Status closedLoop(DwaPlanner& dwa, const Costmap2D& cm, Pose2D& pose, double& t,
                              double& t_reverse) {
  Twist2D vel;
  DwaPlanner::Status s = DwaPlanner::Status::Ok;
  int failures = 0;
  for (t = 0.0, t_reverse = 0.0; t < 60.0 && s != DwaPlanner::Status::GoalReached && failures < 30; t += 0.1) {
    Twist2D cmd;
    s = dwa.computeVelocity(cm, pose, vel, cmd);
    if (s == DwaPlanner::Status::NoValidCommand) ++failures;
    if (cmd.v < -1e-6) t_reverse += 0.1;
    vel = cmd;
    pose.x += vel.v * std::cos(pose.yaw) * 0.1;
    pose.y += vel.v * std::sin(pose.yaw) * 0.1;
    pose.yaw = wrapAngle(pose.yaw + vel.w * 0.1);
    if (dwa.collides(cm, pose)) return DwaPlanner::Status::NoValidCommand;
  }
  return s;
}

}  // namespace

TEST(Dwa, TurnsRoundForAGoalBehindInsteadOfReversingThere) {
  // Open space, goal 4 m straight behind: reversing at |min_vel_x| = 0.3 m/s would take
  // 13 s; turning round (pi at 1 rad/s) and driving takes about 8.
  const Costmap2D cm = scene({});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(7.0, 5.0, 3.0, 5.0, M_PI));
  Pose2D pose{7.0, 5.0, 0.0};
  double t, t_rev;
  ASSERT_EQ(closedLoop(dwa, cm, pose, t, t_rev), DwaPlanner::Status::GoalReached)
      << dwa.failure() << " at " << pose.x << "," << pose.y << "," << pose.yaw << " t=" << t;
  EXPECT_LT(distance(pose.x, pose.y, 3.0, 5.0), 0.2);
  EXPECT_LT(t_rev, 1.0) << "reversed for " << t_rev << " s";
  EXPECT_LT(t, 10.0);
}

TEST(Dwa, DrivesOnToTheGoalWhenTheTurnThereIsBlockedAtTheToleranceEdge) {
  // A wall 0.65 m beside the goal (the turn needs 0.58 m): arriving 0.15 m short on the
  // wall's side, the latched turn would touch it (both ways); the planner must drive on
  // to the goal position and turn there.
  const Costmap2D cm = scene({{{0.0, 3.0, 10.0, 4.40}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.0, 5.05, 5.0, 5.05, M_PI / 4));
  Pose2D pose{5.0, 4.92, M_PI / 2};  // came up from below: 0.13 m short, 0.52 m from the wall
  ASSERT_TRUE(!dwa.collides(cm, pose));
  ASSERT_TRUE(dwa.collides(cm, {5.0, 4.92, M_PI / 4})) << "the scene must block the turn here";
  double t, t_rev;
  ASSERT_EQ(closedLoop(dwa, cm, pose, t, t_rev), DwaPlanner::Status::GoalReached)
      << dwa.failure() << " at " << pose.x << "," << pose.y << "," << pose.yaw;
  EXPECT_LT(std::abs(wrapAngle(pose.yaw - M_PI / 4)), 0.1);
  EXPECT_LT(distance(pose.x, pose.y, 5.0, 5.05), 0.15);
}

// ---------------------------------------------------------------- braking

namespace {

// A base as the simulator models it: velocity ramps to the command at the acceleration
// limits (1 m/s^2, 2 rad/s^2), 10 ms steps; the planner sees the odometry velocity one
// control cycle late. Returns the final status; `max_x` is the farthest x reached,
// `clearance` the smallest gap (m) between the footprint's front and x = wall_x.
struct Approach {
  DwaPlanner::Status status = DwaPlanner::Status::Ok;
  double max_x = -1e9, t = 0.0;
  int collisions = 0, failures = 0;
  int deep = 0;  // base steps with an obstacle cell deep inside the footprint (lethalInside)
};

Approach laggedLoop(DwaPlanner& dwa, const Costmap2D& cm, Pose2D pose, Twist2D vel, double t_max) {
  Approach a;
  Twist2D measured = vel, cmd;
  for (; a.t < t_max && a.status != DwaPlanner::Status::GoalReached; a.t += 0.1) {
    a.status = dwa.computeVelocity(cm, pose, measured, cmd);
    if (std::getenv("DWA_TRACE"))  // DWA_TRACE=1 test_navigation_dwa: the loop, cycle by cycle
      std::printf("t %.1f pose %.3f %.3f %.3f cmd %.2f %.2f status %d %s\n", a.t, pose.x, pose.y, pose.yaw,
                  cmd.v, cmd.w, int(a.status), dwa.failure().c_str());
    if (a.status == DwaPlanner::Status::NoValidCommand) ++a.failures, cmd = {};
    measured = vel;  // odometry of the last cycle
    for (int k = 0; k < 10; ++k) {
      vel.v += std::clamp(cmd.v - vel.v, -0.01, 0.01);
      vel.w += std::clamp(cmd.w - vel.w, -0.02, 0.02);
      pose.x += vel.v * std::cos(pose.yaw) * 0.01;
      pose.y += vel.v * std::sin(pose.yaw) * 0.01;
      pose.yaw = wrapAngle(pose.yaw + vel.w * 0.01);
      a.max_x = std::max(a.max_x, pose.x);
      if (dwa.collides(cm, pose)) ++a.collisions;
      if (dwa.lethalInside(cm, pose) > 0) ++a.deep;
    }
  }
  return a;
}

}  // namespace

TEST(DwaBraking, StopsAtAGoalInFrontOfAWallWithoutOvershoot) {
  // A virtual wall (lethal from x = 6.0 on) 0.55 m beyond the goal, as the mission's lane
  // ends are; the robot comes at it from 4 m back at full speed, on the lagged base.
  const Costmap2D cm = scene({{{6.0, 0.0, 10.0, 10.0}}});
  DwaParams p;
  p.xy_goal_tolerance = 0.1;  // the mission's
  for (const double start_v : {0.0, 1.0}) {
    DwaPlanner dwa = makePlanner();
    dwa.setParams(p);
    dwa.setPlan(line(1.45, 5.0, 5.45, 5.0, 0.0));
    const Approach a = laggedLoop(dwa, cm, {1.45, 5.0, 0.0}, {start_v, 0.0}, 30.0);
    std::printf("approach from %.1f m/s: stopped %.3f m past the goal after %.1f s\n", start_v,
                a.max_x - 5.45, a.t);
    EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached);
    EXPECT_EQ(a.collisions, 0);
    EXPECT_LE(a.max_x - 5.45, 0.05) << "overshoot past the goal";
    EXPECT_LT(a.t, 7.5) << "4 m: ideal 4.5 s from rest";
  }
}

TEST(DwaBraking, NewGoalCloseAheadAtSpeedIsApproachedBraking) {
  // The next goal 0.65 m ahead while the robot drives at 1 m/s (a goal sent mid-lane);
  // 0.45 m behind the goal the wall begins. Stopping takes 0.5 m: the goal is reachable
  // only braking at once, and the robot must not reach the wall.
  const Costmap2D cm = scene({{{6.0, 0.0, 10.0, 10.0}}});
  DwaParams p;
  p.xy_goal_tolerance = 0.1;
  DwaPlanner dwa = makePlanner();
  dwa.setParams(p);
  dwa.setPlan(line(4.9, 5.0, 5.55, 5.0, 0.0));
  const Approach a = laggedLoop(dwa, cm, {4.9, 5.0, 0.0}, {1.0, 0.0}, 20.0);
  std::printf("goal 0.65 m ahead at 1 m/s: stopped %.3f m past the goal\n", a.max_x - 5.55);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_LE(a.max_x - 5.55, 0.05);
  EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached);
}

TEST(DwaBraking, NeverPicksACommandThatCannotStopBeforeAWall) {
  // A wall across the path (a new obstacle): at 1 m/s the constant-speed rollout stops
  // 0.4 m short of it after sim_time, but braking from there takes 0.5 m more.
  const Costmap2D cm = scene({{{6.0, 0.0, 10.0, 10.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(3.5, 5.0, 9.0, 5.0, 0.0));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, {3.5, 5.0, 0.0}, {1.0, 0.0}, cmd), DwaPlanner::Status::Ok);
  const Pose2D end = dwa.best().poses.back();
  const double stop_x = end.x + std::cos(end.yaw) * cmd.v * cmd.v / (2.0 * 1.0);
  EXPECT_LE(stop_x + 0.40, 6.0 + 1e-6) << "front edge at the stop point must stay off the wall (v " << cmd.v << ")";
  // Closed loop towards the wall: the robot stops in front of it, untouched.
  const Approach a = laggedLoop(dwa, cm, {3.5, 5.0, 0.0}, {1.0, 0.0}, 6.0);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_LE(a.max_x + 0.40, 6.0);
}

TEST(DwaBraking, GetsTheFootprintOutOfTheInflatedBand) {
  // The robot overshot into the no-go band: its front edge lies 0.1 m inside a wall. Every
  // rollout touches lethal cost at once; the planner must still drive it out (backwards).
  const Costmap2D cm = scene({{{6.0, 0.0, 10.0, 10.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.7, 5.0, 3.0, 5.0, M_PI));
  Pose2D pose{5.7, 5.0, 0.0};
  ASSERT_TRUE(dwa.collides(cm, pose));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, pose, {0.0, 0.0}, cmd), DwaPlanner::Status::Ok) << dwa.failure();
  EXPECT_LT(cmd.v, 0.0) << "straight back out";
  EXPECT_LT(std::abs(cmd.w), 0.05);
  // Closed loop: out of the band within 1.5 s, then on to the goal.
  const Approach a = laggedLoop(dwa, cm, pose, {0.0, 0.0}, 30.0);
  EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached);
  EXPECT_LE(a.failures, 0);
}

TEST(DwaBraking, GetsAnAskewFootprintOutOfAWallCorner) {
  // Askew into the corner of two walls (x >= 6 and y >= 6.1), a corner of the footprint in
  // each: the way out is backwards, past the cells of both walls' bands.
  const Costmap2D cm = scene({{{6.0, 0.0, 10.0, 10.0}}, {{0.0, 6.1, 10.0, 10.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.55, 5.55, 3.0, 4.0, M_PI));
  const Pose2D pose{5.55, 5.55, 0.6};
  ASSERT_TRUE(dwa.collides(cm, pose));
  Twist2D cmd;
  ASSERT_EQ(dwa.computeVelocity(cm, pose, {0.0, 0.0}, cmd), DwaPlanner::Status::Ok) << dwa.failure();
  EXPECT_LT(cmd.v, 0.0);
  const Approach a = laggedLoop(dwa, cm, pose, {0.0, 0.0}, 40.0);
  EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached);
  EXPECT_LE(a.failures, 2);
}

TEST(DwaBraking, GetsOffAFountainRimItIsParallelTo) {
  // Beside a 3 m disc (circuit's fountain), tangent to it, the footprint's side on the rim's
  // raster: every turn dips one end in (a robot turns about a point on its axle), and a
  // straight drive clears only once the side has passed the tangent point, 0.4 m on. The
  // plan goes on round the disc 0.53 m off it.
  const Costmap2D cm = discScene({{{5.0, 1.0, 3.0}}});
  DwaPlanner dwa = makePlanner();
  Path2D plan;
  for (double a = M_PI / 2; a >= 0.0; a -= 0.01)
    plan.push_back({5.0 + 3.53 * std::cos(a), 1.0 + 3.53 * std::sin(a), a - M_PI / 2});
  dwa.setPlan(plan);
  int trapped = 0;
  for (double off : {0.40, 0.41, 0.42, 0.43, 0.44}) {
    const Pose2D pose{5.0, 4.0 + off, 0.0};
    std::printf("%.2f m off the rim: footprint %s\n", off, dwa.collides(cm, pose) ? "touches" : "clear");
    if (!dwa.collides(cm, pose)) continue;
    ++trapped;
    dwa.setPlan(plan);
    const Approach a = laggedLoop(dwa, cm, pose, {0.0, 0.0}, 40.0);
    EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached) << "from " << off << " m off the rim";
    EXPECT_LE(a.failures, 3) << "from " << off << " m off the rim";
    EXPECT_LE(a.collisions, 200) << "out within 2 s, from " << off << " m off the rim";
  }
  EXPECT_GE(trapped, 2) << "the scene must put the footprint on the rim";
}

TEST(DwaBraking, GetsOffAWallItIsParallelTo) {
  // Beside a straight wall, parallel to it, the footprint's side on its first cells, the plan
  // along it 0.53 m off: no straight drive gets clear, a gentle arc away dips the rear corner
  // a cell in first.
  const Costmap2D cm = scene({{{0.0, 6.0, 10.0, 10.0}}});
  DwaPlanner dwa = makePlanner();
  for (double off : {0.40, 0.41}) {
    const Pose2D pose{3.0, 6.0 - off, 0.0};
    ASSERT_TRUE(dwa.collides(cm, pose)) << off;
    dwa.setPlan(line(3.0, 5.47, 8.0, 5.47, 0.0));
    const Approach a = laggedLoop(dwa, cm, pose, {0.0, 0.0}, 30.0);
    EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached) << "from " << off << " m off the wall";
    EXPECT_LE(a.failures, 3) << "from " << off << " m off the wall";
    EXPECT_LE(a.collisions, 200) << "out within 2 s, from " << off << " m off the wall";
  }
}

TEST(DwaBraking, EscapesFromPostsAtItsSideWithoutSweepingThemInside) {
  // obstacle's box, seen in a mission: its corner at the robot's side, the outline touching
  // it. The escape's slack (a few more lethal outline cells on the way out) let a reverse
  // turn sweep the side over the corner: inside the footprint, unseen by the outline check,
  // and the robot hit the box. 0.3 m posts touching the outline at random places, goals in
  // random directions: 39 of 191 cases took a post inside before the check (lethalInside).
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0, deep_cases = 0, worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // A 0.3 m post whose corner touches the footprint somewhere along its outline.
    const double side = u(rng) < 0.5 ? 1.0 : -1.0;
    const double along = -0.35 + 0.7 * u(rng);
    const double yaw = (u(rng) - 0.5) * 1.0;
    const Pose2D pose{5.0, 5.0, yaw};
    // post corner in robot frame (along, side * (0.42 - 0.02 + 0.04 u))
    const double px = along, py = side * (0.40 + 0.03 * u(rng));
    const double wx = 5.0 + std::cos(yaw) * px - std::sin(yaw) * py, wy = 5.0 + std::sin(yaw) * px + std::cos(yaw) * py;
    const double sz = 0.3;
    const double x0 = wx - (u(rng) < 0.5 ? 0.0 : sz), y0 = side > 0 ? wy : wy - sz;
    const Costmap2D cm = scene({{{x0, y0, x0 + sz, y0 + sz}}});
    DwaPlanner dwa = makePlanner();
    if (!dwa.collides(cm, pose) || dwa.lethalInside(cm, pose) > 0) continue;
    const double ga = 2.0 * M_PI * u(rng);
    dwa.setPlan(line(5.0, 5.0, 5.0 + 2.0 * std::cos(ga), 5.0 + 2.0 * std::sin(ga), ga));
    ++cases;
    const Approach a = laggedLoop(dwa, cm, pose, {0.0, 0.0}, 10.0);
    deep_cases += a.deep > 0;
    worst = std::max(worst, a.deep);
  }
  std::printf("posts at the side: %d cases, %d took the post inside the footprint (worst %d steps)\n", cases,
              deep_cases, worst);
  ASSERT_GE(cases, 150) << "the scenes must touch the outline";
  EXPECT_LE(deep_cases, 3);
  EXPECT_LE(worst, 3) << "base steps (10 ms) with a post inside";
}

TEST(DwaBraking, TurnsInPlaceNearTheRateLimit) {
  // A quarter turn in place and a goal 3 m to the left, from rest, on the lagged base: at
  // 2 rad/s^2 and 1 rad/s the turn alone takes 2.07 s; crawling up from the lagging
  // odometry's rate (half the acceleration) and creeping at the end costs more.
  const Costmap2D cm = scene({});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(5.0, 5.0, 5.0, 5.0, M_PI / 2));
  const Approach quarter = laggedLoop(dwa, cm, {5.0, 5.0, 0.0}, {0.0, 0.0}, 20.0);
  ASSERT_EQ(quarter.status, DwaPlanner::Status::GoalReached);
  dwa.setPlan(line(5.0, 5.0, 5.0, 8.0, M_PI / 2));
  const Approach left = laggedLoop(dwa, cm, {5.0, 5.0, 0.0}, {0.0, 0.0}, 20.0);
  ASSERT_EQ(left.status, DwaPlanner::Status::GoalReached);
  std::printf("quarter turn in place: %.1f s (ideal 2.07); 3 m to the left: %.1f s (ideal %.1f)\n",
              quarter.t, left.t, 2.07 + 4.0);
  EXPECT_LE(quarter.t, 3.0);
  EXPECT_LE(left.t, 7.0);
}

TEST(DwaBraking, DrivesAStraightLegNearTheAccelerationLimit) {
  // 4 m straight on from rest, on the lagged base: at 1 m/s^2 and 1 m/s the ideal run takes
  // 5.0 s (1 s up, 3 s at full speed, 1 s down). From the lagging odometry's speed the
  // window ramped up at half the acceleration (the mission's starts took 1.4 s to 0.8 m/s).
  const Costmap2D cm = scene({});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(1.0, 5.0, 5.0, 5.0, 0.0));
  const Approach a = laggedLoop(dwa, cm, {1.0, 5.0, 0.0}, {0.0, 0.0}, 20.0);
  ASSERT_EQ(a.status, DwaPlanner::Status::GoalReached);
  std::printf("4 m straight from rest: %.1f s (ideal 5.0)\n", a.t);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_LE(a.max_x, 5.0 + 0.1);
  EXPECT_LE(a.t, 5.6);
}

TEST(DwaBraking, TurnsAtACornerPoseItArrivesAtAlongAWall) {
  // A corner of two walls (x >= 9, y < 1): the robot comes along the lower wall 0.53 m off
  // it at speed to the corner's turn pose, 0.74 m off both walls, where it must face up the
  // other wall. Stopping a few cm past the pose leaves no room to turn in place (0.58 m
  // needed from each wall): it must get back into the room first, not stand there
  // (it does, round about: 8.4 s).
  const Costmap2D cm = scene({{{9.0, 0.0, 10.0, 10.0}}, {{0.0, 0.0, 10.0, 1.0}}});
  DwaPlanner dwa = makePlanner();
  dwa.setPlan(line(4.0, 1.53, 8.26, 1.74, M_PI / 2));
  const Approach a = laggedLoop(dwa, cm, {4.0, 1.53, 0.0}, {1.0, 0.0}, 20.0);
  std::printf("corner pose from 1 m/s along the wall: %s after %.1f s, %d cycles without a command\n",
              a.status == DwaPlanner::Status::GoalReached ? "reached" : "NOT reached", a.t, a.failures);
  EXPECT_EQ(a.status, DwaPlanner::Status::GoalReached);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_LE(a.failures, 3);
  EXPECT_LE(a.t, 10.0);
  // Already past it, centre 0.2 m nearer the wall ahead, where neither way round is free.
  const Pose2D past{8.46, 1.70, 0.35};
  ASSERT_FALSE(dwa.collides(cm, past));
  ASSERT_TRUE(dwa.collides(cm, {past.x, past.y, 0.8})) << "the scene must block the turn there";
  dwa.setPlan(line(8.26, 1.74, 8.26, 1.74, M_PI / 2));
  const Approach b = laggedLoop(dwa, cm, past, {0.0, 0.0}, 20.0);
  EXPECT_EQ(b.status, DwaPlanner::Status::GoalReached) << "from just past the pose";
  EXPECT_EQ(b.collisions, 0);
  EXPECT_LE(b.t, 10.0);
}
