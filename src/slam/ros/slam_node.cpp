// slam: the ROS adapter of the graph-SLAM core (coverage_nav::slam::Slam). The scan callback
// looks up TF, converts and calls the core; a second thread broadcasts map->odom at
// transform_publish_period (so a long update never lets TF go stale), and a third rebuilds
// the occupancy grid every map_update_interval, off the scan callback's critical path.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float32.h>
#include <std_msgs/UInt32.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <numeric>
#include <thread>

#include "coverage_nav/slam/ros/conversions.hpp"
#include "coverage_nav/slam/ros/node_params.hpp"

namespace coverage_nav {
namespace slam {

class SlamNode {
 public:
  SlamNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params)
      : params_(params), slam_(params.core), tf_listener_(tf_buffer_) {
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    meta_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("slam_pose", 5);
    path_pub_ = pnh.advertise<nav_msgs::Path>("trajectory", 1, true);
    update_pub_ = pnh.advertise<std_msgs::Float32>("update_ms", 10);
    loops_pub_ = pnh.advertise<std_msgs::UInt32>("loop_closures", 1, true);
    publishLoopCount(0);
    map_srv_ = nh.advertiseService("dynamic_map", &SlamNode::onGetMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &SlamNode::onScan, this);
    map_thread_ = std::thread(&SlamNode::mapLoop, this);
    if (params_.transform_publish_period > 0.0) tf_thread_ = std::thread(&SlamNode::transformLoop, this);
    ROS_INFO("slam: waiting for scans on %s (TF %s -> %s)", scan_sub_.getTopic().c_str(),
             params_.odom_frame.c_str(), params_.base_frame.c_str());
  }

  ~SlamNode() {
    {
      std::lock_guard<std::mutex> lock(map_mutex_);
      stop_ = true;
    }
    map_cv_.notify_all();
    if (map_thread_.joinable()) map_thread_.join();
    if (tf_thread_.joinable()) tf_thread_.join();
  }

 private:
  // target <- source at `stamp`; false (after a throttled warning naming the frames) if none.
  bool lookup(const std::string& target, const std::string& source, const ros::Time& stamp,
              Pose2D& out) {
    try {
      const auto t = tf_buffer_.lookupTransform(target, source, stamp,
                                                ros::Duration(params_.transform_timeout));
      if (fromMessage(t.transform, out)) return true;
      ROS_WARN_THROTTLE(5.0, "slam: scan dropped, transform %s -> %s is not finite",
                        target.c_str(), source.c_str());
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "slam: scan dropped, no transform %s -> %s at the scan's stamp: %s",
                        target.c_str(), source.c_str(), e.what());
    }
    return false;
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    Pose2D sensor, odom;
    // The sensor's mount is static: the latest transform will do, whatever the stamp.
    if (!lookup(params_.base_frame, msg->header.frame_id, ros::Time(0), sensor) ||
        !lookup(params_.odom_frame, params_.base_frame, msg->header.stamp, odom))
      return;
    const auto t0 = std::chrono::steady_clock::now();
    RangeScan scan;
    const std::string bad = fromMessage(*msg, sensor, scan);
    if (!bad.empty()) {
      ROS_WARN_THROTTLE(5.0, "slam: scan dropped: %s", bad.c_str());
      return;
    }
    std::unique_lock<std::mutex> lock(slam_mutex_);
    const AddScanResult r = slam_.addScan(odom, scan, msg->header.stamp.toSec());
    if (r.outcome == ScanOutcome::kRefused) {
      lock.unlock();
      ROS_WARN_THROTTLE(5.0, "slam: scan dropped: %s", r.reason.c_str());
      return;
    }
    if (r.outcome == ScanOutcome::kProcessed) stamps_.push_back(msg->header.stamp);
    last_stamp_ = msg->header.stamp;
    const Pose2D pose = slam_.pose(), map_odom = slam_.mapToOdom();
    const Matrix3 cov = slam_.poseCovariance();
    const uint32_t loops = static_cast<uint32_t>(slam_.loopClosureCount());
    const uint64_t revision = slam_.revision();
    std::vector<TrajectoryPoint> trajectory;
    if (r.loop_closed) trajectory = trajectoryLocked();
    lock.unlock();
    {
      std::lock_guard<std::mutex> tf_lock(tf_mutex_);
      map_to_odom_ = map_odom;
      have_transform_ = true;
    }
    if (r.outcome != ScanOutcome::kProcessed) return;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    publishPose(pose, cov, msg->header.stamp);
    std_msgs::Float32 update;
    update.data = static_cast<float>(ms);
    update_pub_.publish(update);
    if (!r.matched) ROS_WARN_THROTTLE(10.0, "slam: scan match response %.2f below minimumScore: "
                                      "odometry used", r.response);
    if (r.loop_closed) {
      ROS_INFO("slam: loop closed (%u so far)", loops);
      publishLoopCount(loops);
      path_pub_.publish(toMessage(trajectory, params_.map_frame, msg->header.stamp));
    }
    requestMap(msg->header.stamp, revision);
  }

  // gmapping's rule, on scan time: a map when map_update_interval has passed and it changed.
  void requestMap(const ros::Time& stamp, uint64_t revision) {
    std::lock_guard<std::mutex> lock(map_mutex_);
    if (revision == requested_revision_) return;
    const bool first = requested_revision_ == 0;
    if (!first && stamp >= last_request_ &&
        (stamp - last_request_).toSec() < params_.map_update_interval)
      return;
    requested_revision_ = revision;
    last_request_ = stamp;
    map_due_ = true;
    map_cv_.notify_one();
  }

  std::vector<TrajectoryPoint> trajectoryLocked() const {
    std::vector<TrajectoryPoint> t = slam_.trajectory();
    for (size_t k = 0; k < t.size() && k < stamps_.size(); ++k) t[k].stamp = stamps_[k].toSec();
    return t;
  }

  void mapLoop() {
    for (;;) {
      ros::Time stamp;
      {
        std::unique_lock<std::mutex> lock(map_mutex_);
        map_cv_.wait(lock, [this] { return map_due_ || stop_; });
        if (stop_) return;
        map_due_ = false;
        stamp = last_request_;
      }
      buildAndPublishMap(stamp);
    }
  }

  // Serialised (the map thread and the service may both ask); a map of an unchanged
  // revision is not built twice.
  void buildAndPublishMap(const ros::Time& stamp) {
    std::lock_guard<std::mutex> build(build_mutex_);
    MapSnapshot snapshot;
    std::vector<TrajectoryPoint> trajectory;
    uint64_t revision = 0;
    {
      std::lock_guard<std::mutex> lock(slam_mutex_);
      revision = slam_.revision();
      if (revision == built_revision_ || !slam_.initialized()) return;
      snapshot = slam_.mapSnapshot();
      trajectory = trajectoryLocked();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const OccupancyGridData grid = buildOccupancyGrid(snapshot.keyframes, snapshot.params);
    if (grid.geometry.width == 0) {
      ROS_ERROR_THROTTLE(30.0, "slam: map not built: its extent is absurd (corrupt poses?)");
      return;
    }
    nav_msgs::GetMap::Response response;
    response.map = toMessage(grid, params_.map_frame, stamp);
    map_pub_.publish(response.map);
    meta_pub_.publish(response.map.info);
    path_pub_.publish(toMessage(trajectory, params_.map_frame, stamp));
    {
      std::lock_guard<std::mutex> lock(map_msg_mutex_);
      last_map_ = response;
      have_map_ = true;
    }
    built_revision_ = revision;
    ROS_DEBUG("slam: map %ux%u from %zu keyframes in %.0f ms", response.map.info.width,
              response.map.info.height, snapshot.keyframes.size(),
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }

  // The map of every scan so far (built now if the last one is stale), as a mapping tool
  // needs once the bag has ended and no more scans will trigger a periodic update.
  bool onGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response) {
    ros::Time stamp;
    {
      std::lock_guard<std::mutex> lock(slam_mutex_);
      stamp = last_stamp_;
    }
    buildAndPublishMap(stamp);
    std::lock_guard<std::mutex> lock(map_msg_mutex_);
    if (!have_map_) return false;  // no keyframe yet
    response = last_map_;
    return true;
  }

  void publishPose(const Pose2D& pose, const Matrix3& cov, const ros::Time& stamp) {
    geometry_msgs::PoseWithCovarianceStamped m;
    m.header.stamp = stamp;
    m.header.frame_id = params_.map_frame;
    m.pose.pose = toPoseMessage(pose);
    m.pose.covariance = toCovarianceMessage(cov);
    pose_pub_.publish(m);
  }

  void publishLoopCount(uint32_t n) {
    std_msgs::UInt32 m;
    m.data = n;
    loops_pub_.publish(m);
  }

  // map->odom stamped transform_publish_period ahead, as gmapping, so that users looking up
  // "now" find it until the next broadcast.
  void transformLoop() {
    ros::Rate rate(1.0 / params_.transform_publish_period);
    while (ros::ok()) {
      Pose2D map_odom;
      bool have = false;
      {
        std::lock_guard<std::mutex> lock(tf_mutex_);
        map_odom = map_to_odom_;
        have = have_transform_;
      }
      if (have) {
        geometry_msgs::TransformStamped t;
        t.header.stamp = ros::Time::now() + ros::Duration(params_.transform_publish_period);
        t.header.frame_id = params_.map_frame;
        t.child_frame_id = params_.odom_frame;
        t.transform = toTransformMessage(map_odom);
        tf_broadcaster_.sendTransform(t);
      }
      {
        std::lock_guard<std::mutex> lock(map_mutex_);
        if (stop_) return;
      }
      rate.sleep();
    }
  }

  NodeParams params_;
  Slam slam_;
  std::vector<ros::Time> stamps_;  // each keyframe's exact scan stamp
  ros::Time last_stamp_;           // of the last usable scan
  mutable std::mutex slam_mutex_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher map_pub_, meta_pub_, pose_pub_, path_pub_, update_pub_, loops_pub_;
  ros::Subscriber scan_sub_;
  ros::ServiceServer map_srv_;

  std::mutex tf_mutex_;
  Pose2D map_to_odom_;
  bool have_transform_ = false;

  std::mutex map_mutex_;
  std::condition_variable map_cv_;
  bool map_due_ = false, stop_ = false;
  uint64_t requested_revision_ = 0;
  ros::Time last_request_;
  std::mutex build_mutex_;
  uint64_t built_revision_ = 0;  // under build_mutex_
  std::mutex map_msg_mutex_;
  nav_msgs::GetMap::Response last_map_;
  bool have_map_ = false;

  std::thread map_thread_, tf_thread_;
};

}  // namespace slam
}  // namespace coverage_nav

int main(int argc, char** argv) {
  ros::init(argc, argv, "slam");
  ros::NodeHandle nh, pnh("~");
  const coverage_nav::slam::LoadedParams loaded = coverage_nav::slam::loadNodeParams(pnh);
  if (!loaded.errors.empty()) {
    for (const std::string& e : loaded.errors) ROS_FATAL("slam: bad parameter: %s", e.c_str());
    ROS_FATAL("slam: refusing to start (%zu bad parameter(s) under %s)", loaded.errors.size(),
              pnh.getNamespace().c_str());
    return 1;
  }
  if (!loaded.ignored.empty()) {
    std::string names;
    for (const std::string& n : loaded.ignored) names += (names.empty() ? "" : ", ") + n;
    ROS_WARN("slam: ignored: %s (not parameters of this node)", names.c_str());
  }
  coverage_nav::slam::SlamNode node(nh, pnh, loaded.params);
  ros::spin();
  return 0;
}
