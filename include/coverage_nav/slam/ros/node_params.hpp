// Parameters of the slam node, read once from its private namespace under gmapping's names
// (slam_toolbox's for loop closure and search windows, amcl's for the initial pose);
// config/slam.yaml lists them with units and reasons.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "coverage_nav/slam/slam_params.hpp"

namespace coverage_nav {
namespace slam {

struct NodeParams {
  SlamParams core;
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  std::string map_frame = "map";
  double map_update_interval = 5.0;        ///< s (scan time) between map rebuilds
  double transform_publish_period = 0.05;  ///< s between map->odom broadcasts; 0: none
  double transform_timeout = 0.2;          ///< s to wait for a scan's odom->base_link
};

struct LoadedParams {
  NodeParams params;
  std::vector<std::string> errors;   ///< unusable values, each naming its parameter
  std::vector<std::string> ignored;  ///< names under the namespace this node does not read
};

/// Reads and checks every parameter; absent ones keep their defaults.
LoadedParams loadNodeParams(const ros::NodeHandle& private_nh);

}  // namespace slam
}  // namespace coverage_nav
