#include "params.hpp"

#include <sstream>

#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/robot_params.h"

namespace coverage_nav {
namespace nav {
namespace {

// XmlRpc list of [x, y] pairs -> the string form, so one parser checks both.
std::string listToText(XmlRpc::XmlRpcValue& v, const std::string& where) {
  std::ostringstream os;
  os << "[";
  for (int i = 0; i < v.size(); ++i) {
    XmlRpc::XmlRpcValue& p = v[i];
    if (p.getType() != XmlRpc::XmlRpcValue::TypeArray || p.size() != 2)
      throw ConfigError(where + ": point " + std::to_string(i) + " is not a pair [x, y]");
    os << (i ? ", [" : "[");
    for (int k = 0; k < 2; ++k) {
      const auto t = p[k].getType();
      if (t == XmlRpc::XmlRpcValue::TypeDouble) os << static_cast<double>(p[k]);
      else if (t == XmlRpc::XmlRpcValue::TypeInt) os << static_cast<int>(p[k]);
      else throw ConfigError(where + ": point " + std::to_string(i) + " has a coordinate that is not a number");
      os << (k == 0 ? ", " : "]");
    }
  }
  os << "]";
  return os.str();
}

}  // namespace

Polygon readFootprint(const ros::NodeHandle& nh) {
  const std::string where = nh.getNamespace() + "/footprint";
  XmlRpc::XmlRpcValue v;
  Polygon fp;
  if (nh.getParam("footprint", v)) {
    std::string text;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) text = static_cast<std::string>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) text = listToText(v, where);
    else throw ConfigError(where + ": must be a list [[x, y], ...] or its string form");
    std::string err;
    if (!parseFootprint(text, fp, err)) throw ConfigError(where + ": " + err + " in '" + text + "'");
  } else if (nh.hasParam("robot_radius")) {
    const double r = param(nh, "robot_radius", 0.0);
    if (r <= 0.0) throw ConfigError(nh.getNamespace() + "/robot_radius: must be > 0");
    fp = circleFootprint(r);
  } else {
    // The usual case: the robot description's footprint (config/robot.yaml on /robot).
    try {
      for (const auto& p : readRobotFootprint()) fp.push_back({p[0], p[1]});
    } catch (const RobotParamError& e) {
      throw ConfigError(where + " and robot_radius not set, and " + e.what());
    }
  }
  return padFootprint(fp, param(nh, "footprint_padding", 0.0));
}

double robotLimit(const ros::NodeHandle& nh, const std::string& name) {
  double v;
  if (nh.getParam(name, v)) return v;
  const ros::NodeHandle robot("/robot");
  if (!robot.getParam(name, v))
    throw ConfigError(nh.resolveName(name) + " and " + robot.resolveName(name) +
                      ": not set (load config/robot.yaml onto /robot: launch/robot.launch)");
  return v;
}

NavfnParams readNavfnParams(const ros::NodeHandle& nh) {
  NavfnParams p;
  p.allow_unknown = param(nh, "allow_unknown", p.allow_unknown);
  p.default_tolerance = param(nh, "default_tolerance", p.default_tolerance);
  p.use_dijkstra = param(nh, "use_dijkstra", p.use_dijkstra);
  p.neutral_cost = param(nh, "neutral_cost", p.neutral_cost);
  p.cost_factor = param(nh, "cost_factor", p.cost_factor);
  p.escape_distance = param(nh, "escape_distance", p.escape_distance);
  return p;
}

DwaParams readDwaParams(const ros::NodeHandle& nh, double controller_frequency) {
  DwaParams p;
  p.max_vel_x = robotLimit(nh, "max_vel_x");
  p.min_vel_x = param(nh, "min_vel_x", p.min_vel_x);
  p.max_vel_theta = robotLimit(nh, "max_vel_theta");
  p.min_in_place_vel_theta = param(nh, "min_in_place_vel_theta", p.min_in_place_vel_theta);
  p.acc_lim_x = robotLimit(nh, "acc_lim_x");
  p.acc_lim_theta = robotLimit(nh, "acc_lim_theta");
  p.sim_time = param(nh, "sim_time", p.sim_time);
  p.sim_granularity = param(nh, "sim_granularity", p.sim_granularity);
  p.angular_sim_granularity = param(nh, "angular_sim_granularity", p.angular_sim_granularity);
  p.vx_samples = param(nh, "vx_samples", p.vx_samples);
  p.vth_samples = param(nh, "vth_samples", p.vth_samples);
  p.sim_period = 1.0 / controller_frequency;
  p.path_distance_bias = param(nh, "path_distance_bias", p.path_distance_bias);
  p.goal_distance_bias = param(nh, "goal_distance_bias", p.goal_distance_bias);
  p.occdist_scale = param(nh, "occdist_scale", p.occdist_scale);
  p.forward_point_distance = param(nh, "forward_point_distance", p.forward_point_distance);
  p.reverse_penalty = param(nh, "reverse_penalty", p.reverse_penalty);
  p.reverse_only_when_blocked = param(nh, "reverse_only_when_blocked", p.reverse_only_when_blocked);
  p.rotate_to_heading_min_angle = param(nh, "rotate_to_heading_min_angle", p.rotate_to_heading_min_angle);
  p.oscillation_reset_dist = param(nh, "oscillation_reset_dist", p.oscillation_reset_dist);
  p.oscillation_reset_angle = param(nh, "oscillation_reset_angle", p.oscillation_reset_angle);
  p.xy_goal_tolerance = param(nh, "xy_goal_tolerance", p.xy_goal_tolerance);
  p.yaw_goal_tolerance = param(nh, "yaw_goal_tolerance", p.yaw_goal_tolerance);
  p.latch_xy_goal_tolerance = param(nh, "latch_xy_goal_tolerance", p.latch_xy_goal_tolerance);
  p.trans_stopped_vel = param(nh, "trans_stopped_vel", p.trans_stopped_vel);
  p.rot_stopped_vel = param(nh, "rot_stopped_vel", p.rot_stopped_vel);
  if (p.max_vel_x <= 0.0 || p.min_vel_x > 0.0 || p.vx_samples < 1 || p.vth_samples < 1 || p.sim_time <= 0.0)
    throw ConfigError(nh.getNamespace() + ": need max_vel_x > 0, min_vel_x <= 0, samples >= 1, sim_time > 0");
  return p;
}

MoveBaseParams readMoveBaseParams(const ros::NodeHandle& nh) {
  MoveBaseParams p;
  p.planner_frequency = param(nh, "planner_frequency", p.planner_frequency);
  p.controller_frequency = param(nh, "controller_frequency", p.controller_frequency);
  p.planner_patience = param(nh, "planner_patience", p.planner_patience);
  p.controller_patience = param(nh, "controller_patience", p.controller_patience);
  p.oscillation_timeout = param(nh, "oscillation_timeout", p.oscillation_timeout);
  p.oscillation_distance = param(nh, "oscillation_distance", p.oscillation_distance);
  p.max_planning_retries = param(nh, "max_planning_retries", p.max_planning_retries);
  p.recovery_behavior_enabled = param(nh, "recovery_behavior_enabled", p.recovery_behavior_enabled);
  if (p.controller_frequency <= 0.0) throw ConfigError(nh.getNamespace() + "/controller_frequency: must be > 0");
  return p;
}

}  // namespace nav
}  // namespace coverage_nav
