#include "ros_backend.hpp"

#include <tf2/utils.h>

#include "coverage_nav/navigation/footprint.hpp"

namespace coverage_nav {
namespace nav {

RosBackend::RosBackend(const MoveBaseConfig& config, ros::NodeHandle& pnh, tf2_ros::Buffer& tf)
    : tf_(tf), dt_(1.0 / config.move_base.controller_frequency) {
  global_ = std::make_unique<CostmapROS>(config.global, pnh, tf);
  local_ = std::make_unique<CostmapROS>(config.local, pnh, tf);
  planner_.setParams(config.navfn);
  dwa_.setParams(config.dwa);
  dwa_.setFootprint(local_->footprint(), local_->footprintCheckCost());
  odom_sub_ = ros::NodeHandle().subscribe(config.odom_topic, 5, &RosBackend::onOdom, this);
  plan_pub_ = ros::NodeHandle(pnh, "NavfnROS").advertise<nav_msgs::Path>("plan", 1, true);
}

void RosBackend::onOdom(const nav_msgs::OdometryConstPtr& msg) {
  odom_vel_ = {msg->twist.twist.linear.x, msg->twist.twist.angular.z};
}

bool RosBackend::current(std::string& why) {
  return global_->current(why) && local_->current(why);
}

Pose2D RosBackend::robotPose() {
  Pose2D p;
  global_->robotPose(p);
  return p;
}

NavfnPlanner::Status RosBackend::planBetween(const Pose2D& start, const Pose2D& goal, double tolerance,
                                             Path2D& plan) {
  NavfnParams p = planner_.params();
  const double saved = p.default_tolerance;
  p.default_tolerance = std::max(saved, tolerance);
  planner_.setParams(p);
  const auto status = planner_.makePlan(global_->costmap(), start, goal, plan);
  p.default_tolerance = saved;
  planner_.setParams(p);
  return status;
}

NavBackend::PlanResult RosBackend::makePlan(const Pose2D& goal, Path2D& plan, std::string& why) {
  Pose2D start;
  if (!global_->robotPose(start, &why)) return PlanResult::Retry;
  const auto status = planner_.makePlan(global_->costmap(), start, goal, plan);
  why = NavfnPlanner::describe(status);
  switch (status) {
    case NavfnPlanner::Status::Ok:
      publishPath(plan);
      return PlanResult::Ok;
    case NavfnPlanner::Status::GoalOffMap:
      return PlanResult::Invalid;
    case NavfnPlanner::Status::GoalInObstacle:
      // In a mapped obstacle: never reachable. Blocked by what the sensors see (a person,
      // noise): it may clear, so retry within planner_patience and the recoveries.
      if (global_->mapBlocked(goal.x, goal.y, inscribedRadius(global_->footprint()))) {
        why = "the goal lies in a mapped obstacle or too close to one";
        return PlanResult::Invalid;
      }
      if (global_->keepOutBlocked(goal.x, goal.y, inscribedRadius(global_->footprint()))) {
        why = "the goal lies outside the coverage area (keep-out layer) or too close to its edge";
        return PlanResult::Invalid;
      }
      why = "the goal is blocked by an obstacle the sensors see";
      return PlanResult::Retry;
    default:
      return PlanResult::Retry;
  }
}

void RosBackend::publishPath(const Path2D& plan) {
  nav_msgs::Path msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = global_->globalFrame();
  for (const auto& p : plan) {
    geometry_msgs::PoseStamped ps;
    ps.header = msg.header;
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.orientation.z = std::sin(p.yaw / 2);
    ps.pose.orientation.w = std::cos(p.yaw / 2);
    msg.poses.push_back(ps);
  }
  plan_pub_.publish(msg);
}

void RosBackend::setPlan(const Path2D& plan) {
  global_plan_ = plan;
  Path2D local;
  if (planInLocalFrame(local)) dwa_.setPlan(local);
}

bool RosBackend::planInLocalFrame(Path2D& out) const {
  try {
    const auto tr = tf_.lookupTransform(local_->globalFrame(), global_->globalFrame(), ros::Time(0));
    const Pose2D t{tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
    out.clear();
    for (const auto& p : global_plan_) out.push_back(compose(t, p));
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(2.0, "move_base: cannot move the plan into %s: %s", local_->globalFrame().c_str(), e.what());
    return false;
  }
}

NavBackend::ControlResult RosBackend::computeVelocity(Twist2D& cmd) {
  Pose2D pose;
  Path2D local;
  if (!local_->robotPose(pose) || !planInLocalFrame(local)) return ControlResult::Failed;
  // The map->odom correction moves the plan in the odom frame: refresh it, keep the latch.
  dwa_.updatePlan(local);
  switch (dwa_.computeVelocity(local_->costmap(), pose, odom_vel_, cmd)) {
    case DwaPlanner::Status::Ok: return ControlResult::Ok;
    case DwaPlanner::Status::GoalReached: return ControlResult::GoalReached;
    default:
      ROS_WARN_THROTTLE(1.0, "move_base: DWA: %s", dwa_.failure().c_str());
      return ControlResult::Failed;
  }
}

RecoveryContext RosBackend::recoveryContext() {
  RecoveryContext c;
  local_->robotPose(c.pose);
  c.vel = odom_vel_;
  c.dt = dt_;
  c.blocked = [this](const Pose2D& p) {
    return local_->costmap().polygonOutlineCost(placeFootprint(local_->footprint(), p)) >= kLethal;
  };
  c.clear_costmaps = [this](double window) {
    global_->clearOutside(window);
    local_->clearOutside(window);
  };
  return c;
}

}  // namespace nav
}  // namespace coverage_nav
