// cloud_filter node: /ouster/points -> /scan, /points_2d, /points_obstacles (in base_link).
// A thin adapter: it reads parameters, looks up TF and converts messages; the filtering is
// coverage_nav::CloudFilter. Bad input (missing fields, unknown frame, old clouds) is
// dropped with a throttled warning; a cloud without a valid return (empty, all NaN: a
// blind sensor) gives no output and an error each second. The node never stops on it.
//
// `cloud_filter --print-defaults` prints the compiled-in defaults as YAML (the test compares
// them with config/cloud_filter.yaml, so the two cannot drift apart). The body box's x/y, the
// range band and the scan period come from the robot description on /robot.
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "coverage_nav/cloud_filter.h"
#include "coverage_nav/cloud_io.h"
#include "coverage_nav/robot_params.h"
#include "coverage_nav/scan_binner.h"

namespace coverage_nav {
namespace {

constexpr double kWarnPeriod = 5.0;  // s, between repeated warnings of one kind
// A blind sensor is an error state the robot stops on (no output: the scan goes stale), not
// a bad message among good ones: it is logged every second while it lasts.
constexpr double kBlindPeriod = 1.0;  // s

struct NodeParams {
  std::string target_frame = "base_link";  // frame of every output
  double transform_tolerance = 0.1;        // s, how long to wait for TF at the cloud's stamp
  double max_cloud_age = 1.0;              // s, older clouds are dropped (0: never)
  double scan_time = 0.1;                  // s, LaserScan.scan_time (the lidar's period)
  bool debug = false;                      // publish each stage's cloud on ~debug/<stage>
};

// The robot's facts come from its description on /robot, not from this node's parameters:
// the body box is the footprint's bounds, the range band the lidar's, the scan period the
// lidar's (body_min_z / body_max_z stay here: they are the crop box's height, not the body's).
void applyRobot(const RobotParams& r, CloudFilterParams& f, ScanParams& sc, NodeParams& n) {
  const std::array<double, 4> b = r.bounds();
  f.body_min_x = b[0];
  f.body_max_x = b[1];
  f.body_min_y = b[2];
  f.body_max_y = b[3];
  f.min_range = sc.range_min = r.lidar_min_range;
  f.max_range = sc.range_max = r.lidar_max_range;
  n.scan_time = 1.0 / r.lidar_rate;
}

// Every own parameter, named once: loading, printing the defaults and checks use this table.
struct ParamRef {
  const char* name;
  double* d = nullptr;
  int* i = nullptr;
  bool* b = nullptr;
  std::string* s = nullptr;
};

std::vector<ParamRef> paramTable(CloudFilterParams& f, ScanParams& sc, NodeParams& n) {
  GroundParams& g = f.ground;
  return {{"target_frame", nullptr, nullptr, nullptr, &n.target_frame},
          {"transform_tolerance", &n.transform_tolerance}, {"max_cloud_age", &n.max_cloud_age},
          {"debug", nullptr, nullptr, &n.debug},
          {"outlier_removal", nullptr, nullptr, &f.outlier_removal},
          {"outlier_min_neighbors", nullptr, &f.outlier_min_neighbors},
          {"outlier_range_tolerance", &f.outlier_range_tolerance}, {"outlier_range_ratio", &f.outlier_range_ratio},
          {"outlier_radius", &f.outlier_radius}, {"outlier_max_range", &f.outlier_max_range},
          {"body_min_z", &f.body_min_z}, {"body_max_z", &f.body_max_z},
          {"footprint_padding", &f.footprint_padding},
          {"min_obstacle_height", &f.min_obstacle_height}, {"max_obstacle_height", &f.max_obstacle_height},
          {"ground_cell_size", &g.ground_cell_size}, {"ground_grid_range", &g.ground_grid_range},
          {"ground_fit_range", &g.ground_fit_range}, {"max_ground_slope", &g.max_ground_slope},
          {"ground_origin_tolerance", &g.ground_origin_tolerance}, {"ground_fit_threshold", &g.ground_fit_threshold},
          {"ground_ransac_iterations", nullptr, &g.ground_ransac_iterations},
          {"ground_local_tolerance", &g.ground_local_tolerance}, {"ground_max_step", &g.ground_max_step},
          {"ground_max_step_angle", &g.ground_max_step_angle},
          {"max_terrain_slope", &f.terrain.max_terrain_slope},
          {"terrain_step_tolerance", &f.terrain.terrain_step_tolerance},
          {"drop_min_depth", &f.terrain.drop_min_depth}, {"drop_max_range", &f.terrain.drop_max_range},
          {"drop_slope_window", &f.terrain.drop_slope_window},
          {"voxel_size", &f.voxel_size},
          {"angle_min", &sc.angle_min}, {"angle_max", &sc.angle_max}, {"angle_increment", &sc.angle_increment},
          {"use_inf", nullptr, nullptr, &sc.use_inf},
          {"inf_epsilon", &sc.inf_epsilon}};
}

void printDefaults() {
  CloudFilterParams f;
  ScanParams sc;
  NodeParams n;
  for (const auto& p : paramTable(f, sc, n)) {
    if (p.d) std::printf("%s: %.17g\n", p.name, *p.d);
    if (p.i) std::printf("%s: %d\n", p.name, *p.i);
    if (p.b) std::printf("%s: %s\n", p.name, *p.b ? "true" : "false");
    if (p.s) std::printf("%s: %s\n", p.name, p.s->c_str());
  }
}

// Empty when the parameters can be used; otherwise what is wrong.
std::string checkParams(const CloudFilterParams& f, const ScanParams& sc) {
  if (!(f.min_range >= 0.0 && f.max_range > f.min_range)) return "need 0 <= min_range < max_range";
  if (!(f.max_obstacle_height > f.min_obstacle_height)) return "need min_obstacle_height < max_obstacle_height";
  if (!(f.voxel_size >= 0.0)) return "need voxel_size >= 0";
  if (!(f.ground.ground_cell_size > 0.0 && f.ground.ground_grid_range > 0.0)) return "need ground_cell_size, ground_grid_range > 0";
  if (f.ground.ground_grid_range / f.ground.ground_cell_size > 2000.0) return "ground grid too large (ground_grid_range / ground_cell_size > 2000)";
  if (f.outlier_removal && !(f.outlier_radius > 0.0)) return "need outlier_radius > 0";
  const TerrainParams& t = f.terrain;
  if (!(t.max_terrain_slope > 0.0 && t.max_terrain_slope < 60.0)) return "need 0 < max_terrain_slope < 60 (deg)";
  if (!(t.terrain_step_tolerance >= 0.0 && t.terrain_step_tolerance < f.min_obstacle_height))
    return "need 0 <= terrain_step_tolerance < min_obstacle_height";
  if (!(t.drop_min_depth > 0.0)) return "need drop_min_depth > 0";
  if (!(t.drop_max_range >= 0.0 && t.drop_max_range <= f.max_range)) return "need 0 <= drop_max_range <= max_range";
  if (!(t.drop_slope_window > 0.0)) return "need drop_slope_window > 0";
  if (sc.size() <= 0) return "need angle_increment > 0 and angle_min < angle_max";
  if (!(sc.range_max > sc.range_min)) return "need range_min < range_max";
  return "";
}

class CloudFilterNode {
 public:
  CloudFilterNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : listener_(tf_) {
    for (const auto& p : paramTable(fp_, sp_, np_)) {
      if (p.d) pnh.param(p.name, *p.d, *p.d);
      if (p.i) pnh.param(p.name, *p.i, *p.i);
      if (p.b) pnh.param(p.name, *p.b, *p.b);
      if (p.s) pnh.param(p.name, *p.s, *p.s);
    }
    applyRobot(readRobotParams(), fp_, sp_, np_);
    // The climbing limit is the robot's fact where its description gives one.
    ros::param::get("/robot/max_climb_deg", fp_.terrain.max_terrain_slope);
    const std::string bad = checkParams(fp_, sp_);
    if (!bad.empty()) throw std::invalid_argument("cloud_filter parameters: " + bad);
    filter_ = std::make_unique<CloudFilter>(fp_);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 5);
    cells_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan_cells", 5);
    flat_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points_2d", 5);
    obstacles_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points_obstacles", 5);
    if (np_.debug) {
      for (const char* stage : {"valid", "cropped", "ground", "obstacles"})
        debug_pubs_.push_back(pnh.advertise<sensor_msgs::PointCloud2>(std::string("debug/") + stage, 2));
    }
    sub_ = nh.subscribe("ouster/points", 2, &CloudFilterNode::onCloud, this);
  }

 private:
  bool sensorPose(const std_msgs::Header& h, Eigen::Isometry3f& pose) {
    if (h.frame_id.empty()) {
      ROS_WARN_THROTTLE(kWarnPeriod, "cloud_filter: cloud has no frame_id, dropped");
      return false;
    }
    std::string err;
    if (!tf_.canTransform(np_.target_frame, h.frame_id, h.stamp, ros::Duration(np_.transform_tolerance), &err)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "cloud_filter: no TF %s <- %s at the cloud's stamp (%s), dropped",
                        np_.target_frame.c_str(), h.frame_id.c_str(), err.c_str());
      return false;
    }
    const auto t = tf_.lookupTransform(np_.target_frame, h.frame_id, h.stamp).transform;
    pose = Eigen::Translation3f(t.translation.x, t.translation.y, t.translation.z) *
           Eigen::Quaternionf(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized();
    return true;
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    const double age = (ros::Time::now() - msg->header.stamp).toSec();
    if (np_.max_cloud_age > 0.0 && !msg->header.stamp.isZero() && age > np_.max_cloud_age) {
      ROS_WARN_THROTTLE(kWarnPeriod, "cloud_filter: cloud is %.2f s old (max_cloud_age %.2f s), dropped", age,
                        np_.max_cloud_age);
      return;
    }
    std::string why;
    if (!readCloud(*msg, cloud_, why)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "cloud_filter: %s, dropped", why.c_str());
      return;
    }
    Eigen::Isometry3f pose;
    if (!sensorPose(msg->header, pose)) return;
    FilterStages* stages = np_.debug ? &stages_ : nullptr;
    filter_->filter(cloud_, pose, obstacles_, flat_, stages);
    const std::string blind = filter_->blindness(cloud_);
    if (!blind.empty()) {
      // Published, such a cloud is a scan of +inf that clears every costmap ray; silent,
      // the costmap and the safety limiter see the scan go stale and stop the robot.
      ROS_ERROR_THROTTLE(kBlindPeriod, "cloud_filter: blind sensor on %s: %s; nothing published",
                         sub_.getTopic().c_str(), blind.c_str());
      return;
    }
    publish(msg->header, stages);
  }

  void publish(const std_msgs::Header& in, const FilterStages* stages) {
    std_msgs::Header h = in;
    h.frame_id = np_.target_frame;
    sensor_msgs::LaserScan scan;
    scan.header = h;
    scan.angle_min = sp_.angle_min;
    scan.angle_max = sp_.angle_max;
    scan.angle_increment = sp_.angle_increment;
    scan.scan_time = np_.scan_time;
    scan.range_min = sp_.range_min;
    scan.range_max = sp_.range_max;
    binScan(filter_->band(), sp_, scan.ranges);  // not flat_: see CloudFilter::band()
    markTooClose(filter_->nearBand(), sp_, scan.ranges);
    scan_pub_.publish(scan);
    // The localizer's scan: /points_2d binned (one return per 5 cm cell), sparser near the
    // robot. With the whole /scan the localizer lost the robot beside the unmapped box of
    // `obstacle` (spread 0.65 m, twice; the mission aborts): the box's near returns, every
    // bin of them, outvote the map. A beam-skipping model (amcl's do_beamskip) is the fix.
    binScan(flat_, sp_, scan.ranges);
    markTooClose(filter_->nearBand(), sp_, scan.ranges);
    cells_pub_.publish(scan);
    sensor_msgs::PointCloud2 out;
    writeCloud(flat_, h, out);
    flat_pub_.publish(out);
    writeCloud(obstacles_, h, out);
    obstacles_pub_.publish(out);
    if (stages) {
      writeCloud(stages->valid, in, out);  // the valid stage stays in the sensor frame
      debug_pubs_[0].publish(out);
      writeCloud(stages->cropped, h, out);
      debug_pubs_[1].publish(out);
      writeCloud(stages->ground, h, out);
      debug_pubs_[2].publish(out);
      writeCloud(stages->obstacles, h, out);
      debug_pubs_[3].publish(out);
    }
  }

  CloudFilterParams fp_;
  ScanParams sp_;
  NodeParams np_;
  std::unique_ptr<CloudFilter> filter_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Subscriber sub_;
  ros::Publisher scan_pub_, cells_pub_, flat_pub_, obstacles_pub_;
  std::vector<ros::Publisher> debug_pubs_;
  Cloud cloud_, obstacles_, flat_;
  FilterStages stages_;
};

}  // namespace
}  // namespace coverage_nav

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--print-defaults")) {
      coverage_nav::printDefaults();
      return 0;
    }
  }
  ros::init(argc, argv, "cloud_filter");
  ros::NodeHandle nh, pnh("~");
  try {
    coverage_nav::CloudFilterNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
