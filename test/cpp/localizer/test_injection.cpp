// Recovery injection from the sensor-driven proposal (pf/injection.hpp): candidates that
// fit the scan are drawn, and the draws stay spread over every basin that fits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coverage_nav/localizer/localizer.hpp"
#include "coverage_nav/localizer/pf/injection.hpp"
#include "coverage_nav/localizer/testing/synthetic.hpp"

using namespace coverage_nav::localizer;

namespace {

bool near(const Pose2D& a, const Pose2D& b, double max_d, double max_yaw) {
  return std::hypot(a.x - b.x, a.y - b.y) <= max_d && std::fabs(angleDiff(a.yaw, b.yaw)) <= max_yaw;
}

}  // namespace

TEST(InjectionPool, DrawsFarMoreOftenNearTheTruePoseThanUniformly) {
  const synthetic::GridMap map = synthetic::makeRoom(12.0, 10.0, 0.05);
  Localizer loc;
  loc.setMap(map.geometry, map.occupancy);
  LikelihoodFieldLaserModel laser;
  laser.setMap(loc.map());
  std::mt19937_64 rng(11);
  const Pose2D truth{4.0, 6.5, 0.7};
  const std::vector<Point2> pts =
      laser.selectEndpoints(synthetic::simulateScan(map, truth, 512, 35.0, 0.015, rng));
  InjectionPool pool;
  // 500 injected particles, 10 candidates each.
  pool.build(5000, 500, [&](InjectionPool::Rng& r) { return loc.randomFreePose(r); },
             [&](const Pose2D& p) { return laser.logLikelihood(p, pts); }, rng);
  ASSERT_EQ(pool.size(), 5000u);
  int pooled = 0, drawn = 0;
  for (const Pose2D& p : pool.poses()) pooled += near(p, truth, 0.5, 0.3);
  for (int i = 0; i < 500; ++i) drawn += near(pool.draw(rng), truth, 0.5, 0.3);
  // Uniform: about 5000 * (pi 0.5^2 * 0.6 rad) / (~100 m^2 * 2 pi) = 2 near the truth
  // in the pool, 0.2 in 500 uniform draws (measured: 5 in the pool, 21 drawn).
  EXPECT_LE(pooled, 10);
  EXPECT_GE(drawn, 15);
}

TEST(InjectionPool, TemperingKeepsTheDrawsSpread) {
  // Two equally good places and many poor ones: draws go to both, not to the single best.
  InjectionPool pool;
  std::mt19937_64 rng(3);
  int next = 0;
  pool.build(1000, 100,
             [&](InjectionPool::Rng&) { return Pose2D{static_cast<double>(next++ % 10), 0, 0}; },
             [](const Pose2D& p) { return p.x == 2 || p.x == 7 ? -10.0 - 0.001 * p.x : -500.0; },
             rng);
  int at2 = 0, at7 = 0;
  for (int i = 0; i < 1000; ++i) {
    const Pose2D p = pool.draw(rng);
    at2 += p.x == 2;
    at7 += p.x == 7;
  }
  EXPECT_GT(at2, 300);
  EXPECT_GT(at7, 300);
  EXPECT_EQ(at2 + at7, 1000);  // nothing at the poor places
  InjectionPool none;
  none.build(0, 10, [](InjectionPool::Rng&) { return Pose2D{}; },
             [](const Pose2D&) { return 0.0; }, rng);
  EXPECT_TRUE(none.empty());
}
