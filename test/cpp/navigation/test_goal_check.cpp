// Goal poses as they arrive: NaN / Inf anywhere, a zero or a non-unit quaternion are refused
// with the field named; a unit quaternion (within rounding) at any finite position passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "coverage_nav/navigation/goal_check.hpp"

using namespace coverage_nav::nav;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

RawPose facing(double yaw) {
  RawPose p;
  p.position[0] = 2.0;
  p.position[1] = -3.0;
  p.orientation[2] = std::sin(yaw / 2);
  p.orientation[3] = std::cos(yaw / 2);
  return p;
}

}  // namespace

TEST(GoalCheck, AUnitQuaternionAtAFinitePositionPasses) {
  for (double yaw : {0.0, 1.0, -2.5, M_PI}) EXPECT_EQ(goalPoseError(facing(yaw)), "") << yaw;
  RawPose rounded = facing(0.3);
  for (double& q : rounded.orientation) q *= 1.004;  // |q|^2 = 1.008: rounding
  EXPECT_EQ(goalPoseError(rounded), "");
}

TEST(GoalCheck, NanOrInfAnywhereIsRefusedNamingTheField) {
  const char* names[7] = {"position.x", "position.y", "position.z", "orientation.x",
                          "orientation.y", "orientation.z", "orientation.w"};
  for (double bad : {kNan, kInf, -kInf}) {
    for (int i = 0; i < 7; ++i) {
      RawPose p = facing(0.5);
      (i < 3 ? p.position[i] : p.orientation[i - 3]) = bad;
      const std::string why = goalPoseError(p);
      EXPECT_NE(why.find(std::string("pose.") + names[i] + " is "), std::string::npos) << why;
    }
  }
}

TEST(GoalCheck, ZeroAndNonUnitQuaternionsAreRefused) {
  RawPose zero = facing(0.0);
  zero.orientation[3] = 0.0;
  EXPECT_EQ(goalPoseError(zero), "pose.orientation is a zero quaternion (no heading)");
  RawPose half = facing(0.0);
  half.orientation[3] = 0.5;
  EXPECT_EQ(goalPoseError(half), "pose.orientation is not a unit quaternion (norm 0.5)");
  RawPose huge = facing(0.0);
  huge.orientation[3] = 1e200;  // its squared norm overflows to inf
  EXPECT_NE(goalPoseError(huge).find("not a unit quaternion"), std::string::npos);
}
