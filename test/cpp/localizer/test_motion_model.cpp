// Odometry motion model: decomposition round trips and the moments of its samples.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coverage_nav/localizer/sensors/odom_motion_model.hpp"

using namespace coverage_nav::localizer;

namespace {

void expectPoseNear(const Pose2D& a, const Pose2D& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(angleDiff(a.yaw, b.yaw), 0.0, tol);
}

}  // namespace

TEST(OdomMotionModel, DecomposeThenApplyReproducesTheMotion) {
  const Pose2D from{1.0, -2.0, 0.7};
  for (const Pose2D& rel : {Pose2D{0.5, 0.1, 0.2}, Pose2D{-0.4, 0.05, -0.1},
                            Pose2D{0.0, 0.0, 1.2}, Pose2D{0.3, -0.3, 3.0}}) {
    const Pose2D to = compose(from, rel);
    expectPoseNear(OdomMotionModel::apply(from, OdomMotionModel::decompose(from, to)), to, 1e-9);
  }
}

TEST(OdomMotionModel, ReversingIsABackwardTranslationNotAHalfTurn) {
  const Pose2D from{0.0, 0.0, 0.0};
  const OdomDelta d = OdomMotionModel::decompose(from, Pose2D{-0.5, 0.0, 0.0});
  EXPECT_NEAR(d.trans, -0.5, 1e-12);
  EXPECT_NEAR(d.rot1, 0.0, 1e-12);
  EXPECT_NEAR(d.rot2, 0.0, 1e-12);
}

TEST(OdomMotionModel, TurningInPlaceHasNoTranslationNoise) {
  const OdomDelta d = OdomMotionModel::decompose(Pose2D{}, Pose2D{0.0, 0.0, 0.8});
  EXPECT_DOUBLE_EQ(d.rot1, 0.0);
  EXPECT_DOUBLE_EQ(d.rot2, 0.8);
  OdomModelParams p;
  p.alpha4 = 0.0;
  const OdomDelta sd = OdomMotionModel(p).noiseStddev(d);
  EXPECT_DOUBLE_EQ(sd.trans, 0.0);
  EXPECT_NEAR(sd.rot2, std::sqrt(p.alpha1) * 0.8, 1e-12);
}

TEST(OdomMotionModel, SampleMomentsMatchTheNoiseModel) {
  OdomModelParams p{0.05, 0.01, 0.04, 0.02};
  const OdomMotionModel model(p);
  const Pose2D start{2.0, 1.0, -0.3};
  const OdomDelta d{0.2, 1.0, -0.1};
  const OdomDelta sd = model.noiseStddev(d);
  EXPECT_NEAR(sd.trans, std::sqrt(0.04 * 1.0 + 0.02 * (0.04 + 0.01)), 1e-12);
  std::mt19937_64 rng(11);
  const int n = 20000;
  double sum_trans = 0, sum_trans2 = 0, sum_yaw = 0, sum_yaw2 = 0;
  for (int i = 0; i < n; ++i) {
    const Pose2D s = model.sample(start, d, sd, rng);
    const OdomDelta got = OdomMotionModel::decompose(start, s);
    sum_trans += got.trans;
    sum_trans2 += got.trans * got.trans;
    const double dyaw = angleDiff(s.yaw, start.yaw);
    sum_yaw += dyaw;
    sum_yaw2 += dyaw * dyaw;
  }
  const double mt = sum_trans / n, my = sum_yaw / n;
  EXPECT_NEAR(mt, d.trans, 4 * sd.trans / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_trans2 / n - mt * mt), sd.trans, 0.03 * sd.trans);
  // Final heading = rot1 + rot2 with independent noises.
  const double sd_yaw = std::hypot(sd.rot1, sd.rot2);
  EXPECT_NEAR(my, d.rot1 + d.rot2, 4 * sd_yaw / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_yaw2 / n - my * my), sd_yaw, 0.03 * sd_yaw);
}

TEST(OdomMotionModel, ZeroAlphasMakeSamplingDeterministic) {
  const OdomMotionModel model(OdomModelParams{0, 0, 0, 0});
  std::mt19937_64 rng(1);
  const Pose2D from{0, 0, 0}, to{0.3, 0.2, 0.5};
  const OdomDelta d = OdomMotionModel::decompose(from, to);
  expectPoseNear(model.sample(from, d, model.noiseStddev(d), rng), to, 1e-12);
}
