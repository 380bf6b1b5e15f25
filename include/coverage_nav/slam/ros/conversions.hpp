// Message <-> core conversions for the slam node (its only ROS-aware helpers besides the
// parameters).
#pragma once

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/LaserScan.h>

#include <string>
#include <vector>

#include "coverage_nav/localizer/ros/conversions.hpp"
#include "coverage_nav/slam/slam.hpp"

namespace coverage_nav {
namespace slam {

/// "" and the scan with the sensor's pose in base_link, or why the message is unusable.
std::string fromMessage(const sensor_msgs::LaserScan& msg, const Pose2D& sensor_in_base,
                        RangeScan& out);

/// The planar part of a transform (yaw about z); false if it is not finite.
bool fromMessage(const geometry_msgs::Transform& msg, Pose2D& out);

// Poses and transforms as the localizer writes them (one Pose2D for both nodes).
using localizer::toPoseMessage;
using localizer::toTransformMessage;
/// A planar covariance (x, y, yaw) in the 6 x 6 layout of PoseWithCovariance.
boost::array<double, 36> toCovarianceMessage(const Matrix3& cov);

nav_msgs::OccupancyGrid toMessage(const OccupancyGridData& grid, const std::string& frame,
                                  const ros::Time& stamp);
nav_msgs::Path toMessage(const std::vector<TrajectoryPoint>& trajectory, const std::string& frame,
                         const ros::Time& stamp);

}  // namespace slam
}  // namespace coverage_nav
