// What an initial pose (/initialpose) must be before the filter starts from it: the
// localizer's policy, ROS-free. The node converts the message and calls checkInitialPose.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "coverage_nav/localizer/map/likelihood_field.hpp"
#include "coverage_nav/localizer/pose2d.hpp"

namespace coverage_nav {
namespace localizer {

/// Rows / columns of x, y and yaw in a 6x6 row-major covariance (x y z roll pitch yaw).
constexpr int kPlanarAxes[3] = {0, 1, 5};

/// geometry_msgs/PoseWithCovariance's numbers.
struct PoseWithCovarianceInput {
  std::array<double, 3> position{};                     ///< x, y, z (m)
  std::array<double, 4> orientation{{0.0, 0.0, 0.0, 1.0}};  ///< quaternion x, y, z, w
  std::array<double, 36> covariance{};                  ///< row-major, x y z roll pitch yaw
};

/// Limits of an initial pose. Variances above the maxima are clamped to them, not refused:
/// a huge variance means "near here, unsure", and its particles, spread over kilometres
/// (1e300 m²: the estimate went to -1.7e148 m), leave the map and the belief collapses.
/// A standard deviation of 5 m is as unsure as a spread of max_particles can still track;
/// for "anywhere on the map" call /global_localization instead.
struct InitialPoseLimits {
  double max_xy_variance = 25.0;            ///< m², x and y each (5 m standard deviation)
  double max_yaw_variance = M_PI * M_PI;    ///< rad² (a standard deviation of pi: any heading)
  double quaternion_tolerance = 0.01;       ///< largest |x² + y² + z² + w² - 1| taken for rounding
};

/// The outcome: the pose and planar covariance to start from, or why not.
struct InitialPoseCheck {
  std::string error;    ///< why the pose is refused, naming the field and value ("" = usable)
  std::string clamped;  ///< the variances clamped to the limits, for a warning ("" = none)
  Pose2D pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< x, y, yaw (m², rad²)
  bool ok() const { return error.empty(); }
};

/// Refuses an initial pose with a NaN or infinite number anywhere, a negative variance, a
/// zero or non-unit quaternion, an x-y-yaw covariance that no distribution has
/// (|correlation| > 1), a position off `map` or in an occupied cell of it (no check
/// without a map); clamps the variances to `limits` (scaling the covariances with them).
InitialPoseCheck checkInitialPose(const PoseWithCovarianceInput& in, const LikelihoodField* map,
                                  const InitialPoseLimits& limits = InitialPoseLimits());

}  // namespace localizer
}  // namespace coverage_nav
