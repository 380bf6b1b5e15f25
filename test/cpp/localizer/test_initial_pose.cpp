// /initialpose's policy: NaN / Inf anywhere, negative variances, zero or non-unit
// quaternions, impossible correlations and poses off the map or in a wall are refused with
// the field and value named; absurd variances (1e300 m², which sent /amcl_pose to -1.7e148)
// are clamped to InitialPoseLimits; a sound pose passes unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "coverage_nav/localizer/initial_pose.hpp"
#include "coverage_nav/localizer/pf/particle_filter.hpp"

using namespace coverage_nav::localizer;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// 10 x 8 m at 0.1 m from (-1, -2), free but for a wall column at x in [4, 4.1).
LikelihoodField roomMap() {
  GridGeometry g;
  g.width = 100;
  g.height = 80;
  g.resolution = 0.1;
  g.origin_x = -1.0;
  g.origin_y = -2.0;
  std::vector<int8_t> cells(g.width * g.height, 0);
  for (int iy = 0; iy < g.height; ++iy) cells[g.index(50, iy)] = 100;
  return LikelihoodField(g, cells, 2.0);
}

// RViz's 2D Pose Estimate: (2, 1) facing 0.5 rad, 0.25 m² in x and y, 0.0685 rad² in yaw.
PoseWithCovarianceInput rvizPose() {
  PoseWithCovarianceInput in;
  in.position = {2.0, 1.0, 0.0};
  in.orientation = {0.0, 0.0, std::sin(0.25), std::cos(0.25)};
  in.covariance[0] = in.covariance[7] = 0.25;
  in.covariance[35] = 0.0685;
  return in;
}

bool says(const InitialPoseCheck& c, const std::string& text) { return c.error.find(text) != std::string::npos; }

}  // namespace

TEST(InitialPose, ASoundPoseIsTakenAsSent) {
  const LikelihoodField map = roomMap();
  PoseWithCovarianceInput in = rvizPose();
  in.covariance[1] = in.covariance[6] = 0.1;  // x-y correlation 0.4
  const InitialPoseCheck c = checkInitialPose(in, &map);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.clamped, "");
  EXPECT_DOUBLE_EQ(c.pose.x, 2.0);
  EXPECT_DOUBLE_EQ(c.pose.y, 1.0);
  EXPECT_NEAR(c.pose.yaw, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.covariance(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(c.covariance(0, 1), 0.1);
  EXPECT_DOUBLE_EQ(c.covariance(2, 2), 0.0685);
  EXPECT_TRUE(checkInitialPose(in, nullptr).ok());  // no map yet: no map check
}

TEST(InitialPose, NanOrInfAnywhereIsRefusedNamingTheField) {
  for (double bad : {kNan, kInf, -kInf}) {
    PoseWithCovarianceInput in = rvizPose();
    in.position[1] = bad;
    EXPECT_TRUE(says(checkInitialPose(in, nullptr), "pose.position.y = ")) << bad;
    in = rvizPose();
    in.orientation[3] = bad;
    EXPECT_TRUE(says(checkInitialPose(in, nullptr), "pose.orientation.w = ")) << bad;
    for (int i : {0, 14, 31, 35}) {  // z variance and roll-pitch: never used, still refused
      in = rvizPose();
      in.covariance[i] = bad;
      const InitialPoseCheck c = checkInitialPose(in, nullptr);
      EXPECT_TRUE(says(c, "pose.covariance[" + std::to_string(i) + "]")) << c.error;
      EXPECT_TRUE(says(c, "NaN or infinite")) << c.error;
    }
  }
}

TEST(InitialPose, NegativeVariancesAreRefused) {
  for (int axis = 0; axis < 6; ++axis) {
    PoseWithCovarianceInput in = rvizPose();
    in.covariance[axis * 7] = -0.5;
    const InitialPoseCheck c = checkInitialPose(in, nullptr);
    EXPECT_TRUE(says(c, "pose.covariance[" + std::to_string(axis * 7) + "]")) << c.error;
    EXPECT_TRUE(says(c, "= -0.5: a variance cannot be negative")) << c.error;
  }
  PoseWithCovarianceInput in = rvizPose();
  in.covariance[35] = -1e-9;
  EXPECT_TRUE(says(checkInitialPose(in, nullptr), "pose.covariance[35] (yaw variance) = -1e-09"));
}

TEST(InitialPose, ZeroAndNonUnitQuaternionsAreRefused) {
  PoseWithCovarianceInput in = rvizPose();
  in.orientation = {0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(says(checkInitialPose(in, nullptr), "zero quaternion"));
  in.orientation = {0.0, 0.0, 0.0, 2.0};
  EXPECT_TRUE(says(checkInitialPose(in, nullptr), "not a unit quaternion (norm 2)"));
  in.orientation = {0.0, 0.0, 0.0, 1.004};  // rounding
  EXPECT_TRUE(checkInitialPose(in, nullptr).ok());
}

TEST(InitialPose, ACovarianceBeyondItsVariancesIsRefused) {
  PoseWithCovarianceInput in = rvizPose();
  in.covariance[1] = 1e300;  // x-y with 0.25 m² variances: an eigenvalue of -1e300
  const InitialPoseCheck c = checkInitialPose(in, nullptr);
  EXPECT_TRUE(says(c, "pose.covariance[1] (x-y) = 1e+300")) << c.error;
  in = rvizPose();
  in.covariance[30] = -0.2;  // yaw-x: 0.2 > sqrt(0.0685 * 0.25) = 0.13
  EXPECT_TRUE(says(checkInitialPose(in, nullptr), "pose.covariance[30] (yaw-x)"));
}

TEST(InitialPose, PosesOffTheMapOrInAWallAreRefused) {
  const LikelihoodField map = roomMap();
  const std::vector<std::pair<double, double>> off = {{-1.7e148, 1.0}, {9.0, 1.0}, {2.0, -2.01}, {2.0, 6.0}, {1e300, 1e300}};
  for (const auto& xy : off) {
    PoseWithCovarianceInput in = rvizPose();
    in.position[0] = xy.first;
    in.position[1] = xy.second;
    const InitialPoseCheck c = checkInitialPose(in, &map);
    EXPECT_TRUE(says(c, "is off the map [-1, 9] x [-2, 6] m")) << xy.first << " " << c.error;
  }
  PoseWithCovarianceInput in = rvizPose();
  in.position[0] = 4.05;
  EXPECT_TRUE(says(checkInitialPose(in, &map), "pose.position (4.05, 1) lies in an occupied map cell"));
  in.position[0] = 8.95;  // the last free column
  EXPECT_TRUE(checkInitialPose(in, &map).ok());
}

TEST(InitialPose, AbsurdVariancesAreClampedKeepingTheCorrelation) {
  const InitialPoseLimits limits;
  PoseWithCovarianceInput in = rvizPose();
  in.covariance[0] = in.covariance[7] = 1e300;
  in.covariance[1] = in.covariance[6] = 0.5e300;  // correlation 0.5
  in.covariance[35] = 1e6;
  const InitialPoseCheck c = checkInitialPose(in, nullptr);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_NE(c.clamped.find("pose.covariance[0] (x variance) = 1e+300 clamped to 25"), std::string::npos) << c.clamped;
  EXPECT_NE(c.clamped.find("pose.covariance[35] (yaw variance) = 1e+06 clamped to 9.8696"), std::string::npos)
      << c.clamped;
  EXPECT_DOUBLE_EQ(c.covariance(0, 0), limits.max_xy_variance);
  EXPECT_DOUBLE_EQ(c.covariance(1, 1), limits.max_xy_variance);
  EXPECT_NEAR(c.covariance(0, 1), 0.5 * limits.max_xy_variance, 1e-9);
  EXPECT_DOUBLE_EQ(c.covariance(2, 2), limits.max_yaw_variance);
  // The filter started from it stays near the pose: every particle within 10 standard deviations.
  ParticleFilterParams fp;
  fp.max_particles = 2000;
  ParticleFilter filter(fp, 7);
  filter.initGaussian(c.pose, c.covariance);
  for (const Particle& p : filter.particles()) ASSERT_LT(std::hypot(p.pose.x - 2.0, p.pose.y - 1.0), 50.0);
}
