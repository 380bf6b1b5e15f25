// Likelihood-field laser model: beam scores, beam selection and pose discrimination.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coverage_nav/localizer/sensors/laser_model.hpp"
#include "coverage_nav/localizer/testing/synthetic.hpp"

using namespace coverage_nav::localizer;

TEST(LaserModel, BeamLikelihoodIsTheHitRandMixture) {
  LaserModelParams p;
  p.z_hit = 0.9;
  p.z_rand = 0.1;
  p.sigma_hit = 0.2;
  LikelihoodFieldLaserModel model(p);
  RangeScan scan;
  scan.range_max = 20.0;
  model.selectEndpoints(scan);  // fixes the random-reading range at 20 m
  const double at0 = 0.9 / (std::sqrt(2 * M_PI) * 0.2) + 0.1 / 20.0;
  EXPECT_NEAR(model.beamLogLikelihood(0.0), std::log(at0), 1e-12);
  EXPECT_NEAR(model.beamLogLikelihood(0.2),
              std::log(0.9 * std::exp(-0.5) / (std::sqrt(2 * M_PI) * 0.2) + 0.1 / 20.0), 1e-12);
  EXPECT_NEAR(model.beamLogLikelihood(50.0), std::log(0.1 / 20.0), 1e-9);  // floor
}

TEST(LaserModel, SelectsAtMostMaxBeamsOfTheValidOnes) {
  LaserModelParams p;
  p.max_beams = 10;
  LikelihoodFieldLaserModel model(p);
  RangeScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2 * M_PI / 100;
  scan.range_min = 0.3;
  scan.range_max = 30.0;
  scan.sensor_pose = Pose2D{0.1, 0.0, 0.0};
  for (int i = 0; i < 100; ++i) scan.ranges.push_back(i % 2 ? 2.0f : NAN);  // 50 valid
  scan.ranges[1] = 0.1f;   // too short
  scan.ranges[3] = 30.0f;  // max range: no return
  const std::vector<Point2> pts = model.selectEndpoints(scan);
  ASSERT_EQ(pts.size(), 10u);
  for (const Point2& q : pts) EXPECT_NEAR(std::hypot(q.x - 0.1, q.y), 2.0, 1e-6);
  scan.ranges.assign(100, NAN);
  EXPECT_TRUE(model.selectEndpoints(scan).empty());
}

TEST(LaserModel, TruePoseScoresBestAgainstOffsets) {
  const synthetic::GridMap map = synthetic::makeRoom(10.0, 8.0, 0.05);
  const LikelihoodField field(map.geometry, map.occupancy, 2.0);
  LikelihoodFieldLaserModel model;
  model.setMap(&field);
  std::mt19937_64 rng(5);
  const Pose2D truth{4.0, 3.0, 0.4};
  const RangeScan scan = synthetic::simulateScan(map, truth, 360, 30.0, 0.01, rng);
  const std::vector<Point2> pts = model.selectEndpoints(scan);
  ASSERT_EQ(pts.size(), 60u);
  const double best = model.logLikelihood(truth, pts);
  for (const Pose2D& off : {Pose2D{0.1, 0, 0}, Pose2D{0, -0.1, 0}, Pose2D{0, 0, 0.05},
                            Pose2D{1.0, 1.0, 2.0}})
    EXPECT_LT(model.logLikelihood(compose(truth, off), pts), best);
}
