// Validation of a goal pose as it arrives, before any transform (no ROS).
#pragma once

#include <string>

namespace coverage_nav {
namespace nav {

/** A goal pose's numbers as geometry_msgs/Pose holds them. */
struct RawPose {
  double position[3] = {0.0, 0.0, 0.0};          // x, y, z (m)
  double orientation[4] = {0.0, 0.0, 0.0, 1.0};  // quaternion x, y, z, w
};

/** Largest |x² + y² + z² + w² - 1| of a goal's quaternion taken for rounding. */
constexpr double kQuaternionTolerance = 0.01;

/** Why a goal (or a plan request's start) cannot be used, naming the field ("" when it
 * can; "pose.orientation.z is nan"): a NaN or infinite number, a zero quaternion, a
 * quaternion off unit norm. A NaN fails every comparison, so
 * "norm off by more than the tolerance" let it through; transformed, it became a NaN yaw
 * that the controller turned after at full rate (-1 rad/s, ~70 s). */
std::string goalPoseError(const RawPose& pose);

}  // namespace nav
}  // namespace coverage_nav
