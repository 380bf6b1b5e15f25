// virtual_boundary node: /scan, /points_2d + /coverage_area -> /scan_bounded, /points_2d_bounded.
// A thin adapter around coverage_nav::VirtualBoundary. Rules:
//   - no area received yet: both inputs pass through unchanged;
//   - an area with < 3 vertices or crossing edges: refused with a warning, the last good
//     one stays in use;
//   - TF area frame <- scan frame missing, or older than transform_tolerance at the input's
//     stamp: nothing is published on the bounded topics (never an unbounded scan under a
//     bounded name), with a throttled warning.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "coverage_nav/cloud_io.h"
#include "coverage_nav/virtual_boundary.h"

namespace coverage_nav {
namespace {

constexpr double kWarnPeriod = 5.0;  // s, between repeated warnings of one kind

class VirtualBoundaryNode {
 public:
  VirtualBoundaryNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : listener_(tf_) {
    pnh.param("global_frame", global_frame_, global_frame_);
    pnh.param("transform_tolerance", transform_tolerance_, transform_tolerance_);
    pnh.param("virtual_point_spacing", spacing_, spacing_);
    pnh.param("wall_offset", wall_offset_, wall_offset_);
    if (!(spacing_ > 0.0) || !(transform_tolerance_ >= 0.0) || !(wall_offset_ >= 0.0 && wall_offset_ <= 0.5))
      throw std::invalid_argument(
          "virtual_boundary parameters: need virtual_point_spacing > 0, transform_tolerance >= 0, "
          "0 <= wall_offset <= 0.5");
    boundary_.setWallOffset(wall_offset_);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan_bounded", 5);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points_2d_bounded", 5);
    area_sub_ = nh.subscribe("coverage_area", 1, &VirtualBoundaryNode::onArea, this);
    scan_sub_ = nh.subscribe("scan", 5, &VirtualBoundaryNode::onScan, this);
    cloud_sub_ = nh.subscribe("points_2d", 5, &VirtualBoundaryNode::onCloud, this);
  }

 private:
  void onArea(const geometry_msgs::PolygonStampedConstPtr& msg) {
    Polygon2 poly;
    for (const auto& p : msg->polygon.points) poly.emplace_back(p.x, p.y);
    std::string why;
    if (!validatePolygon(poly, why)) {
      ROS_WARN("virtual_boundary: coverage area refused (%s); %s", why.c_str(),
               boundary_.hasPolygon() ? "keeping the previous one" : "no area in use");
      return;
    }
    boundary_.setPolygon(poly);
    area_frame_ = msg->header.frame_id.empty() ? global_frame_ : msg->header.frame_id;
    ROS_INFO("virtual_boundary: coverage area of %zu vertices in %s", poly.size(), area_frame_.c_str());
  }

  // Robot pose in the area's frame at `stamp`: exact when TF has it within
  // transform_tolerance of waiting, else the latest one if it is no older than that. Taken
  // at once, the latest pose could be 0.2 s older than the scan, which the costmap places
  // at its stamp: in a 1 rad/s turn that turns a wall 1 m away by 0.2 rad, its hits land
  // inside the area, and the mission reads them as obstacles (the likely source of the
  // phantom obstacles amcl missions on simple met: a pose and an arc "blocked" 1 m in).
  bool robotPose(const std_msgs::Header& h, Pose2& pose) {
    geometry_msgs::TransformStamped t;
    try {
      if (tf_.canTransform(area_frame_, h.frame_id, h.stamp, ros::Duration(transform_tolerance_))) {
        t = tf_.lookupTransform(area_frame_, h.frame_id, h.stamp);
      } else {
        t = tf_.lookupTransform(area_frame_, h.frame_id, ros::Time(0));
        const double lag = std::abs((h.stamp - t.header.stamp).toSec());
        if (lag > transform_tolerance_) {
          ROS_WARN_THROTTLE(kWarnPeriod, "virtual_boundary: TF %s <- %s is %.2f s off the input's stamp "
                            "(transform_tolerance %.2f s); bounded topics not published",
                            area_frame_.c_str(), h.frame_id.c_str(), lag, transform_tolerance_);
          return false;
        }
      }
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(kWarnPeriod, "virtual_boundary: no TF %s <- %s (%s); bounded topics not published",
                        area_frame_.c_str(), h.frame_id.c_str(), e.what());
      return false;
    }
    const auto& q = t.transform.rotation;
    pose.x = t.transform.translation.x;
    pose.y = t.transform.translation.y;
    pose.yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "virtual_boundary: TF %s <- %s is not finite; bounded topics not published",
                        area_frame_.c_str(), h.frame_id.c_str());
      return false;
    }
    return true;
  }

  static ScanParams scanParams(const sensor_msgs::LaserScan& s) {
    ScanParams p;
    p.angle_min = s.angle_min;
    p.angle_max = s.angle_max;
    p.angle_increment = s.angle_increment;
    p.range_min = s.range_min;
    p.range_max = s.range_max;
    return p;
  }

  void onScan(const sensor_msgs::LaserScanConstPtr& msg) {
    last_scan_ = scanParams(*msg);
    have_scan_ = true;
    if (!boundary_.hasPolygon()) {
      scan_pub_.publish(*msg);
      return;
    }
    Pose2 pose;
    if (!(msg->angle_increment > 0.0f) || !robotPose(msg->header, pose)) return;
    sensor_msgs::LaserScan out = *msg;
    boundary_.boundScan(last_scan_, pose, out.ranges);
    scan_pub_.publish(out);
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    if (!boundary_.hasPolygon()) {
      cloud_pub_.publish(*msg);
      return;
    }
    std::string why;
    if (!readCloud(*msg, cloud_, why)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "virtual_boundary: points_2d %s, dropped", why.c_str());
      return;
    }
    Pose2 pose;
    if (!robotPose(msg->header, pose)) return;
    // The occlusion test needs a scan of these very points: bin them with the scan's
    // geometry (defaults until a scan arrives), then bound it.
    const ScanParams sp = have_scan_ ? last_scan_ : ScanParams();
    binScan(cloud_, sp, ranges_);
    boundary_.boundScan(sp, pose, ranges_);
    boundary_.wallPoints(sp, pose, ranges_, spacing_, walls_);
    cloud_.width = static_cast<uint32_t>(cloud_.size());
    cloud_.height = 1;
    for (const auto& p : cloud_.points)
      if (std::isfinite(p.x)) walls_.push_back(p);
    sensor_msgs::PointCloud2 out;
    writeCloud(walls_, msg->header, out);
    cloud_pub_.publish(out);
  }

  std::string global_frame_ = "map";    // frame of an area that names none
  double transform_tolerance_ = 0.2;    // s
  double spacing_ = 0.05;               // m, between virtual points along an edge
  double wall_offset_ = 0.0;            // m, bounded scans' walls this far beyond the edge
  VirtualBoundary boundary_;
  std::string area_frame_;
  ScanParams last_scan_;
  bool have_scan_ = false;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Subscriber area_sub_, scan_sub_, cloud_sub_;
  ros::Publisher scan_pub_, cloud_pub_;
  pcl::PointCloud<pcl::PointXYZ> cloud_, walls_;
  std::vector<float> ranges_;
};

}  // namespace
}  // namespace coverage_nav

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--print-defaults")) {  // compared with the YAML by a test
      std::printf("global_frame: map\ntransform_tolerance: 0.2\nvirtual_point_spacing: 0.05\nwall_offset: 0.0\n");
      return 0;
    }
  }
  ros::init(argc, argv, "virtual_boundary");
  ros::NodeHandle nh, pnh("~");
  try {
    coverage_nav::VirtualBoundaryNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
