// Parameters of the localizer node, read once from the private namespace with amcl's
// names (config/localizer.yaml lists them with units).
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "coverage_nav/localizer/localizer.hpp"

namespace coverage_nav {
namespace localizer {

struct NodeParams {
  LocalizerParams filter;
  std::string global_frame_id = "map";
  std::string odom_frame_id = "odom";
  std::string base_frame_id = "base_link";
  double transform_tolerance = 0.1;  ///< s, map→odom is stamped this far in the future
  bool tf_broadcast = true;          ///< false: publish poses only (e.g. beside fake_localization)
  Pose2D initial_pose;               ///< initial_pose_x / _y / _a
  Eigen::Matrix3d initial_cov = Eigen::Vector3d(0.25, 0.25, 0.0685).asDiagonal();
};

/// Reads every parameter (amcl names, defaults in the struct declarations).
NodeParams loadNodeParams(const ros::NodeHandle& private_nh);

}  // namespace localizer
}  // namespace coverage_nav
