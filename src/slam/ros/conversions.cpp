#include "coverage_nav/slam/ros/conversions.hpp"

#include <cmath>

namespace coverage_nav {
namespace slam {

std::string fromMessage(const sensor_msgs::LaserScan& msg, const Pose2D& sensor_in_base,
                        RangeScan& out) {
  const std::string bad = checkScanLayout(msg.angle_min, msg.angle_max, msg.angle_increment,
                                          msg.ranges.size(), msg.intensities.size());
  if (!bad.empty()) return bad;
  out.ranges = msg.ranges;
  out.angle_min = msg.angle_min;
  out.angle_increment = msg.angle_increment;
  out.range_min = msg.range_min;
  out.range_max = msg.range_max;
  out.sensor_pose = sensor_in_base;
  return "";
}

bool fromMessage(const geometry_msgs::Transform& m, Pose2D& out) {
  out = localizer::fromMessage(m);
  return out.isFinite();
}

boost::array<double, 36> toCovarianceMessage(const Matrix3& cov) {
  boost::array<double, 36> out{};
  const int index[3] = {0, 1, 5};  // x, y and yaw among x y z roll pitch yaw
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[index[r] * 6 + index[c]] = cov(r, c);
  return out;
}

nav_msgs::OccupancyGrid toMessage(const OccupancyGridData& grid, const std::string& frame,
                                  const ros::Time& stamp) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.info.map_load_time = stamp;
  m.info.resolution = static_cast<float>(grid.geometry.resolution);
  m.info.width = static_cast<uint32_t>(grid.geometry.width);
  m.info.height = static_cast<uint32_t>(grid.geometry.height);
  m.info.origin.position.x = grid.geometry.origin_x;
  m.info.origin.position.y = grid.geometry.origin_y;
  m.info.origin.orientation.w = 1.0;
  m.data = grid.data;
  return m;
}

nav_msgs::Path toMessage(const std::vector<TrajectoryPoint>& trajectory, const std::string& frame,
                         const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  path.poses.reserve(trajectory.size());
  for (const TrajectoryPoint& p : trajectory) {
    geometry_msgs::PoseStamped s;
    s.header.frame_id = frame;
    s.header.stamp.fromSec(std::max(0.0, p.stamp));
    s.pose = toPoseMessage(p.pose);
    path.poses.push_back(s);
  }
  return path;
}

}  // namespace slam
}  // namespace coverage_nav
