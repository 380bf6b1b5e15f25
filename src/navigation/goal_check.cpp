#include "coverage_nav/navigation/goal_check.hpp"

#include <cmath>
#include <cstdio>

namespace coverage_nav {
namespace nav {

namespace {

// "pose.<part>.<axis> is nan", or "" when every number of the part is finite.
std::string nonFinite(const char* part, const double* values, const char* axes, int n) {
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(values[i])) continue;
    char why[96];
    std::snprintf(why, sizeof(why), "pose.%s.%c is %g", part, axes[i], values[i]);
    return why;
  }
  return "";
}

}  // namespace

std::string goalPoseError(const RawPose& pose) {
  std::string why = nonFinite("position", pose.position, "xyz", 3);
  if (why.empty()) why = nonFinite("orientation", pose.orientation, "xyzw", 4);
  if (!why.empty()) return why;
  const double* q = pose.orientation;
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (norm2 == 0.0) return "pose.orientation is a zero quaternion (no heading)";
  if (!(std::abs(norm2 - 1.0) <= kQuaternionTolerance)) {
    char why_norm[128];
    std::snprintf(why_norm, sizeof(why_norm), "pose.orientation is not a unit quaternion (norm %.4g)",
                  std::sqrt(norm2));
    return why_norm;
  }
  return "";
}

}  // namespace nav
}  // namespace coverage_nav
