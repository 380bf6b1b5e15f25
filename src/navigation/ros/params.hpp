// Reading navigation parameters (move_base / costmap_2d / navfn / dwa_local_planner names).
#pragma once

#include <ros/ros.h>

#include <stdexcept>
#include <string>

#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/move_base_core.hpp"
#include "coverage_nav/navigation/navfn.hpp"

namespace coverage_nav {
namespace nav {

/** A parameter that cannot be used; the node refuses to start with this message. */
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T v;
  return nh.getParam(name, v) ? v : fallback;
}

/**
 * The footprint of a costmap namespace: its own `footprint` (string or list of [x, y]), else a
 * circle of its `robot_radius`, else the robot description's /robot/footprint; padded by the
 * namespace's `footprint_padding`. Throws ConfigError when it is missing or does not parse.
 */
Polygon readFootprint(const ros::NodeHandle& nh);

/**
 * A velocity or acceleration limit (max_vel_x, acc_lim_x, ...): the namespace's own, else the
 * robot description's /robot/<name>. Throws ConfigError when neither is set.
 */
double robotLimit(const ros::NodeHandle& nh, const std::string& name);

NavfnParams readNavfnParams(const ros::NodeHandle& nh);
DwaParams readDwaParams(const ros::NodeHandle& nh, double controller_frequency);
MoveBaseParams readMoveBaseParams(const ros::NodeHandle& nh);

}  // namespace nav
}  // namespace coverage_nav
