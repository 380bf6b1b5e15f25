#include "params.hpp"

#include <ros/ros.h>

#include "coverage_nav/navigation/param_tree_ros.hpp"

namespace coverage_nav {
namespace nav {

MoveBaseConfig loadMoveBaseConfig() {
  const std::string ns = ros::this_node::getName();
  ParamReader reader(snapshotParams(ns), ns);
  const ParamValue robot = snapshotParams("/robot");
  const bool has_robot = ros::param::has("/robot");
  MoveBaseConfig config = readMoveBaseConfig(reader, has_robot ? &robot : nullptr);
  for (const auto& w : reader.warnings()) ROS_WARN("%s", w.c_str());
  const std::string ignored = reader.ignoredWarning();
  if (!ignored.empty()) ROS_WARN("%s", ignored.c_str());
  return config;
}

}  // namespace nav
}  // namespace coverage_nav
