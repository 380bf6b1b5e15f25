// Message <-> core conversions for the localizer node (the only ROS-aware helpers).
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseWithCovariance.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>

#include <string>

#include "coverage_nav/localizer/initial_pose.hpp"
#include "coverage_nav/localizer/localizer.hpp"

namespace coverage_nav {
namespace localizer {

/// Grid geometry and cells of a map; `error` says why it cannot be used (empty: fine).
bool fromMessage(const nav_msgs::OccupancyGrid& msg, GridGeometry& geometry,
                 std::vector<int8_t>& cells, std::string& error);

/// Scan ranges with the sensor's pose in the base frame.
RangeScan fromMessage(const sensor_msgs::LaserScan& msg, const Pose2D& sensor_in_base);

Pose2D fromMessage(const geometry_msgs::Pose& msg);
Pose2D fromMessage(const geometry_msgs::Transform& msg);
/// The numbers of a pose with covariance, for checkInitialPose.
PoseWithCovarianceInput fromMessage(const geometry_msgs::PoseWithCovariance& msg);

geometry_msgs::Pose toPoseMessage(const Pose2D& pose);
geometry_msgs::Transform toTransformMessage(const Pose2D& pose);
geometry_msgs::PoseWithCovariance toMessage(const PoseEstimate& estimate);

/// True when every entry of the pose and covariance is a finite number.
bool isFinite(const geometry_msgs::PoseWithCovariance& msg);

}  // namespace localizer
}  // namespace coverage_nav
