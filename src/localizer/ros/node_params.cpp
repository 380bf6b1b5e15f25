#include "coverage_nav/localizer/ros/node_params.hpp"

#include <ros/ros.h>

#include "coverage_nav/navigation/param_tree_ros.hpp"

namespace coverage_nav {
namespace localizer {

NodeParams loadNodeParams(const ros::NodeHandle& nh) {
  ParamReader reader(snapshotParams(nh.getNamespace()), nh.getNamespace());
  NodeParams p = readAmclParams(reader);
  for (const auto& w : reader.warnings()) ROS_WARN("%s", w.c_str());
  const std::string ignored = reader.ignoredWarning();
  if (!ignored.empty()) ROS_WARN("%s", ignored.c_str());
  return p;
}

}  // namespace localizer
}  // namespace coverage_nav
