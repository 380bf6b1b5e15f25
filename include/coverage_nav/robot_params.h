// The robot description on the parameter server: config/robot.yaml, loaded once onto
// /robot by launch/robot.launch (docs/architecture.md §4). Every C++ node reads the robot's
// physical facts from here, so that no node's own config can restate (and drift from) them.
#pragma once

#include <ros/ros.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace coverage_nav {

/** A robot description that cannot be used; the message names the parameter. */
struct RobotParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/** config/robot.yaml's fields the C++ nodes use (units as there). */
struct RobotParams {
  std::vector<std::array<double, 2>> footprint;  ///< m, polygon in base_link
  double max_vel_x = 0.0;        ///< m/s
  double max_vel_theta = 0.0;    ///< rad/s
  double acc_lim_x = 0.0;        ///< m/s^2
  double acc_lim_theta = 0.0;    ///< rad/s^2
  double lidar_min_range = 0.0;  ///< m, nearer returns are not measurements
  double lidar_max_range = 0.0;  ///< m, farther returns are not measurements
  double lidar_rate = 0.0;       ///< Hz, scans per second

  /** Axis-aligned bounds of the footprint: {min_x, max_x, min_y, max_y}. */
  std::array<double, 4> bounds() const {
    std::array<double, 4> b{footprint[0][0], footprint[0][0], footprint[0][1], footprint[0][1]};
    for (const auto& p : footprint) {
      b[0] = std::min(b[0], p[0]);
      b[1] = std::max(b[1], p[0]);
      b[2] = std::min(b[2], p[1]);
      b[3] = std::max(b[3], p[1]);
    }
    return b;
  }

  /** Distance from base_link to the farthest footprint vertex. */
  double circumradius() const {
    double r = 0.0;
    for (const auto& p : footprint) r = std::max(r, std::hypot(p[0], p[1]));
    return r;
  }
};

namespace robot_params_detail {

inline std::string missing(const std::string& name) {
  return name + ": not set (load config/robot.yaml onto /robot: launch/robot.launch)";
}

inline double number(const XmlRpc::XmlRpcValue& v, const std::string& where) {
  XmlRpc::XmlRpcValue& x = const_cast<XmlRpc::XmlRpcValue&>(v);  // XmlRpc's casts are non-const
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(x);
  if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(x);
  throw RobotParamError(where + ": not a number");
}

// costmap_2d's string form "[[x, y], ...]" is accepted too: tools set footprints that way.
inline std::vector<double> footprintNumbers(XmlRpc::XmlRpcValue& v, const std::string& where) {
  std::vector<double> xs;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeArray || v[i].size() != 2)
        throw RobotParamError(where + ": point " + std::to_string(i) + " is not a pair [x, y]");
      xs.push_back(number(v[i][0], where));
      xs.push_back(number(v[i][1], where));
    }
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::string text = static_cast<std::string>(v);
    for (char& c : text)
      if (c == '[' || c == ']' || c == ',') c = ' ';
    std::istringstream is(text);
    double x;
    while (is >> x) xs.push_back(x);
    if (!is.eof() || xs.size() % 2) throw RobotParamError(where + ": cannot read '" + static_cast<std::string>(v) + "'");
  } else {
    throw RobotParamError(where + ": must be a list [[x, y], ...] or its string form");
  }
  return xs;
}

inline double positive(const ros::NodeHandle& nh, const std::string& name, bool zero_ok = false) {
  double x = 0.0;
  const std::string where = nh.resolveName(name);
  if (!nh.getParam(name, x)) throw RobotParamError(missing(where));
  if (!std::isfinite(x) || x < 0.0 || (x == 0.0 && !zero_ok))
    throw RobotParamError(where + (zero_ok ? ": must be >= 0" : ": must be > 0"));
  return x;
}

}  // namespace robot_params_detail

/** The footprint of the robot description under `ns`; throws RobotParamError. */
inline std::vector<std::array<double, 2>> readRobotFootprint(const std::string& ns = "/robot") {
  const ros::NodeHandle nh(ns);
  const std::string where = nh.resolveName("footprint");
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam("footprint", v)) throw RobotParamError(robot_params_detail::missing(where));
  const std::vector<double> xs = robot_params_detail::footprintNumbers(v, where);
  if (xs.size() < 6) throw RobotParamError(where + ": needs at least 3 points");
  std::vector<std::array<double, 2>> fp;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) fp.push_back({xs[i], xs[i + 1]});
  return fp;
}

/** The robot description under `ns` (default /robot); throws RobotParamError. */
inline RobotParams readRobotParams(const std::string& ns = "/robot") {
  using robot_params_detail::positive;
  const ros::NodeHandle nh(ns), lidar(nh, "lidar");
  RobotParams r;
  r.footprint = readRobotFootprint(ns);
  r.max_vel_x = positive(nh, "max_vel_x");
  r.max_vel_theta = positive(nh, "max_vel_theta");
  r.acc_lim_x = positive(nh, "acc_lim_x");
  r.acc_lim_theta = positive(nh, "acc_lim_theta");
  r.lidar_min_range = positive(lidar, "min_range", true);
  r.lidar_max_range = positive(lidar, "max_range");
  r.lidar_rate = positive(lidar, "rate");
  return r;
}

}  // namespace coverage_nav
