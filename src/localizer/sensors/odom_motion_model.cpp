#include "coverage_nav/localizer/sensors/odom_motion_model.hpp"

#include <cmath>

namespace coverage_nav {
namespace localizer {

namespace {
// Below this translation the heading of the displacement is numerically meaningless
// (turning in place): all of the rotation goes into rot2.
constexpr double kMinTranslation = 1e-3;  // m
}  // namespace

OdomDelta OdomMotionModel::decompose(const Pose2D& from, const Pose2D& to) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  OdomDelta d;
  d.trans = std::hypot(dx, dy);
  if (d.trans >= kMinTranslation) {
    d.rot1 = angleDiff(std::atan2(dy, dx), from.yaw);
    // Reversing: describe it as a backwards translation, not as a half turn.
    if (std::fabs(d.rot1) > M_PI / 2) {
      d.rot1 = normalizeAngle(d.rot1 + M_PI);
      d.trans = -d.trans;
    }
  }
  d.rot2 = angleDiff(angleDiff(to.yaw, from.yaw), d.rot1);
  return d;
}

Pose2D OdomMotionModel::apply(const Pose2D& pose, const OdomDelta& d) {
  const double heading = pose.yaw + d.rot1;
  return {pose.x + d.trans * std::cos(heading), pose.y + d.trans * std::sin(heading),
          normalizeAngle(heading + d.rot2)};
}

OdomDelta OdomMotionModel::noiseStddev(const OdomDelta& d) const {
  const double t2 = d.trans * d.trans, r1 = d.rot1 * d.rot1, r2 = d.rot2 * d.rot2;
  const OdomModelParams& a = params_;
  const double rot1 = a.alpha1 * r1 + a.alpha2 * t2, trans = a.alpha3 * t2 + a.alpha4 * (r1 + r2),
               rot2 = a.alpha1 * r2 + a.alpha2 * t2;
  if (!a.corrected) return {rot1, trans, rot2};  // amcl's "diff": the variance formula as sigma
  return {std::sqrt(rot1), std::sqrt(trans), std::sqrt(rot2)};
}

}  // namespace localizer
}  // namespace coverage_nav
