// move_base: the MoveBase action (/move_base), /move_base_simple/goal, make_plan and
// clear_costmaps services over MoveBaseCore. Single-threaded: goal, cancel, sensor and
// timer callbacks never run at once, and a cancel publishes a zero command in its own
// callback, before the next control cycle.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetPlan.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/transform_listener.h>

#include <sstream>

#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/goal_check.hpp"
#include "params.hpp"
#include "ros_backend.hpp"

namespace coverage_nav {
namespace nav {

class MoveBaseNode {
 public:
  MoveBaseNode(const MoveBaseConfig& config, ros::NodeHandle& nh, ros::NodeHandle& pnh, tf2_ros::Buffer& tf)
      : tf_(tf),
        params_(config.move_base),
        backend_(config, pnh, tf),
        core_(params_, backend_),
        server_(nh, "move_base", false) {
    addRecoveries(config.recoveries);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    simple_sub_ = nh.subscribe("move_base_simple/goal", 1, &MoveBaseNode::onSimpleGoal, this);
    plan_srv_ = pnh.advertiseService("make_plan", &MoveBaseNode::onMakePlan, this);
    clear_srv_ = pnh.advertiseService("clear_costmaps", &MoveBaseNode::onClear, this);
    server_.registerGoalCallback([this] { onGoal(); });
    server_.registerPreemptCallback([this] { onPreempt(); });
    server_.start();
    control_timer_ = nh.createTimer(ros::Duration(1.0 / params_.controller_frequency), [this](const ros::TimerEvent&) { onControl(); });
    global_timer_ = nh.createTimer(ros::Duration(backend_.global().updatePeriod()), [this](const ros::TimerEvent&) { backend_.global().update(); });
    local_timer_ = nh.createTimer(ros::Duration(backend_.local().updatePeriod()), [this](const ros::TimerEvent&) { backend_.local().update(); });
    // Each costmap at its own publish_frequency; 0: never (costmap_2d's).
    for (CostmapROS* cm : {&backend_.global(), &backend_.local()}) {
      const double rate = cm->config().publish_frequency;
      if (rate > 0.0)
        publish_timers_.push_back(nh.createTimer(ros::Duration(1.0 / rate), [cm](const ros::TimerEvent&) { cm->publish(); }));
    }
    ROS_INFO("move_base: ready (controller %.1f Hz, %zu recovery behaviours)", params_.controller_frequency, n_recoveries_);
  }

 private:
  void addRecoveries(const std::vector<RecoveryConfig>& list) {
    for (const RecoveryConfig& r : list) {
      switch (r.kind) {
        case RecoveryConfig::Kind::ClearCostmap:
          core_.addRecovery(std::make_unique<ClearCostmapRecovery>(r.name, r.reset_distance));
          break;
        case RecoveryConfig::Kind::Rotate:
          core_.addRecovery(std::make_unique<RotateRecovery>(r.name, r.max_vel_theta, r.acc_lim_theta));
          break;
        case RecoveryConfig::Kind::BackUp:
          core_.addRecovery(std::make_unique<BackUpRecovery>(r.name, r.backup_distance, r.backup_speed));
          break;
      }
      ++n_recoveries_;
    }
  }

  void publish(const Twist2D& cmd) {
    geometry_msgs::Twist t;
    t.linear.x = cmd.v;
    t.angular.z = cmd.w;
    cmd_pub_.publish(t);
  }

  /** The `what` ("goal", "start") pose in the global frame; false with a reason when its
   * numbers are unusable (goalPoseError) or TF cannot do it. */
  bool toGlobal(const geometry_msgs::PoseStamped& in, Pose2D& out, std::string& why, const char* what = "goal") {
    const std::string& frame = backend_.global().globalFrame();
    const auto& p = in.pose.position;
    const auto& o = in.pose.orientation;
    const std::string bad = goalPoseError(RawPose{{p.x, p.y, p.z}, {o.x, o.y, o.z, o.w}});
    if (!bad.empty()) {
      why = std::string(what) + " refused: " + bad;
      return false;
    }
    try {
      geometry_msgs::PoseStamped g = in;
      g.header.stamp = ros::Time(0);  // the latest transform: goals are not tied to a moment
      if (g.header.frame_id.empty()) g.header.frame_id = frame;
      const auto p = tf_.transform(g, frame, ros::Duration(0.2));
      out = {p.pose.position.x, p.pose.position.y, tf2::getYaw(p.pose.orientation)};
      return true;
    } catch (const tf2::TransformException& e) {
      why = std::string("cannot transform the ") + what + " from frame '" + in.header.frame_id + "' to '" + frame +
            "': " + e.what();
      return false;
    }
  }

  void startGoal(const geometry_msgs::PoseStamped& goal, bool from_action) {
    Pose2D g;
    std::string why;
    if (!toGlobal(goal, g, why)) {
      // The goal before ends too (its sender meant to replace it): the robot stops.
      ROS_WARN("move_base: %s", why.c_str());
      finish(core_.abort(why), from_action);
      return;
    }
    action_goal_ = from_action;
    core_.setGoal(g, ros::Time::now().toSec());
    ROS_INFO("move_base: new goal (%.2f, %.2f, %.2f)", g.x, g.y, g.yaw);
  }

  void onGoal() {
    const auto goal = server_.acceptNewGoal();
    if (server_.isPreemptRequested()) {  // cancelled as it arrived
      finish(core_.cancel("canceled"), true);
      return;
    }
    startGoal(goal->target_pose, true);
  }

  void onSimpleGoal(const geometry_msgs::PoseStampedConstPtr& msg) {
    if (server_.isActive()) server_.setPreempted(move_base_msgs::MoveBaseResult(), "replaced by a simple goal");
    startGoal(*msg, false);
  }

  void onPreempt() {
    if (server_.isNewGoalAvailable()) return;  // onGoal follows and replaces the goal
    finish(core_.cancel("canceled"), true);
  }

  void finish(const MoveBaseCore::Output& out, bool from_action) {
    if (out.publish) publish(out.cmd);
    if (out.outcome == MoveBaseCore::Outcome::None) return;
    const bool to_action = from_action && server_.isActive();
    const move_base_msgs::MoveBaseResult r;
    if (out.outcome == MoveBaseCore::Outcome::Succeeded) {
      ROS_INFO("move_base: goal reached");
      if (to_action) server_.setSucceeded(r, out.text);
    } else if (out.outcome == MoveBaseCore::Outcome::Aborted) {
      ROS_WARN("move_base: aborted: %s", out.text.c_str());
      if (to_action) server_.setAborted(r, out.text);
    } else if (to_action) {
      ROS_INFO("move_base: canceled");
      server_.setPreempted(r, out.text);
    }
  }

  void onControl() {
    if (!core_.active()) return;
    const auto out = core_.cycle(ros::Time::now().toSec());
    if (!out.text.empty() && out.outcome == MoveBaseCore::Outcome::None)
      ROS_INFO_THROTTLE(2.0, "move_base: %s", out.text.c_str());
    finish(out, action_goal_);
    if (core_.active() && action_goal_ && server_.isActive()) {
      move_base_msgs::MoveBaseFeedback fb;
      const Pose2D p = backend_.robotPose();
      fb.base_position.header.stamp = ros::Time::now();
      fb.base_position.header.frame_id = backend_.global().globalFrame();
      fb.base_position.pose.position.x = p.x;
      fb.base_position.pose.position.y = p.y;
      fb.base_position.pose.orientation.z = std::sin(p.yaw / 2);
      fb.base_position.pose.orientation.w = std::cos(p.yaw / 2);
      server_.publishFeedback(fb);
    }
  }

  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
    Pose2D start, goal;
    std::string why;
    bool ok = req.start.header.frame_id.empty() ? backend_.global().robotPose(start, &why) : toGlobal(req.start, start, why, "start");
    ok = ok && toGlobal(req.goal, goal, why);
    Path2D plan;
    if (ok) {
      const auto s = backend_.planBetween(start, goal, req.tolerance, plan);
      if (s != NavfnPlanner::Status::Ok) why = NavfnPlanner::describe(s), ok = false;
    }
    if (!ok) {
      ROS_WARN("move_base/make_plan: %s", why.c_str());
      return true;  // an empty plan says "none", as move_base does
    }
    res.plan.header.frame_id = backend_.global().globalFrame();
    res.plan.header.stamp = ros::Time::now();
    for (const auto& p : plan) {
      geometry_msgs::PoseStamped ps;
      ps.header = res.plan.header;
      ps.pose.position.x = p.x;
      ps.pose.position.y = p.y;
      ps.pose.orientation.z = std::sin(p.yaw / 2);
      ps.pose.orientation.w = std::cos(p.yaw / 2);
      res.plan.poses.push_back(ps);
    }
    return true;
  }

  bool onClear(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    backend_.global().resetLayers();
    backend_.local().resetLayers();
    return true;
  }

  tf2_ros::Buffer& tf_;
  MoveBaseParams params_;
  RosBackend backend_;
  MoveBaseCore core_;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> server_;
  bool action_goal_ = false;
  size_t n_recoveries_ = 0;
  ros::Publisher cmd_pub_;
  ros::Subscriber simple_sub_;
  ros::ServiceServer plan_srv_, clear_srv_;
  ros::Timer control_timer_, global_timer_, local_timer_;
  std::vector<ros::Timer> publish_timers_;
};

}  // namespace nav
}  // namespace coverage_nav

int main(int argc, char** argv) {
  ros::init(argc, argv, "move_base");
  bool print_params = false;
  for (int i = 1; i < argc; ++i) print_params = print_params || std::string(argv[i]) == "--print-params";
  ros::NodeHandle nh, pnh("~");
  try {
    const coverage_nav::nav::MoveBaseConfig config = coverage_nav::nav::loadMoveBaseConfig();
    if (print_params) {  // the effective values, then exit (no node)
      std::fputs(coverage_nav::nav::describe(config).c_str(), stdout);
      return 0;
    }
    tf2_ros::Buffer tf(ros::Duration(10.0));
    tf2_ros::TransformListener listener(tf);
    coverage_nav::nav::MoveBaseNode node(config, nh, pnh, tf);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("move_base: refusing to start: %s", e.what());
    std::fprintf(stderr, "move_base: refusing to start: %s\n", e.what());
    return 1;
  }
  return 0;
}
