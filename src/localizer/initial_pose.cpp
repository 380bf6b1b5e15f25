#include "coverage_nav/localizer/initial_pose.hpp"

#include <cmath>
#include <cstdio>

namespace coverage_nav {
namespace localizer {

namespace {

const char* const kAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

template <class... Args>
std::string format(const char* fmt, Args... args) {
  char text[256];
  std::snprintf(text, sizeof(text), fmt, args...);
  return text;
}

// "pose.covariance[35] (yaw variance)", "pose.covariance[1] (x-y)".
std::string covarianceField(int i) {
  const int r = i / 6, c = i % 6;
  const std::string what = r == c ? std::string(kAxisNames[r]) + " variance"
                                  : std::string(kAxisNames[r]) + "-" + kAxisNames[c];
  return "pose.covariance[" + std::to_string(i) + "] (" + what + ")";
}

std::string nonFiniteField(const PoseWithCovarianceInput& in) {
  const char* const quat[4] = {"x", "y", "z", "w"};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(in.position[i]))
      return format("pose.position.%s = %g: NaN or infinite values are refused", kAxisNames[i], in.position[i]);
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(in.orientation[i]))
      return format("pose.orientation.%s = %g: NaN or infinite values are refused", quat[i], in.orientation[i]);
  for (int i = 0; i < 36; ++i)
    if (!std::isfinite(in.covariance[i]))
      return format("%s = %g: NaN or infinite values are refused", covarianceField(i).c_str(), in.covariance[i]);
  return "";
}

std::string negativeVariance(const PoseWithCovarianceInput& in) {
  for (int a = 0; a < 6; ++a) {
    const double v = in.covariance[a * 7];
    if (v < 0.0) return format("%s = %g: a variance cannot be negative", covarianceField(a * 7).c_str(), v);
  }
  return "";
}

std::string quaternionError(const PoseWithCovarianceInput& in, double tolerance) {
  const auto& q = in.orientation;
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (norm2 == 0.0) return "pose.orientation is a zero quaternion (no heading)";
  if (!(std::abs(norm2 - 1.0) <= tolerance))
    return format("pose.orientation is not a unit quaternion (norm %.4g)", std::sqrt(norm2));
  return "";
}

Eigen::Matrix3d planarCovariance(const std::array<double, 36>& cov) {
  Eigen::Matrix3d c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c(r, k) = cov[kPlanarAxes[r] * 6 + kPlanarAxes[k]];
  return c;
}

// A covariance beyond the variances' product has an eigenvalue < 0: the filter's square
// root drops it and keeps the other, which the huge covariance makes huge.
std::string impossibleCorrelation(const Eigen::Matrix3d& c) {
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      if (r == k || std::abs(c(r, k)) <= std::sqrt(c(r, r)) * std::sqrt(c(k, k)) * (1.0 + 1e-9)) continue;
      return format("%s = %g exceeds the square root of its variances' product (|correlation| > 1)",
                    covarianceField(kPlanarAxes[r] * 6 + kPlanarAxes[k]).c_str(), c(r, k));
    }
  return "";
}

std::string offMap(const Pose2D& p, const LikelihoodField* map) {
  if (!map || map->empty()) return "";  // nothing to check against yet
  const GridGeometry& g = map->geometry();
  const double x1 = g.origin_x + g.width * g.resolution, y1 = g.origin_y + g.height * g.resolution;
  if (!(p.x >= g.origin_x && p.x < x1 && p.y >= g.origin_y && p.y < y1))
    return format("pose.position (%g, %g) is off the map [%g, %g] x [%g, %g] m", p.x, p.y, g.origin_x, x1,
                  g.origin_y, y1);
  if (map->isOccupied(p.x, p.y)) return format("pose.position (%g, %g) lies in an occupied map cell", p.x, p.y);
  return "";
}

// Scales each axis whose variance exceeds its limit down to it; the covariances scale with
// both of their axes, so the correlations stay. Returns what was clamped.
std::string clampVariances(Eigen::Matrix3d& c, const InitialPoseLimits& limits) {
  std::string clamped;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  for (int a = 0; a < 3; ++a) {
    const double max = a < 2 ? limits.max_xy_variance : limits.max_yaw_variance;
    if (!(c(a, a) > max)) continue;
    scale(a) = std::sqrt(max / c(a, a));
    clamped += format("%s%s = %g clamped to %g", clamped.empty() ? "" : ", ",
                      covarianceField(kPlanarAxes[a] * 7).c_str(), c(a, a), max);
  }
  c = scale.asDiagonal() * c * scale.asDiagonal();
  return clamped;
}

}  // namespace

InitialPoseCheck checkInitialPose(const PoseWithCovarianceInput& in, const LikelihoodField* map,
                                  const InitialPoseLimits& limits) {
  InitialPoseCheck out;
  out.error = nonFiniteField(in);
  if (out.error.empty()) out.error = negativeVariance(in);
  if (out.error.empty()) out.error = quaternionError(in, limits.quaternion_tolerance);
  if (!out.ok()) return out;
  const auto& q = in.orientation;
  out.pose = Pose2D{in.position[0], in.position[1], yawOfQuaternion(q[0], q[1], q[2], q[3])};
  out.covariance = planarCovariance(in.covariance);
  out.error = impossibleCorrelation(out.covariance);
  if (out.error.empty()) out.error = offMap(out.pose, map);
  if (out.ok()) out.clamped = clampVariances(out.covariance, limits);
  return out;
}

}  // namespace localizer
}  // namespace coverage_nav
