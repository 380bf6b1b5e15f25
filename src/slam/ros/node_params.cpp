#include "coverage_nav/slam/ros/node_params.hpp"


#include <algorithm>
#include <cmath>
#include <set>

namespace coverage_nav {
namespace slam {

namespace {

// Reads typed values, recording a parameter of the wrong type as an error (nh.param would
// silently keep the default, and a typo'd YAML value would go unnoticed).
class Reader {
 public:
  Reader(const ros::NodeHandle& nh, LoadedParams& out) : nh_(nh), out_(out) {}

  void number(const std::string& name, double& value) {
    known_.insert(name);
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) value = static_cast<double>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) value = static_cast<int>(v);
    else out_.errors.push_back(name + " must be a number");
  }

  void integer(const std::string& name, int& value) {
    double d = value;
    number(name, d);
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 1e9) value = static_cast<int>(d);
    else out_.errors.push_back(name + " must be a whole number");
  }

  void boolean(const std::string& name, bool& value) {
    known_.insert(name);
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) value = static_cast<bool>(v);
    else out_.errors.push_back(name + " must be true or false");
  }

  void text(const std::string& name, std::string& value) {
    known_.insert(name);
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString && !static_cast<std::string>(v).empty())
      value = static_cast<std::string>(v);
    else out_.errors.push_back(name + " must be a non-empty string");
  }

  // Names under the private namespace that none of the reads above asked for.
  std::vector<std::string> unread() const {
    std::vector<std::string> all, out;
    nh_.getParamNames(all);
    const std::string prefix = nh_.getNamespace() + "/";
    for (const std::string& name : all) {
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string rel = name.substr(prefix.size());
      if (!known_.count(rel)) out.push_back(rel);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  const ros::NodeHandle& nh_;
  LoadedParams& out_;
  std::set<std::string> known_;
};

void readCore(Reader& r, SlamParams& c) {
  r.number("initial_pose_x", c.initial_pose.x);
  r.number("initial_pose_y", c.initial_pose.y);
  r.number("initial_pose_a", c.initial_pose.yaw);
  r.number("maxRange", c.range.max_range);
  r.number("maxUrange", c.range.max_usable_range);
  r.number("linearUpdate", c.update.linear_update);
  r.number("angularUpdate", c.update.angular_update);
  r.number("temporalUpdate", c.update.temporal_update);
  r.number("minimumScore", c.minimum_score);
  double dimension = 2.0 * c.match_window.linear;
  r.number("correlation_search_space_dimension", dimension);
  c.match_window.linear = 0.5 * dimension;
  r.number("correlation_search_space_resolution", c.match_resolution);
  r.number("correlation_search_space_smear_deviation", c.match_smear);
  r.number("coarse_search_angle_offset", c.match_window.angular);
  r.number("coarse_angle_resolution", c.match_window.angle_step_max);
  r.number("fine_search_angle_offset", c.match_window.angle_step_min);
  r.integer("scan_buffer_size", c.scan_buffer_size);
  r.number("scan_buffer_maximum_scan_distance", c.scan_buffer_maximum_scan_distance);
  LoopClosureParams& l = c.loop;
  r.boolean("do_loop_closing", l.enabled);
  r.number("loop_search_maximum_distance", l.search_maximum_distance);
  r.integer("loop_match_minimum_chain_size", l.minimum_chain_size);
  r.number("loop_match_minimum_response_fine", l.minimum_response);
  double loop_dimension = 2.0 * l.window.linear;
  r.number("loop_search_space_dimension", loop_dimension);
  l.window.linear = 0.5 * loop_dimension;
  r.number("loop_search_space_resolution", l.resolution);
  r.number("loop_search_space_smear_deviation", l.smear);
  r.number("loop_search_minimum_travel_distance", l.minimum_travel);
  r.number("loop_search_spacing", l.search_spacing);
  r.number("loop_huber_delta", c.optimizer.huber_delta);
  r.number("loop_outlier_chi2", c.optimizer.outlier_chi2);
  // One yaw window for both searches, as slam_toolbox; the submap's keyframes are never
  // loop candidates (they are already matched against).
  l.window.angular = c.match_window.angular;
  l.window.angle_step_max = c.match_window.angle_step_max;
  l.window.angle_step_min = c.match_window.angle_step_min;
  l.exclude_recent = c.scan_buffer_size;
  r.number("delta", c.map.resolution);
  r.number("xmin", c.map.xmin);
  r.number("ymin", c.map.ymin);
  r.number("xmax", c.map.xmax);
  r.number("ymax", c.map.ymax);
  r.number("occ_thresh", c.map.occ_thresh);
}

void checkNode(const NodeParams& p, std::vector<std::string>& errors) {
  auto require = [&](bool ok, const std::string& name, const std::string& what, double v) {
    if (!ok) errors.push_back(name + " must be " + what + ", got " + std::to_string(v));
  };
  require(std::isfinite(p.map_update_interval) && p.map_update_interval > 0.0,
          "map_update_interval", "finite and > 0", p.map_update_interval);
  require(std::isfinite(p.transform_publish_period) && p.transform_publish_period >= 0.0,
          "transform_publish_period", "finite and >= 0", p.transform_publish_period);
  require(std::isfinite(p.transform_timeout) && p.transform_timeout >= 0.0, "transform_timeout",
          "finite and >= 0", p.transform_timeout);
  if (p.map_frame == p.odom_frame || p.odom_frame == p.base_frame || p.map_frame == p.base_frame)
    errors.push_back("map_frame, odom_frame and base_frame must be three different frames");
}

}  // namespace

LoadedParams loadNodeParams(const ros::NodeHandle& nh) {
  LoadedParams out;
  NodeParams& p = out.params;
  Reader r(nh, out);
  r.text("base_frame", p.base_frame);
  r.text("odom_frame", p.odom_frame);
  r.text("map_frame", p.map_frame);
  r.number("map_update_interval", p.map_update_interval);
  r.number("transform_publish_period", p.transform_publish_period);
  r.number("transform_timeout", p.transform_timeout);
  readCore(r, p.core);
  checkNode(p, out.errors);
  const std::vector<std::string> core = validateParams(p.core);
  out.errors.insert(out.errors.end(), core.begin(), core.end());
  out.ignored = r.unread();
  return out;
}

}  // namespace slam
}  // namespace coverage_nav
