// localizer: the ROS adapter of the AMCL-like Localizer core. It converts messages,
// looks up TF, and publishes /amcl_pose, /particlecloud and map→odom; the filter itself
// lives in coverage_nav::localizer::Localizer.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <cstdio>
#include <memory>
#include <string>

#include "coverage_nav/localizer/ros/conversions.hpp"
#include "coverage_nav/localizer/ros/node_params.hpp"

namespace coverage_nav {
namespace localizer {

class LocalizerNode {
 public:
  LocalizerNode(ros::NodeHandle& nh, const NodeParams& params)
      : params_(params), core_(params_.filter), tf_listener_(tf_buffer_) {
    core_.setPose(params_.initial_pose, params_.initial_cov);
    pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 2, true);
    cloud_pub_ = nh.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);
    map_sub_ = nh.subscribe("map", 1, &LocalizerNode::onMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &LocalizerNode::onScan, this);
    initial_sub_ = nh.subscribe("initialpose", 2, &LocalizerNode::onInitialPose, this);
    global_srv_ = nh.advertiseService("global_localization", &LocalizerNode::onGlobal, this);
    ROS_INFO("localizer: waiting for a map on %s", map_sub_.getTopic().c_str());
  }

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    GridGeometry geometry;
    std::vector<int8_t> cells;
    std::string error;
    if (!fromMessage(*msg, geometry, cells, error)) {
      ROS_ERROR("localizer: map refused: %s", error.c_str());
      return;
    }
    if (msg->header.frame_id != params_.global_frame_id && !msg->header.frame_id.empty())
      ROS_WARN("localizer: map frame '%s' differs from global_frame_id '%s'",
               msg->header.frame_id.c_str(), params_.global_frame_id.c_str());
    core_.setMap(geometry, cells);
    ROS_INFO("localizer: map %d x %d at %.3f m, %zu free cells", geometry.width,
             geometry.height, geometry.resolution, core_.map()->freeCells().size());
    if (global_pending_) global_pending_ = !core_.globalLocalization();
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    if (msg->header.frame_id != params_.global_frame_id) {
      ROS_WARN("localizer: initial pose refused: frame '%s', expected '%s'",
               msg->header.frame_id.c_str(), params_.global_frame_id.c_str());
      return;
    }
    const InitialPoseCheck c = checkInitialPose(fromMessage(msg->pose), core_.map());
    if (!c.ok()) {
      ROS_ERROR("localizer: initial pose refused, the estimate stays: %s", c.error.c_str());
      return;
    }
    if (!c.clamped.empty()) ROS_WARN("localizer: initial pose: %s", c.clamped.c_str());
    ROS_INFO("localizer: initial pose (%.3f, %.3f, %.3f)", c.pose.x, c.pose.y, c.pose.yaw);
    core_.setPose(c.pose, c.covariance);
    global_pending_ = false;
  }

  bool onGlobal(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    global_pending_ = !core_.globalLocalization();
    ROS_INFO("localizer: global localization %s", global_pending_ ? "deferred until a map arrives"
                                                                  : "spread the particles");
    return true;
  }

  // The transform target←source at `stamp`, or false (with a throttled warning).
  bool lookup(const std::string& target, const std::string& source, const ros::Time& stamp,
              Pose2D& out) {
    try {
      out = fromMessage(tf_buffer_.lookupTransform(target, source, stamp, ros::Duration(0.1)).transform);
      return true;
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "localizer: scan skipped, no transform %s -> %s: %s", target.c_str(),
                        source.c_str(), e.what());
      return false;
    }
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    if (!core_.hasMap()) {
      ROS_WARN_THROTTLE(10.0, "localizer: waiting for a map on %s; scans are ignored",
                        map_sub_.getTopic().c_str());
      return;
    }
    Pose2D sensor, odom;
    if (!lookup(params_.base_frame_id, msg->header.frame_id, msg->header.stamp, sensor) ||
        !lookup(params_.odom_frame_id, params_.base_frame_id, msg->header.stamp, odom))
      return;
    if (core_.processScan(odom, fromMessage(*msg, sensor))) publishBelief(msg->header.stamp);
    publishTransform(msg->header.stamp);
  }

  void publishBelief(const ros::Time& stamp) {
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header.stamp = stamp;
    pose.header.frame_id = params_.global_frame_id;
    pose.pose = toMessage(core_.estimate());
    if (!isFinite(pose.pose)) return;  // the core guards this too; never send NaN
    pose_pub_.publish(pose);
    geometry_msgs::PoseArray cloud;
    cloud.header = pose.header;
    for (const Particle& p : core_.filter().particles()) cloud.poses.push_back(toPoseMessage(p.pose));
    cloud_pub_.publish(cloud);
  }

  // map→odom, future-dated by transform_tolerance so that users can look up "now".
  void publishTransform(const ros::Time& stamp) {
    if (!params_.tf_broadcast || !core_.hasEstimate()) return;
    const Pose2D map_odom = core_.mapToOdom();
    if (!map_odom.isFinite()) return;
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp + ros::Duration(params_.transform_tolerance);
    t.header.frame_id = params_.global_frame_id;
    t.child_frame_id = params_.odom_frame_id;
    t.transform = toTransformMessage(map_odom);
    tf_broadcaster_.sendTransform(t);
  }

  NodeParams params_;
  Localizer core_;
  bool global_pending_ = false;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher pose_pub_, cloud_pub_;
  ros::Subscriber map_sub_, scan_sub_, initial_sub_;
  ros::ServiceServer global_srv_;
};

}  // namespace localizer
}  // namespace coverage_nav

int main(int argc, char** argv) {
  ros::init(argc, argv, "localizer");  // launch/localization.launch names it amcl
  ros::NodeHandle nh, pnh("~");
  bool print_params = false;
  for (int i = 1; i < argc; ++i) print_params = print_params || std::string(argv[i]) == "--print-params";
  try {
    const coverage_nav::localizer::NodeParams params = coverage_nav::localizer::loadNodeParams(pnh);
    if (print_params) {  // the effective values, then exit (no node)
      std::fputs(coverage_nav::localizer::describe(params).c_str(), stdout);
      return 0;
    }
    coverage_nav::localizer::LocalizerNode node(nh, params);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: refusing to start: %s", ros::this_node::getName().c_str(), e.what());
    std::fprintf(stderr, "%s: refusing to start: %s\n", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}
