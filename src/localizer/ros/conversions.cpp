#include "coverage_nav/localizer/ros/conversions.hpp"

#include <algorithm>
#include <cmath>

namespace coverage_nav {
namespace localizer {

bool fromMessage(const nav_msgs::OccupancyGrid& msg, GridGeometry& g, std::vector<int8_t>& cells,
                 std::string& error) {
  const auto& info = msg.info;
  const auto& q = info.origin.orientation;
  if (info.width == 0 || info.height == 0 || msg.data.size() != size_t(info.width) * info.height) {
    error = "map is empty or its data size does not match width x height";
    return false;
  }
  if (!(info.resolution > 0.0f) || !std::isfinite(info.origin.position.x) ||
      !std::isfinite(info.origin.position.y)) {
    error = "map resolution or origin is not a usable number";
    return false;
  }
  if (std::fabs(yawOfQuaternion(q.x, q.y, q.z, q.w)) > 1e-3) {
    error = "rotated map origins are not supported";
    return false;
  }
  g.width = static_cast<int>(info.width);
  g.height = static_cast<int>(info.height);
  g.resolution = info.resolution;
  g.origin_x = info.origin.position.x;
  g.origin_y = info.origin.position.y;
  cells.assign(msg.data.begin(), msg.data.end());
  return true;
}

RangeScan fromMessage(const sensor_msgs::LaserScan& msg, const Pose2D& sensor_in_base) {
  RangeScan s;
  s.ranges = msg.ranges;
  s.angle_min = msg.angle_min;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.sensor_pose = sensor_in_base;
  return s;
}

Pose2D fromMessage(const geometry_msgs::Pose& m) {
  const auto& q = m.orientation;
  return {m.position.x, m.position.y, yawOfQuaternion(q.x, q.y, q.z, q.w)};
}

Pose2D fromMessage(const geometry_msgs::Transform& m) {
  const auto& q = m.rotation;
  return {m.translation.x, m.translation.y, yawOfQuaternion(q.x, q.y, q.z, q.w)};
}

PoseWithCovarianceInput fromMessage(const geometry_msgs::PoseWithCovariance& m) {
  const auto& p = m.pose.position;
  const auto& q = m.pose.orientation;
  PoseWithCovarianceInput in;
  in.position = {p.x, p.y, p.z};
  in.orientation = {q.x, q.y, q.z, q.w};
  std::copy(m.covariance.begin(), m.covariance.end(), in.covariance.begin());
  return in;
}

geometry_msgs::Pose toPoseMessage(const Pose2D& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x;
  m.position.y = p.y;
  m.orientation.z = std::sin(0.5 * p.yaw);
  m.orientation.w = std::cos(0.5 * p.yaw);
  return m;
}

geometry_msgs::Transform toTransformMessage(const Pose2D& p) {
  const geometry_msgs::Pose pose = toPoseMessage(p);
  geometry_msgs::Transform t;
  t.translation.x = pose.position.x;
  t.translation.y = pose.position.y;
  t.rotation = pose.orientation;
  return t;
}

geometry_msgs::PoseWithCovariance toMessage(const PoseEstimate& e) {
  geometry_msgs::PoseWithCovariance m;
  m.pose = toPoseMessage(e.mean);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) m.covariance[kPlanarAxes[r] * 6 + kPlanarAxes[k]] = e.covariance(r, k);
  return m;
}

bool isFinite(const geometry_msgs::PoseWithCovariance& m) {
  const auto& p = m.pose.position;
  const auto& q = m.pose.orientation;
  for (double v : {p.x, p.y, p.z, q.x, q.y, q.z, q.w})
    if (!std::isfinite(v)) return false;
  for (double v : m.covariance)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace localizer
}  // namespace coverage_nav
