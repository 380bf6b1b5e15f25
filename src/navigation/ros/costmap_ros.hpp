// ROS side of one costmap (costmap_2d's Costmap2DROS, lean): layers from `plugins`, /map
// into the static layer, LaserScans into the obstacle layer, robot pose from TF, the
// grid published as OccupancyGrid.
#pragma once

#include <geometry_msgs/PolygonStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>

#include <deque>
#include <ostream>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/navigation/keepout.hpp"
#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

class CostmapROS {
 public:
  /** Reads ~<name>/...; throws ConfigError on a bad configuration. */
  CostmapROS(const std::string& name, ros::NodeHandle& private_nh, tf2_ros::Buffer& tf);

  /** Takes in pending scans and repaints (call at update_frequency). */
  void update();
  void publish();
  /** False with a reason when a sensor is late or the robot pose is unknown or old. */
  bool current(std::string& why) const;
  /** Robot pose in this costmap's global frame, from TF now. */
  bool robotPose(Pose2D& pose, std::string* why = nullptr) const;
  /** Forgets obstacles outside a square of side `window` around the robot. */
  void clearOutside(double window);
  void resetLayers() { layered_.resetLayers(); }
  /** True when the map itself has a lethal cell within `radius` of (x, y) (global frame). */
  bool mapBlocked(double x, double y, double radius) const;
  /** True when a disc of `radius` at (x, y) (global frame) leaves the keep-out area. */
  bool keepOutBlocked(double x, double y, double radius) const {
    return keepout_ && keepout_->blocks(x, y, radius);
  }

  const Costmap2D& costmap() const { return layered_.costmap(); }
  bool ready() const { return layered_.costmap().sizeX() > 0; }
  const std::string& globalFrame() const { return global_frame_; }
  const Polygon& footprint() const { return footprint_; }
  /** Centre cost from which footprint checks are needed (inflation at the circumscribed radius). */
  uint8_t footprintCheckCost() const;
  double updatePeriod() const { return update_period_; }
  double lastUpdateMs() const { return last_update_ms_; }
  /** Effective parameter values, one `name: value` line each (move_base --print-params). */
  void describe(std::ostream& os) const;

 private:
  struct Source {
    std::string name, topic;
    double obstacle_range = 2.5, raytrace_range = 3.0, expected_update_rate = 0.0;
    bool inf_is_valid = false, marking = true, clearing = true;
    ros::Time last_msg;
    ros::Subscriber sub;
    std::deque<sensor_msgs::LaserScanConstPtr> pending;
  };
  void addLayers(ros::NodeHandle& nh);
  void addObstacleLayer(ros::NodeHandle& layer_nh);
  void onMap(const nav_msgs::OccupancyGridConstPtr& msg);
  void onArea(const geometry_msgs::PolygonStampedConstPtr& msg);
  /** The last received area, transformed into the global frame, into the keep-out layer. */
  void placeArea();
  void onScan(Source& src, const sensor_msgs::LaserScanConstPtr& msg);
  bool toObservation(const Source& src, const sensor_msgs::LaserScan& scan, Observation& obs) const;
  bool lookup(const std::string& target, const std::string& source, const ros::Time& t, Pose2D& out,
              Point2D* origin = nullptr) const;

  std::string name_, global_frame_, robot_base_frame_;
  tf2_ros::Buffer& tf_;
  double transform_tolerance_ = 0.5, update_period_ = 0.2;
  Polygon footprint_;
  LayeredCostmap layered_;
  std::shared_ptr<StaticLayer> static_;
  std::vector<std::shared_ptr<ObstacleLayer>> obstacles_;
  std::shared_ptr<InflationLayer> inflation_;
  std::shared_ptr<KeepOutLayer> keepout_;
  std::string area_topic_, area_frame_;
  Polygon area_;  // in area_frame_; empty: no area
  ros::Subscriber area_sub_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::vector<std::pair<std::string, std::string>> layer_names_;  // (name, type), bottom first
  std::string map_topic_;
  double publish_frequency_ = 1.0, width_ = 0.0, height_ = 0.0, origin_x_ = 0.0, origin_y_ = 0.0,
         resolution_ = 0.05;
  std::string map_frame_;
  ros::Subscriber map_sub_;
  ros::Publisher grid_pub_;
  double last_update_ms_ = 0.0;
};

}  // namespace nav
}  // namespace coverage_nav
