// NavBackend over ROS: global costmap + NavFn for plans, local costmap + DWA for commands,
// odometry for the measured velocity.
#pragma once

#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include <memory>

#include "costmap_ros.hpp"
#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/move_base_core.hpp"
#include "coverage_nav/navigation/nav_config.hpp"
#include "coverage_nav/navigation/navfn.hpp"

namespace coverage_nav {
namespace nav {

class RosBackend : public NavBackend {
 public:
  RosBackend(const MoveBaseConfig& config, ros::NodeHandle& private_nh, tf2_ros::Buffer& tf);

  bool current(std::string& why) override;
  PlanResult makePlan(const Pose2D& goal, Path2D& plan, std::string& why) override;
  void setPlan(const Path2D& plan) override;
  ControlResult computeVelocity(Twist2D& cmd) override;
  Pose2D robotPose() override;
  RecoveryContext recoveryContext() override;

  /** Plan between two poses of the global frame (make_plan service). */
  NavfnPlanner::Status planBetween(const Pose2D& start, const Pose2D& goal, double tolerance, Path2D& plan);
  void publishPath(const Path2D& plan);
  CostmapROS& global() { return *global_; }
  CostmapROS& local() { return *local_; }
  double dt() const { return dt_; }

 private:
  bool planInLocalFrame(Path2D& out) const;
  void onOdom(const nav_msgs::OdometryConstPtr& msg);

  tf2_ros::Buffer& tf_;
  std::unique_ptr<CostmapROS> global_, local_;
  NavfnPlanner planner_;
  DwaPlanner dwa_;
  Path2D global_plan_;
  Twist2D odom_vel_;
  double dt_;
  ros::Subscriber odom_sub_;
  ros::Publisher plan_pub_;
};

}  // namespace nav
}  // namespace coverage_nav
