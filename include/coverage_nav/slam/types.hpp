// Shared vocabulary of the SLAM core (ROS-free): the localizer's planar pose algebra and
// scan struct are reused, so both components and their synthetic tools speak one language.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "coverage_nav/localizer/pose2d.hpp"
#include "coverage_nav/localizer/sensors/laser_model.hpp"

namespace coverage_nav {
namespace slam {

using localizer::angleDiff;
using localizer::between;
using localizer::compose;
using localizer::inverse;
using localizer::normalizeAngle;
using localizer::Point2;
using localizer::Pose2D;
using localizer::RangeScan;

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

/// Point p (given in the frame `frame`) expressed in frame's parent.
inline Point2 transformPoint(const Pose2D& frame, const Point2& p) {
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  return {frame.x + c * p.x - s * p.y, frame.y + s * p.x + c * p.y};
}

/// A covariance of (x, y, yaw) given in a frame rotated by `yaw`, seen from the parent
/// frame (R Σ Rᵀ with R the rotation acting on x, y only). Use -yaw for the inverse.
inline Matrix3 rotateCovariance(const Matrix3& cov, double yaw) {
  Matrix3 r = Matrix3::Identity();
  r(0, 0) = std::cos(yaw);
  r(0, 1) = -std::sin(yaw);
  r(1, 0) = std::sin(yaw);
  r(1, 1) = std::cos(yaw);
  return r * cov * r.transpose();
}

/// A keyframe's pose at the time of its scan (the optimised trajectory's element).
struct TrajectoryPoint {
  double stamp = 0.0;  ///< s, the scan's stamp
  Pose2D pose;         ///< base_link in the map frame
};

}  // namespace slam
}  // namespace coverage_nav
