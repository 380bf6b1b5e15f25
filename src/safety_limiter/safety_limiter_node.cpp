// safety_limiter node: the only publisher of the base's /cmd_vel (docs/architecture.md §5, issue 20).
//   inputs  /cmd_vel/<source> (geometry_msgs/Twist, one per entry of ~topics, as twist_mux),
//           /scan (sensor_msgs/LaserScan, the raw one), /odom (nav_msgs/Odometry)
//   outputs /cmd_vel (geometry_msgs/Twist), /safety/state (coverage_nav/SafetyState)
// A thin adapter around coverage_nav::safety::{TwistMux, SafetyLimiter}: it reads the
// parameters, converts messages, looks up TF for a scan that is not in robot_base_frame, and
// publishes at ~frequency and at once on every input command and every scan. A stop
// publishes zero at once: the base then brakes at its own deceleration limit.
//
// The robot's geometry (footprint, acc_lim_x, acc_lim_theta, max_vel_x, max_vel_theta) has
// no default here: it is the robot description on /robot (config/robot.yaml, loaded by
// launch/robot.launch), and the node refuses to start without it. `safety_limiter --print-defaults` prints the other
// parameters' compiled-in defaults as YAML (a test compares them with
// config/safety_limiter.yaml).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/function.hpp>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "coverage_nav/SafetyState.h"
#include "coverage_nav/robot_params.h"
#include "coverage_nav/safety_limiter.h"

namespace coverage_nav {
namespace {

using safety::Decision;
using safety::FieldParams;
using safety::LimiterParams;
using safety::MuxInput;
using safety::State;
using safety::Twist2;
using safety::Vec2;

constexpr double kWarnPeriod = 5.0;  // s (wall), between repeated warnings of one kind
constexpr double kLogPeriod = 0.5;   // s (wall), between two state-change logs; the ones between are summed up

struct NodeParams {
  double frequency = 20.0;                   // Hz, /cmd_vel and /safety/state rate
  std::string robot_base_frame = "base_link";  // frame of the footprint and the fields
};

// The defaults of config/safety_limiter.yaml's mux (twist_mux `topics`).
std::vector<MuxInput> defaultInputs() {
  return {{"navigation", "/cmd_vel/navigation", 0.5, 10},
          {"rl", "/cmd_vel/rl", 0.5, 15},
          {"mission", "/cmd_vel/mission", 0.5, 20}};
}

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(XmlRpc::XmlRpcValue& v, const std::string& where) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  throw ConfigError(where + ": not a number");
}

std::vector<MuxInput> readInputs(const ros::NodeHandle& pnh) {
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("topics", v)) return defaultInputs();
  const std::string where = pnh.resolveName("topics");
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw ConfigError(where + ": must be a list");
  std::vector<MuxInput> out;
  for (int i = 0; i < v.size(); ++i) {
    XmlRpc::XmlRpcValue& e = v[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("name") || !e.hasMember("topic") ||
        !e.hasMember("timeout") || !e.hasMember("priority"))
      throw ConfigError(at + ": needs {name, topic, timeout, priority}");
    if (e["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        e["topic"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        e["priority"].getType() != XmlRpc::XmlRpcValue::TypeInt)
      throw ConfigError(at + ": name and topic must be strings, priority an integer");
    MuxInput in;
    in.name = static_cast<std::string>(e["name"]);
    in.topic = static_cast<std::string>(e["topic"]);
    in.timeout = number(e["timeout"], at + ".timeout");
    in.priority = static_cast<int>(e["priority"]);
    out.push_back(in);
  }
  return out;
}

// Every optional parameter, named once: loading and --print-defaults use this table.
struct ParamRef {
  const char* name;
  double* d = nullptr;
  int* i = nullptr;
  std::string* s = nullptr;
};

std::vector<ParamRef> paramTable(FieldParams& f, LimiterParams& l, NodeParams& n) {
  return {{"frequency", &n.frequency},
          {"robot_base_frame", nullptr, nullptr, &n.robot_base_frame},
          {"scan_timeout", &l.scan_timeout},
          {"odom_timeout", &l.odom_timeout},
          {"min_valid_returns", nullptr, &l.min_valid_returns},
          {"footprint_padding", &f.footprint_padding},
          {"brake_decel", &f.brake_decel},
          {"brake_decel_theta", &f.brake_decel_theta},
          {"latency", &f.latency},
          {"stop_margin", &f.stop_margin},
          {"slow_margin", &f.slow_margin},
          {"slow_min_scale", &f.slow_min_scale},
          {"trans_stopped_vel", &f.trans_stopped_vel},
          {"rot_stopped_vel", &f.rot_stopped_vel}};
}

void printDefaults() {
  FieldParams f;
  LimiterParams l;
  NodeParams n;
  for (const ParamRef& r : paramTable(f, l, n)) {
    if (r.d) std::printf("%s: %.10g\n", r.name, *r.d);
    else if (r.i) std::printf("%s: %d\n", r.name, *r.i);
    else std::printf("%s: %s\n", r.name, r.s->c_str());
  }
  std::printf("topics:\n");
  for (const MuxInput& in : defaultInputs())
    std::printf("  - {name: %s, topic: %s, timeout: %.10g, priority: %d}\n", in.name.c_str(), in.topic.c_str(),
                in.timeout, in.priority);
}

class SafetyLimiterNode {
 public:
  SafetyLimiterNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : listener_(tf_) {
    FieldParams f;
    LimiterParams l;
    for (const ParamRef& r : paramTable(f, l, np_)) {
      if (r.d) pnh.param(r.name, *r.d, *r.d);
      else if (r.i) pnh.param(r.name, *r.i, *r.i);
      else pnh.param(r.name, *r.s, *r.s);
    }
    const RobotParams robot = readRobotParams();
    for (const auto& p : robot.footprint) f.footprint.emplace_back(p[0], p[1]);
    f.acc_lim_x = robot.acc_lim_x;
    f.acc_lim_theta = robot.acc_lim_theta;
    f.max_vel_x = robot.max_vel_x;
    f.max_vel_theta = robot.max_vel_theta;
    std::string why;
    if (!safety::validate(f, why)) throw ConfigError(pnh.getNamespace() + "/" + why);
    if (!(np_.frequency > 0.0) || !(l.scan_timeout > 0.0) || !(l.odom_timeout > 0.0))
      throw ConfigError(pnh.getNamespace() + ": need frequency, scan_timeout and odom_timeout > 0");
    std::vector<MuxInput> inputs = readInputs(pnh);
    if (!safety::TwistMux::validate(inputs, why)) throw ConfigError(pnh.getNamespace() + "/" + why);
    const std::string out_topic = nh.resolveName("cmd_vel");
    for (const MuxInput& in : inputs)
      if (nh.resolveName(in.topic) == out_topic)
        throw ConfigError(pnh.getNamespace() + "/topics: input '" + in.name + "' reads the output " + out_topic);
    limiter_ = std::make_unique<safety::SafetyLimiter>(f, l);
    mux_ = std::make_unique<safety::TwistMux>(inputs);

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    state_pub_ = nh.advertise<SafetyState>("safety/state", 5);
    scan_sub_ = nh.subscribe("scan", 1, &SafetyLimiterNode::onScan, this, ros::TransportHints().tcpNoDelay());
    odom_sub_ = nh.subscribe("odom", 1, &SafetyLimiterNode::onOdom, this, ros::TransportHints().tcpNoDelay());
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      boost::function<void(const geometry_msgs::TwistConstPtr&)> cb = [this, i](const geometry_msgs::TwistConstPtr& m) {
        onInput(i, *m);
      };
      input_subs_.push_back(nh.subscribe<geometry_msgs::Twist>(inputs[i].topic, 1, cb, ros::VoidConstPtr(),
                                                              ros::TransportHints().tcpNoDelay()));
    }
    timer_ = nh.createTimer(ros::Duration(1.0 / np_.frequency), &SafetyLimiterNode::onTimer, this);

    std::ostringstream os;
    for (const MuxInput& in : inputs) os << " " << in.name << "(" << in.topic << ", priority " << in.priority << ")";
    const auto& fp = limiter_->fields();
    ROS_INFO("safety_limiter: inputs%s; stop field at 1 m/s %.2f m, braking at %.2f m/s^2, latency %.2f s; "
             "scan_timeout %.2f s",
             os.str().c_str(), fp.stopDistance({1.0, 0.0}), fp.brakeDecel(), f.latency, l.scan_timeout);
  }

 private:
  void onInput(std::size_t i, const geometry_msgs::Twist& m) {
    const Twist2 cmd{m.linear.x, m.angular.z};
    const bool finite = cmd.finite() && std::isfinite(m.linear.y) && std::isfinite(m.linear.z) &&
                        std::isfinite(m.angular.x) && std::isfinite(m.angular.y);
    const double now = ros::Time::now().toSec();
    if (!mux_->push(i, finite ? cmd : Twist2{NAN, NAN}, now)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "safety_limiter: input '%s' sent a non-finite command, rejected (%llu so far)",
                        mux_->inputs()[i].name.c_str(), static_cast<unsigned long long>(mux_->rejected()));
      return;
    }
    step();
  }

  void onOdom(const nav_msgs::OdometryConstPtr& m) {
    const double stamp = m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec();
    const Twist2 cur{m->twist.twist.linear.x, m->twist.twist.angular.z};
    if (!cur.finite())
      ROS_WARN_THROTTLE(kWarnPeriod, "safety_limiter: non-finite odometry twist, ignored");
    limiter_->setOdom(cur, stamp);
  }

  void onScan(const sensor_msgs::LaserScanConstPtr& m) {
    const double stamp = m->header.stamp.isZero() ? ros::Time::now().toSec() : m->header.stamp.toSec();
    safety::ScanGeometry g;
    g.angle_min = m->angle_min;
    g.angle_increment = m->angle_increment;
    g.range_min = m->range_min;
    g.range_max = m->range_max;
    std::string why;
    bool ok = std::isfinite(g.angle_min) && std::isfinite(g.angle_increment) && g.angle_increment != 0.0;
    if (!ok) why = "bad angle_min / angle_increment";
    else ok = mountOf(m->header.frame_id, g, why);
    if (!ok) {
      ROS_WARN_THROTTLE(kWarnPeriod, "safety_limiter: scan unusable (%s): blind, stopping", why.c_str());
      limiter_->setScan({}, stamp, false, why);
    } else {
      if (!std::isfinite(g.range_min)) g.range_min = 0.0;
      if (!std::isfinite(g.range_max) || g.range_max <= 0.0) g.range_max = safety::kInf;
      safety::scanReturns(g, m->ranges, returns_);
      limiter_->setScan(returns_, stamp);
    }
    step();
  }

  // The scan frame in robot_base_frame (latest TF: the lidar is rigidly mounted).
  bool mountOf(const std::string& frame, safety::ScanGeometry& g, std::string& why) {
    if (frame.empty() || frame == np_.robot_base_frame || frame == "/" + np_.robot_base_frame) return true;
    try {
      const auto t = tf_.lookupTransform(np_.robot_base_frame, frame, ros::Time(0));
      const auto& q = t.transform.rotation;
      g.mount_x = t.transform.translation.x;
      g.mount_y = t.transform.translation.y;
      g.mount_yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
      if (!std::isfinite(g.mount_x) || !std::isfinite(g.mount_y) || !std::isfinite(g.mount_yaw)) {
        why = "TF " + np_.robot_base_frame + " <- " + frame + " is not finite";
        return false;
      }
      return true;
    } catch (const tf2::TransformException& e) {
      why = "no TF " + np_.robot_base_frame + " <- " + frame + ": " + e.what();
      return false;
    }
  }

  void onTimer(const ros::TimerEvent&) { step(); }

  void step() {
    const double now = ros::Time::now().toSec();
    const int k = mux_->select(now);
    const Twist2* cmd = k >= 0 ? &mux_->command(static_cast<std::size_t>(k)) : nullptr;
    const Decision d = limiter_->evaluate(now, cmd);
    geometry_msgs::Twist out;
    out.linear.x = d.cmd_out.v;
    out.angular.z = d.cmd_out.w;
    cmd_pub_.publish(out);
    const std::string input = k >= 0 ? mux_->inputs()[static_cast<std::size_t>(k)].name : "";
    publishState(d, input, out);
    logChange(d, input);
  }

  void publishState(const Decision& d, const std::string& input, const geometry_msgs::Twist& out) {
    SafetyState s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = np_.robot_base_frame;
    s.state = safety::stateName(d.state);
    s.reason = d.reason;
    s.active_input = input;
    s.active_field = d.field;
    s.field_source = d.field_source;
    s.scale = d.scale;
    s.stop_distance = d.stop_distance;
    s.slow_distance = d.slow_distance;
    s.free_distance = d.free_distance;
    s.nearest_range = d.nearest_range;
    s.nearest_bearing = d.nearest_bearing;
    s.nearest_clearance = d.nearest_clearance;
    s.scan_age = d.scan_age;
    s.odom_age = d.odom_age;
    s.cmd_in.linear.x = d.cmd_in.v;
    s.cmd_in.angular.z = d.cmd_in.w;
    s.cmd_out = out;
    const safety::Counters& c = limiter_->counters();
    s.stops = static_cast<uint32_t>(c.stops);
    s.slowdowns = static_cast<uint32_t>(c.slowdowns);
    s.stale_stops = static_cast<uint32_t>(c.stale_stops);
    s.blind_stops = static_cast<uint32_t>(c.blind_stops);
    s.rejected_commands = static_cast<uint32_t>(mux_->rejected());
    s.stop_time = c.stop_time;
    s.slow_time = c.slow_time;
    state_pub_.publish(s);
  }

  // Every change of state (or of the winning input) at INFO, at most one line per
  // kLogPeriod of wall time: a line says how many changes it sums up, and a change left
  // unlogged is logged once the period has passed.
  void logChange(const Decision& d, const std::string& input) {
    if (!started_) {
      started_ = true;
      current_state_ = logged_state_ = d.state;
      current_input_ = input;
      last_log_ = ros::WallTime::now();
      ROS_INFO("safety_limiter: starts %s [input %s]: %s", safety::stateName(d.state), input.empty() ? "-" : input.c_str(),
               d.reason.c_str());
      return;
    }
    if (d.state != current_state_ || input != current_input_) {
      ++changes_;
      current_state_ = d.state;
      current_input_ = input;
    }
    const ros::WallTime now = ros::WallTime::now();
    if (changes_ == 0 || (now - last_log_).toSec() < kLogPeriod) return;
    char extra[64] = "";
    if (changes_ > 1) std::snprintf(extra, sizeof extra, " (%d changes since the last line)", changes_);
    ROS_INFO("safety_limiter: %s -> %s [input %s]: %s%s", safety::stateName(logged_state_),
             safety::stateName(d.state), input.empty() ? "-" : input.c_str(), d.reason.c_str(), extra);
    logged_state_ = d.state;
    last_log_ = now;
    changes_ = 0;
  }

  NodeParams np_;
  std::unique_ptr<safety::SafetyLimiter> limiter_;
  std::unique_ptr<safety::TwistMux> mux_;
  std::vector<Vec2> returns_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher cmd_pub_, state_pub_;
  ros::Subscriber scan_sub_, odom_sub_;
  std::vector<ros::Subscriber> input_subs_;
  ros::Timer timer_;
  State logged_state_ = State::kNoInput, current_state_ = State::kNoInput;
  std::string current_input_;
  ros::WallTime last_log_;
  int changes_ = 0;
  bool started_ = false;
};

}  // namespace
}  // namespace coverage_nav

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--print-defaults")) {  // compared with the YAML by a test
      coverage_nav::printDefaults();
      return 0;
    }
  }
  ros::init(argc, argv, "safety_limiter");
  ros::NodeHandle nh, pnh("~");
  try {
    coverage_nav::SafetyLimiterNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("safety_limiter: refusing to start: %s", e.what());
    return 1;
  }
  return 0;
}
