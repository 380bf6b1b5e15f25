// Unit tests of the safety limiter core: braking model, protective-field geometry (straight,
// reverse, arcs, turns on the spot, against a brute-force sweep), slow-down scaling, the
// priority mux, scan conversion, and the decisions (clear, slow, stop, stale, blind, no input).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "coverage_nav/safety_limiter.h"

using namespace coverage_nav::safety;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// config/robot.yaml's Panther-like base, 0.80 m x 0.84 m.
FieldParams panther() {
  FieldParams p;
  p.footprint = {{0.40, 0.42}, {-0.40, 0.42}, {-0.40, -0.42}, {0.40, -0.42}};
  p.acc_lim_x = 1.0;
  p.acc_lim_theta = 2.0;
  p.max_vel_x = 1.0;
  p.max_vel_theta = 1.0;
  p.latency = 0.2;
  p.stop_margin = 0.1;
  p.slow_margin = 1.0;
  p.slow_min_scale = 0.3;
  return p;
}

Vec2 polar(double r, double deg) { return {r * std::cos(deg * M_PI / 180.0), r * std::sin(deg * M_PI / 180.0)}; }

// The braking model of the issue: v^2 / 2a + latency v + margin.
double expectedStop(double v, double a = 1.0, double latency = 0.2, double margin = 0.1) {
  v = std::abs(v);
  return v * v / (2.0 * a) + latency * v + margin;
}

// p in the robot's frame after a sweep of length m along u's arc.
Vec2 relative(const ProtectiveFields& f, const Twist2& u, const Vec2& p, double m) {
  const double sigma = std::abs(u.v) + f.circumscribedRadius() * std::abs(u.w);
  const double t = m / sigma;
  const double th = u.w * t;
  double x, y;
  if (std::abs(u.w) < 1e-12) {
    x = u.v * t;
    y = 0.0;
  } else {
    const double r = u.v / u.w;
    x = r * std::sin(th);
    y = r * (1.0 - std::cos(th));
  }
  const double dx = p.x() - x, dy = p.y() - y;
  return {std::cos(th) * dx + std::sin(th) * dy, -std::sin(th) * dx + std::cos(th) * dy};
}

// Brute-force reference for contactDistance: the first sweep length, in steps, at which p
// is inside the footprint.
double bruteContact(const ProtectiveFields& f, const Twist2& u, const Vec2& p, double m_max, double step) {
  for (double m = 0.0; m <= m_max; m += step)
    if (pointInPolygon(f.footprint(), relative(f, u, p, m))) return m;
  return kInf;
}

}  // namespace

// ----------------------------------------------------------------------------------------
// Braking model

TEST(BrakingModel, StopFieldLengthIsVSquaredOver2aPlusLatencyVPlusMargin) {
  ProtectiveFields f(panther());
  for (double v : {0.05, 0.2, 0.5, 0.8, 1.0}) {
    EXPECT_NEAR(f.stopDistance({v, 0.0}), expectedStop(v), 1e-12) << v;
    EXPECT_NEAR(f.stopDistance({-v, 0.0}), expectedStop(v), 1e-12) << "reverse " << v;
    EXPECT_NEAR(f.brakingTime({v, 0.0}), v / 1.0, 1e-12);
    EXPECT_NEAR(f.slowDistance({v, 0.0}), expectedStop(v) + 1.0, 1e-12);
  }
  EXPECT_NEAR(f.stopDistance({1.0, 0.0}), 0.8, 1e-12);  // 0.5 + 0.2 + 0.1
  // Not moving: no field at all.
  EXPECT_EQ(f.stopDistance({0.0, 0.0}), 0.0);
  EXPECT_EQ(f.stopDistance({0.005, 0.005}), 0.0);
  EXPECT_FALSE(f.moving({0.005, -0.005}));
}

TEST(BrakingModel, BrakeDecelOverridesAccLimAndTurnsUseTheCornersArc) {
  FieldParams p = panther();
  p.brake_decel = 2.0;
  ProtectiveFields f(p);
  EXPECT_NEAR(f.stopDistance({1.0, 0.0}), expectedStop(1.0, 2.0), 1e-12);  // 0.25 + 0.2 + 0.1
  EXPECT_NEAR(f.brakeDecelTheta(), 2.0, 1e-12);                           // acc_lim_theta
  // On the spot: the corners (r_c = 0.58) travel r_c w (latency + w / 2 alpha) + margin.
  ProtectiveFields g(panther());
  const double rc = std::hypot(0.40, 0.42);
  EXPECT_NEAR(g.circumscribedRadius(), rc, 1e-12);
  EXPECT_NEAR(g.stopDistance({0.0, 1.0}), rc * (0.2 + 1.0 / 4.0) + 0.1, 1e-12);
  // An arc brakes over the longer of the two braking times, the curvature kept.
  EXPECT_NEAR(g.brakingTime({0.2, 1.0}), 0.5, 1e-12);
  EXPECT_NEAR(g.stopDistance({0.2, 1.0}), (0.2 + rc) * (0.2 + 0.25) + 0.1, 1e-12);
}

TEST(BrakingModel, FootprintPaddingGrowsTheFieldOnEverySide) {
  FieldParams p = panther();
  p.footprint_padding = 0.1;
  ProtectiveFields f(p);
  EXPECT_NEAR(f.footprint()[0].x(), 0.5, 1e-12);
  EXPECT_NEAR(f.footprint()[0].y(), 0.52, 1e-12);
  EXPECT_TRUE(f.inStopField({1.0, 0.0}, {1.0, 0.50}));   // beside the unpadded sweep
  EXPECT_FALSE(f.inStopField({1.0, 0.0}, {1.0, 0.54}));
}

TEST(BrakingModel, ClampKeepsTheCurvature) {
  ProtectiveFields f(panther());
  const Twist2 c = f.clampToLimits({2.0, 0.5});
  EXPECT_NEAR(c.v, 1.0, 1e-12);
  EXPECT_NEAR(c.w, 0.25, 1e-12);
  const Twist2 r = f.clampToLimits({-0.5, -3.0});
  EXPECT_NEAR(r.v, -0.5 / 3.0, 1e-12);
  EXPECT_NEAR(r.w, -1.0, 1e-12);
  const Twist2 same = f.clampToLimits({0.3, 0.2});
  EXPECT_EQ(same.v, 0.3);
  EXPECT_EQ(same.w, 0.2);
}

TEST(ParamCheck, RefusesBadFootprintsAndLimits) {
  std::string why;
  EXPECT_TRUE(validate(panther(), why)) << why;
  FieldParams p = panther();
  p.footprint = {{0, 0}, {1, 0}};
  EXPECT_FALSE(validate(p, why));
  EXPECT_NE(why.find("footprint"), std::string::npos);
  p = panther();
  p.footprint = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_FALSE(validate(p, why));
  p = panther();
  p.acc_lim_x = 0.0;
  EXPECT_FALSE(validate(p, why));
  EXPECT_NE(why.find("acc_lim_x"), std::string::npos);
  p = panther();
  p.slow_min_scale = 1.5;
  EXPECT_FALSE(validate(p, why));
  p = panther();
  p.latency = kNaN;
  EXPECT_FALSE(validate(p, why));
}

// ----------------------------------------------------------------------------------------
// Field geometry

TEST(FieldGeometry, JustInsideAndOutsideTheStopFieldAtRestAndAt1ms) {
  ProtectiveFields f(panther());
  // Barely moving ("at rest" but commanded): the footprint plus the margin ahead.
  const Twist2 creep{0.02, 0.0};
  const double d0 = expectedStop(0.02);  // 0.1042
  EXPECT_TRUE(f.inStopField(creep, {0.40 + d0 - 0.01, 0.0}));
  EXPECT_FALSE(f.inStopField(creep, {0.40 + d0 + 0.01, 0.0}));
  EXPECT_TRUE(f.inStopField(creep, {0.40 + d0 - 0.01, 0.41}));
  EXPECT_FALSE(f.inStopField(creep, {0.40 + d0 - 0.01, 0.43}));
  // Truly at rest (zero twist): no field, whatever is near.
  EXPECT_FALSE(f.inStopField({0.0, 0.0}, {0.45, 0.0}));
  EXPECT_EQ(f.contactDistance({0.0, 0.0}, {0.45, 0.0}), kInf);
  // 1 m/s: 0.5 + 0.2 + 0.1 = 0.8 m beyond the front.
  const Twist2 fast{1.0, 0.0};
  EXPECT_TRUE(f.inStopField(fast, {0.40 + 0.79, 0.0}));
  EXPECT_FALSE(f.inStopField(fast, {0.40 + 0.81, 0.0}));
  EXPECT_TRUE(f.inStopField(fast, {1.0, -0.41}));
  EXPECT_FALSE(f.inStopField(fast, {1.0, -0.43}));  // beside the swept footprint
  EXPECT_TRUE(f.inSlowField(fast, {0.40 + 0.81, 0.0}));
  EXPECT_TRUE(f.inSlowField(fast, {0.40 + 1.79, 0.0}));
  EXPECT_FALSE(f.inSlowField(fast, {0.40 + 1.81, 0.0}));
  EXPECT_NEAR(f.contactDistance(fast, {1.5, 0.3}), 1.1, 1e-12);
}

TEST(FieldGeometry, TheStopFieldGrowsWithSpeedAsTheBrakingModel) {
  ProtectiveFields f(panther());
  double last = 0.0;
  for (double v = 0.1; v <= 1.0 + 1e-9; v += 0.1) {
    const double d = expectedStop(v);
    EXPECT_GT(d, last);
    last = d;
    EXPECT_TRUE(f.inStopField({v, 0.0}, {0.40 + d - 0.002, 0.1})) << v;
    EXPECT_FALSE(f.inStopField({v, 0.0}, {0.40 + d + 0.002, 0.1})) << v;
  }
}

TEST(FieldGeometry, ReverseUsesTheRear) {
  ProtectiveFields f(panther());
  const Twist2 back{-1.0, 0.0};
  EXPECT_TRUE(f.inStopField(back, {-0.40 - 0.79, 0.2}));
  EXPECT_FALSE(f.inStopField(back, {-0.40 - 0.81, 0.2}));
  EXPECT_FALSE(f.inStopField(back, {0.45, 0.0}));  // just ahead: not in a reverse field
  EXPECT_FALSE(f.inSlowField(back, {0.45, 0.0}));
  EXPECT_FALSE(f.inStopField({1.0, 0.0}, {-0.45, 0.0}));  // just behind: not in a forward field
  EXPECT_EQ(f.fieldName(back), "rear");
  EXPECT_EQ(f.fieldName({1.0, 0.0}), "front");
}

TEST(FieldGeometry, TurningOnTheSpotSweepsTheCorners) {
  ProtectiveFields f(panther());
  const Twist2 left{0.0, 1.0}, right{0.0, -1.0}, straight{1.0, 0.0};
  // 0.55 m off the centre at 60 deg: beside the footprint (y = 0.476 > 0.42) but inside the
  // corners' circle (r_c = 0.58): reached after 10 deg of a left turn, 70 deg of a right one.
  const Vec2 p = polar(0.55, 60.0);
  EXPECT_TRUE(f.inStopField(left, p));
  EXPECT_NEAR(f.contactDistance(left, p), (60.0 - std::asin(0.42 / 0.55) * 180 / M_PI) * M_PI / 180 * f.circumscribedRadius(),
              1e-9);
  EXPECT_FALSE(f.inStopField(right, p));
  EXPECT_TRUE(f.inSlowField(right, p));
  EXPECT_FALSE(f.inSlowField(straight, p));  // a straight drive never touches it
  EXPECT_FALSE(f.inSlowField({-1.0, 0.0}, p));
  // The mirror point, for a right turn.
  EXPECT_TRUE(f.inStopField(right, polar(0.55, -60.0)));
  // The "0.55 m at 45 deg" lies inside this footprint ((0.389, 0.389)): in every field.
  EXPECT_EQ(f.contactDistance(straight, polar(0.55, 45.0)), 0.0);
  // Outside the corners' circle: a turn on the spot never reaches it.
  EXPECT_EQ(f.contactDistance(left, polar(0.60, 60.0)), kInf);
  EXPECT_EQ(f.contactDistance(right, polar(0.60, 90.0)), kInf);
  EXPECT_EQ(f.fieldName(left), "rotate_left");
  EXPECT_EQ(f.fieldName(right), "rotate_right");
}

TEST(FieldGeometry, ArcsSweepTowardsTheTurn) {
  ProtectiveFields f(panther());
  const Twist2 arc{1.0, 0.5};  // left, radius 2 m
  const Vec2 left_ahead(0.8, 0.5), right_ahead(1.0, -0.6);
  EXPECT_EQ(f.contactDistance({1.0, 0.0}, left_ahead), kInf);
  EXPECT_TRUE(f.inStopField(arc, left_ahead));
  EXPECT_EQ(f.contactDistance(arc, right_ahead), kInf);  // outside the swept annulus
  EXPECT_EQ(f.fieldName(arc), "front_left");
  EXPECT_EQ(f.fieldName({-0.5, -0.5}), "rear_right");
}

TEST(FieldGeometry, ClosedFormContactMatchesABruteForceSweep) {
  ProtectiveFields f(panther());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uv(-1.0, 1.0), uw(-1.0, 1.0), up(-2.0, 2.0);
  const double step = 0.0005;
  int checked = 0, hits = 0, grazes = 0;
  for (int k = 0; k < 1500; ++k) {
    Twist2 u{uv(rng), uw(rng)};
    if (k % 5 == 0) u.v = 0.0;  // turns on the spot
    if (k % 7 == 0) u.w = 0.0;  // straight
    if (!f.moving(u)) continue;
    const Vec2 p(up(rng), up(rng));
    const double m_max = 3.0;
    const double exact = f.contactDistance(u, p);
    const double brute = bruteContact(f, u, p, m_max, step);
    ++checked;
    if (exact <= m_max) {  // at the contact, p is on the footprint's edge
      EXPECT_LT(distanceToPolygon(f.footprint(), relative(f, u, p, exact)), 1e-9);
    }
    if (brute <= m_max) {
      ++hits;
      EXPECT_LE(exact, brute + 1e-9) << u.v << " " << u.w << " at " << p.transpose();
      EXPECT_GE(exact, brute - step - 1e-9) << u.v << " " << u.w << " at " << p.transpose();
    } else if (exact <= m_max - step) {
      ++grazes;  // touched between two steps only (its edge contact is checked above)
    }
  }
  EXPECT_LE(grazes, 3);
  EXPECT_GT(checked, 1200);
  EXPECT_GT(hits, 150);  // 192 with this seed
}

TEST(FieldGeometry, NonConvexFootprintsAreSweptAsTheyAre) {
  FieldParams p = panther();
  // A U open to the front: a return between the prongs is only touched by the bottom.
  p.footprint = {{0.4, 0.4}, {-0.4, 0.4}, {-0.4, -0.4}, {0.4, -0.4}, {0.4, -0.2}, {0.0, -0.2}, {0.0, 0.2}, {0.4, 0.2}};
  ProtectiveFields f(p);
  EXPECT_NEAR(f.contactDistance({1.0, 0.0}, {0.3, 0.0}), 0.3, 1e-12);
  EXPECT_NEAR(f.contactDistance({1.0, 0.0}, {0.6, 0.3}), 0.2, 1e-12);
}

TEST(SlowField, ScaleFallsLinearlyWithDepthDownToSlowMinScale) {
  ProtectiveFields f(panther());
  const Twist2 u{1.0, 0.0};
  const double ds = f.stopDistance(u), dw = f.slowDistance(u);  // 0.8, 1.8
  EXPECT_EQ(f.slowScale(u, kInf), 1.0);
  EXPECT_EQ(f.slowScale(u, dw + 0.01), 1.0);
  EXPECT_NEAR(f.slowScale(u, dw), 1.0, 1e-12);
  EXPECT_NEAR(f.slowScale(u, 0.5 * (ds + dw)), 0.3 + 0.7 * 0.5, 1e-12);
  EXPECT_NEAR(f.slowScale(u, ds), 0.3, 1e-12);
  EXPECT_NEAR(f.slowScale(u, 0.0), 0.3, 1e-12);
}

// ----------------------------------------------------------------------------------------
// Mux

namespace {
std::vector<MuxInput> inputs() {
  return {{"navigation", "/cmd_vel/navigation", 0.5, 10},
          {"rl", "/cmd_vel/rl", 0.5, 10},
          {"mission", "/cmd_vel/mission", 0.3, 20}};
}
}  // namespace

TEST(Mux, HighestLivePriorityWinsAndFallsBackOnTimeout) {
  TwistMux mux(inputs());
  EXPECT_EQ(mux.select(0.0), -1);  // nothing yet
  EXPECT_TRUE(mux.push(0, {0.5, 0.0}, 1.0));
  EXPECT_EQ(mux.select(1.1), 0);
  EXPECT_TRUE(mux.push(2, {-0.2, 0.3}, 1.2));
  EXPECT_EQ(mux.select(1.3), 2);        // mission above navigation
  EXPECT_EQ(mux.command(2).v, -0.2);
  EXPECT_EQ(mux.select(1.49), 2);       // mission still live (timeout 0.3)
  EXPECT_EQ(mux.select(1.45 + 0.06), -1);  // navigation timed out at 1.5, mission at 1.5
  mux.push(0, {0.5, 0.0}, 1.6);
  EXPECT_EQ(mux.select(1.7), 0);        // mission gone: back to navigation
  EXPECT_EQ(mux.select(2.2), -1);       // every input timed out -> none
}

TEST(Mux, EqualPrioritiesGoToTheLatestMessage) {
  TwistMux mux(inputs());
  mux.push(0, {0.5, 0.0}, 1.0);
  mux.push(1, {0.3, 0.0}, 1.1);
  EXPECT_EQ(mux.select(1.2), 1);
  mux.push(0, {0.5, 0.0}, 1.2);
  EXPECT_EQ(mux.select(1.25), 0);
}

TEST(Mux, NonFiniteCommandsAreRejectedAndDoNotRefreshTheInput) {
  TwistMux mux(inputs());
  mux.push(2, {0.1, 0.0}, 1.0);
  EXPECT_FALSE(mux.push(2, {kNaN, 0.0}, 1.2));
  EXPECT_FALSE(mux.push(2, {0.0, std::numeric_limits<double>::infinity()}, 1.25));
  EXPECT_EQ(mux.rejected(), 2u);
  EXPECT_EQ(mux.command(2).v, 0.1);
  EXPECT_EQ(mux.select(1.29), 2);
  EXPECT_EQ(mux.select(1.31), -1);  // timed out from the last good command (1.0 + 0.3)
}

TEST(Mux, StampsFromTheFutureAreNotLive) {
  TwistMux mux(inputs());
  mux.push(0, {0.5, 0.0}, 10.0);
  EXPECT_EQ(mux.select(5.0), -1);  // the clock went back (a restarted simulation)
}

TEST(Mux, ValidateRefusesDuplicatesAndBadTimeouts) {
  std::string why;
  EXPECT_TRUE(TwistMux::validate(inputs(), why)) << why;
  auto in = inputs();
  in[1].name = "navigation";
  EXPECT_FALSE(TwistMux::validate(in, why));
  in = inputs();
  in[2].topic = "/cmd_vel/rl";
  EXPECT_FALSE(TwistMux::validate(in, why));
  in = inputs();
  in[0].timeout = 0.0;
  EXPECT_FALSE(TwistMux::validate(in, why));
  EXPECT_FALSE(TwistMux::validate({}, why));
}

// ----------------------------------------------------------------------------------------
// Scans

TEST(Scan, InvalidReadingsAreDroppedAndTheMountIsApplied) {
  ScanGeometry g;
  g.angle_min = 0.0;
  g.angle_increment = M_PI / 2;
  g.range_min = 0.3;
  g.range_max = 10.0;
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<Vec2> out;
  scanReturns(g, {1.0f, NAN, inf, -inf, 0.1f, 11.0f, 2.0f}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x(), 1.0, 1e-6);
  EXPECT_NEAR(out[1].x(), -2.0, 1e-6);  // index 6: 3 pi
  EXPECT_NEAR(out[1].y(), 0.0, 1e-6);
  g.mount_x = 0.5;
  g.mount_yaw = M_PI / 2;  // scan frame turned left: its x is base_link's y
  scanReturns(g, {1.0f}, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].x(), 0.5, 1e-9);
  EXPECT_NEAR(out[0].y(), 1.0, 1e-9);
}

// ----------------------------------------------------------------------------------------
// Decisions

namespace {

struct Rig {
  SafetyLimiter lim{panther(), LimiterParams{}};
  // A scan of returns at these points, and the base's velocity, both fresh at `now`.
  void world(double now, std::vector<Vec2> returns, Twist2 current = {}) {
    lim.setScan(returns, now);
    lim.setOdom(current, now);
  }
};

const std::vector<Vec2> kFar = {{5.0, 0.0}, {0.0, 5.0}, {-5.0, 0.0}, {0.0, -5.0}};

std::vector<Vec2> withPoint(Vec2 p) {
  std::vector<Vec2> r = kFar;
  r.push_back(p);
  return r;
}

}  // namespace

TEST(Decision, ClearPassesTheCommandThrough) {
  Rig r;
  r.world(1.0, kFar);
  const Twist2 cmd{0.7, -0.2};
  const Decision d = r.lim.evaluate(1.0, &cmd);
  EXPECT_EQ(d.state, State::kClear);
  EXPECT_EQ(d.cmd_out.v, 0.7);
  EXPECT_EQ(d.cmd_out.w, -0.2);
  EXPECT_EQ(d.scale, 1.0);
  EXPECT_EQ(d.field, "front_right");
  EXPECT_NEAR(d.nearest_clearance, 4.58, 1e-9);  // (0, +-5) is 4.58 m from the sides
  EXPECT_NEAR(d.nearest_range, 5.0, 1e-9);
}

TEST(Decision, AReturnInTheStopFieldOfTheCommandStopsBeforeItAccelerates) {
  Rig r;
  r.world(1.0, withPoint({0.40 + 0.6, 0.0}));  // the robot stands; the stop field at 1 m/s is 0.8 m
  const Twist2 cmd{1.0, 0.0};
  Decision d = r.lim.evaluate(1.0, &cmd);
  EXPECT_EQ(d.state, State::kStop);
  EXPECT_EQ(d.cmd_out.v, 0.0);
  EXPECT_EQ(d.cmd_out.w, 0.0);
  EXPECT_EQ(d.field_source, "command");
  EXPECT_EQ(d.field, "front");
  EXPECT_NEAR(d.free_distance, 0.6, 1e-9);
  EXPECT_NEAR(d.stop_distance, 0.8, 1e-9);
  EXPECT_NEAR(d.nearest_clearance, 0.6, 1e-9);
  EXPECT_NEAR(d.nearest_bearing, 0.0, 1e-9);
  // Slowly (0.3 m/s: stop field 0.205 m) it may go on, slowed: 0.6 m is in its slow field.
  const Twist2 slow{0.3, 0.0};
  d = r.lim.evaluate(1.05, &slow);
  EXPECT_EQ(d.state, State::kSlow);
  const double ds = expectedStop(0.3);
  EXPECT_NEAR(d.scale, 0.3 + 0.7 * (0.6 - ds) / 1.0, 1e-9);
  EXPECT_NEAR(d.cmd_out.v, 0.3 * d.scale, 1e-12);
  // Backing away from it is clear.
  const Twist2 back{-0.5, 0.0};
  d = r.lim.evaluate(1.1, &back);
  EXPECT_EQ(d.state, State::kClear);
  EXPECT_EQ(d.cmd_out.v, -0.5);
}

TEST(Decision, TheCurrentMotionsFieldStopsTooWhateverTheCommand) {
  Rig r;
  // Driving at 1 m/s, a person 0.6 m ahead; the command turns on the spot (which would not
  // touch them): the base is still moving into them, so it is stopped.
  r.world(1.0, withPoint({0.40 + 0.6, 0.0}), {1.0, 0.0});
  const Twist2 turn{0.0, 0.5};
  const Decision d = r.lim.evaluate(1.0, &turn);
  EXPECT_EQ(d.state, State::kStop);
  EXPECT_EQ(d.field_source, "current");
  EXPECT_EQ(d.cmd_out.w, 0.0);
}

TEST(Decision, TurningOnTheSpotBesideSomethingStops) {
  Rig r;
  r.world(1.0, withPoint(polar(0.55, 60.0)));
  const Twist2 left{0.0, 1.0}, straight{0.5, 0.0};
  EXPECT_EQ(r.lim.evaluate(1.0, &left).state, State::kStop);
  EXPECT_EQ(r.lim.evaluate(1.01, &straight).state, State::kClear);
}

TEST(Decision, BlindScansStop) {
  Rig r;
  const Twist2 cmd{0.5, 0.0};
  // No valid return at all (all NaN, or all +inf / out of range: nothing seen is not "free").
  ScanGeometry g;
  g.angle_increment = 0.01;
  g.range_min = 0.3;
  g.range_max = 35.0;
  std::vector<Vec2> pts;
  scanReturns(g, std::vector<float>(512, NAN), pts);
  r.world(1.0, pts);
  Decision d = r.lim.evaluate(1.0, &cmd);
  EXPECT_EQ(d.state, State::kBlind);
  EXPECT_EQ(d.cmd_out.v, 0.0);
  scanReturns(g, std::vector<float>(512, std::numeric_limits<float>::infinity()), pts);
  r.world(1.1, pts);
  EXPECT_EQ(r.lim.evaluate(1.1, &cmd).state, State::kBlind);
  // A scan the node could not use (no TF).
  r.lim.setScan(kFar, 1.2, false, "no TF base_link <- laser");
  d = r.lim.evaluate(1.2, &cmd);
  EXPECT_EQ(d.state, State::kBlind);
  EXPECT_NE(d.reason.find("no TF"), std::string::npos);
  // A good scan again: clear.
  r.world(1.3, kFar);
  EXPECT_EQ(r.lim.evaluate(1.3, &cmd).state, State::kClear);
}

TEST(Decision, StaleScanOrOdometryStops) {
  Rig r;
  const Twist2 cmd{0.5, 0.0};
  EXPECT_EQ(r.lim.evaluate(0.5, &cmd).state, State::kStale);  // nothing yet
  r.world(1.0, kFar);
  EXPECT_EQ(r.lim.evaluate(1.29, &cmd).state, State::kClear);
  Decision d = r.lim.evaluate(1.31, &cmd);  // scan_timeout 0.3 s
  EXPECT_EQ(d.state, State::kStale);
  EXPECT_EQ(d.cmd_out.v, 0.0);
  EXPECT_NE(d.reason.find("scan"), std::string::npos);
  // Fresh scan, odometry 0.6 s old (odom_timeout 0.5 s).
  r.lim.setScan(kFar, 1.6);
  d = r.lim.evaluate(1.6, &cmd);
  EXPECT_EQ(d.state, State::kStale);
  EXPECT_NE(d.reason.find("odometry"), std::string::npos);
  // Non-finite odometry counts as none.
  r.lim.setOdom({kNaN, 0.0}, 1.6);
  EXPECT_EQ(r.lim.evaluate(1.6, &cmd).state, State::kStale);
  r.lim.setOdom({}, 1.6);
  EXPECT_EQ(r.lim.evaluate(1.6, &cmd).state, State::kClear);
}

TEST(Decision, NoLiveInputGivesZero) {
  Rig r;
  r.world(1.0, kFar);
  const Decision d = r.lim.evaluate(1.0, nullptr);
  EXPECT_EQ(d.state, State::kNoInput);
  EXPECT_EQ(d.cmd_out.v, 0.0);
  EXPECT_EQ(d.cmd_out.w, 0.0);
}

TEST(Decision, CommandsAreClampedToTheRobotsLimits) {
  Rig r;
  r.world(1.0, kFar);
  const Twist2 cmd{3.0, 0.0};
  const Decision d = r.lim.evaluate(1.0, &cmd);
  EXPECT_EQ(d.state, State::kClear);
  EXPECT_NEAR(d.cmd_out.v, 1.0, 1e-12);
}

TEST(Decision, InterventionsAreCountedOncePerEpisodeAndTimed) {
  Rig r;
  const Twist2 cmd{1.0, 0.0}, zero{0.0, 0.0};
  const auto blocked = withPoint({0.40 + 0.5, 0.0});
  const auto slowed = withPoint({0.40 + 1.3, 0.0});
  double t = 1.0;
  for (int i = 0; i < 10; ++i, t += 0.05) {  // 0.5 s stopped
    r.world(t, blocked);
    r.lim.evaluate(t, &cmd);
  }
  for (int i = 0; i < 4; ++i, t += 0.05) {  // 0.2 s slowed
    r.world(t, slowed);
    EXPECT_EQ(r.lim.evaluate(t, &cmd).state, State::kSlow);
  }
  for (int i = 0; i < 4; ++i, t += 0.05) {  // a zero command in the stop field: no intervention
    r.world(t, blocked);
    r.lim.evaluate(t, &zero);
  }
  r.world(t, blocked);
  r.lim.evaluate(t, &cmd);  // a second stop
  t += 0.5;
  r.lim.evaluate(t, &cmd);  // scan now 0.5 s old: stale
  const Counters& c = r.lim.counters();
  EXPECT_EQ(c.stops, 2u);
  EXPECT_EQ(c.slowdowns, 1u);
  EXPECT_EQ(c.stale_stops, 1u);
  EXPECT_EQ(c.blind_stops, 0u);
  EXPECT_NEAR(c.slow_time, 0.2, 1e-9);
  EXPECT_NEAR(c.stop_time, 0.5 + 0.5, 1e-9);
}

// ----------------------------------------------------------------------------------------
// Closed loop: a base braking at acc_lim_x, a 10 Hz scan delivered 20 ms after capture, the
// limiter deciding at 20 Hz. A person steps in just inside the stop field of 1 m/s.

TEST(ClosedLoop, FromOneMetrePerSecondTheRobotStopsInsideItsStopField) {
  const double d_stop = expectedStop(1.0);  // 0.8 m
  for (double phase : {0.0, 0.025, 0.05, 0.075, 0.099}) {
    SafetyLimiter lim(panther(), LimiterParams{});
    const double dt = 0.001, appear = 1.0 + phase;
    const Twist2 cmd{1.0, 0.0};
    double x = 0.0, v = 1.0, out_v = 1.0, person = kInf, x_appear = 0.0;
    std::vector<Vec2> pending;
    double pending_stamp = -1.0;
    auto scene = [&](double robot_x) {
      std::vector<Vec2> r = kFar;
      if (std::isfinite(person)) r.emplace_back(person - robot_x, 0.0);
      return r;
    };
    lim.setScan(scene(x), 0.0);
    lim.setOdom({v, 0.0}, 0.0);
    for (int k = 0; k <= 5000; ++k) {
      const double t = k * dt;
      if (t >= appear && !std::isfinite(person)) {
        person = x + 0.40 + d_stop - 0.01;  // its near side, just inside the stop field
        x_appear = x;
      }
      if (k % 100 == 0) {  // lidar capture, delivered 20 ms later
        pending = scene(x);
        pending_stamp = t;
      }
      if (pending_stamp >= 0.0 && t >= pending_stamp + 0.02 - 1e-9) {
        lim.setScan(pending, pending_stamp);
        pending_stamp = -1.0;
      }
      if (k % 20 == 0) lim.setOdom({v, 0.0}, t);
      if (k % 50 == 0) out_v = lim.evaluate(t, &cmd).cmd_out.v;
      if (t < appear) {
        v = 1.0;  // cruising
      } else {
        const double dv = std::clamp(out_v - v, -1.0 * dt, 1.0 * dt);  // acc_lim_x
        v += dv;
      }
      x += v * dt;
    }
    const double gap = person - (x + 0.40);
    std::printf("phase %.3f s: travelled %.3f m after the step-in, gap left %.3f m\n", phase, x - x_appear, gap);
    EXPECT_NEAR(v, 0.0, 1e-9) << phase;
    EXPECT_GT(gap, 0.05) << phase;                 // no contact, some margin left
    EXPECT_LE(x - x_appear, d_stop - 0.05) << phase;  // stopped inside the field it stepped into
    EXPECT_EQ(lim.counters().stops, 1u) << phase;
  }
}
