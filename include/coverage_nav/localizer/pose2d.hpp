// Planar pose algebra shared by the localizer's filter, models and node (ROS-free).
#pragma once

#include <cmath>

namespace coverage_nav {
namespace localizer {

/// Wraps an angle to (-pi, pi].
inline double normalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// Smallest signed difference a - b, in (-pi, pi].
inline double angleDiff(double a, double b) { return normalizeAngle(a - b); }

/// Heading (rad) of a quaternion (x, y, z, w) about z; any norm but zero.
inline double yawOfQuaternion(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

/// A pose in the plane: position (m) and heading (rad).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw); }
};

/// a ⊕ b: pose b, expressed in the frame of a, expressed in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalizeAngle(a.yaw + b.yaw)};
}

/// a⁻¹: the parent frame seen from a.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, normalizeAngle(-a.yaw)};
}

/// a⁻¹ ⊕ b: pose b seen from a (both in the same parent frame).
inline Pose2D between(const Pose2D& a, const Pose2D& b) { return compose(inverse(a), b); }

}  // namespace localizer
}  // namespace coverage_nav
