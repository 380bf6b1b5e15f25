// Small value types shared by the navigation cores (no ROS).
#pragma once

#include <cmath>
#include <vector>

namespace coverage_nav {
namespace nav {

struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

/** A planar pose: x, y in metres, yaw in radians. */
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/** A body-frame velocity command for a non-holonomic base: v in m/s, w in rad/s. */
struct Twist2D {
  double v = 0.0;
  double w = 0.0;
};

using Polygon = std::vector<Point2D>;
using Path2D = std::vector<Pose2D>;

/** Wraps an angle to (-pi, pi]. */
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

inline double distance(double ax, double ay, double bx, double by) {
  return std::hypot(ax - bx, ay - by);
}

/** 2-D rigid transform applied as p' = R(yaw) p + (x, y). */
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.yaw + b.yaw)};
}

}  // namespace nav
}  // namespace coverage_nav
