// ROS side of one costmap (costmap_2d's Costmap2DROS, lean): layers as the CostmapConfig
// lists them (nav_config.hpp: plugin-style or converted from pre-Hydro parameters), /map into
// the static layer, LaserScan / PointCloud / PointCloud2 observation sources into their obstacle
// layer (3-D points, min/max_obstacle_height in the global frame), robot pose from TF, the grid
// published as OccupancyGrid; people/tracks (coverage_nav/TrackArray) into the people layer.
#pragma once

#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_ros/buffer.h>

#include <coverage_nav/TrackArray.h>

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/navigation/keepout.hpp"
#include "coverage_nav/navigation/layers.hpp"
#include "coverage_nav/navigation/nav_config.hpp"
#include "coverage_nav/navigation/people_layer.hpp"

namespace coverage_nav {
namespace nav {

class CostmapROS {
 public:
  /** Builds the layers of `config`; publishes on ~<name>/costmap (`private_nh`: move_base's). */
  CostmapROS(const CostmapConfig& config, ros::NodeHandle& private_nh, tf2_ros::Buffer& tf);

  /** Takes in pending observations and repaints (call at update_frequency). */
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
  const std::string& globalFrame() const { return config_.global_frame; }
  const Polygon& footprint() const { return config_.footprint; }
  const CostmapConfig& config() const { return config_; }
  /** Centre cost from which footprint checks are needed (inflation at the circumscribed radius). */
  uint8_t footprintCheckCost() const;
  double updatePeriod() const { return 1.0 / config_.update_frequency; }
  double lastUpdateMs() const { return last_update_ms_; }

 private:
  using Point3 = std::array<double, 3>;
  /** One message, as points in its own frame: hits (returns) and free ends (clear only). */
  struct Pending {
    std::string frame;
    ros::Time stamp;
    std::vector<Point3> hits, free_ends;
  };
  struct Source {
    SourceConfig config;
    size_t layer = 0;  // index into obstacles_
    ros::Time last_msg;
    ros::Subscriber sub;
    std::deque<Pending> pending;
  };
  void addObstacleLayer(const LayerConfig& layer);
  void subscribe(Source& src);
  void onMap(const nav_msgs::OccupancyGridConstPtr& msg);
  void onArea(const geometry_msgs::PolygonStampedConstPtr& msg);
  /** The tracks, moved into the global frame, into the people layer (bad ones named, dropped). */
  void onTracks(const coverage_nav::TrackArrayConstPtr& msg);
  /** The last received area, transformed into the global frame, into the keep-out layer. */
  void placeArea();
  void queue(Source& src, Pending&& p);
  void onScan(Source& src, const sensor_msgs::LaserScanConstPtr& msg);
  void onCloud(Source& src, const sensor_msgs::PointCloudConstPtr& msg);
  void onCloud2(Source& src, const sensor_msgs::PointCloud2ConstPtr& msg);
  bool toObservation(const Source& src, const Pending& msg, Observation& obs) const;
  bool lookup(const std::string& target, const std::string& source, const ros::Time& t, Pose2D& out) const;
  bool lookup3d(const std::string& target, const std::string& source, const ros::Time& t,
                geometry_msgs::Transform& out) const;

  CostmapConfig config_;
  tf2_ros::Buffer& tf_;
  LayeredCostmap layered_;
  std::shared_ptr<StaticLayer> static_;
  std::vector<std::shared_ptr<ObstacleLayer>> obstacles_;
  std::vector<double> obstacle_max_height_;  // per obstacle layer: higher points clear only
  std::shared_ptr<InflationLayer> inflation_;
  std::shared_ptr<KeepOutLayer> keepout_;
  std::string area_topic_, area_frame_;
  Polygon area_;  // in area_frame_; empty: no area
  ros::Subscriber area_sub_;
  std::shared_ptr<PeopleLayer> people_;
  std::string tracks_topic_;
  // the last frame without a transform that was warned about, and when: a new frame is named
  // at once, the same one at most every 5 s
  std::string untransformable_frame_;
  ros::WallTime untransformable_warned_;
  ros::Subscriber tracks_sub_;
  std::vector<std::unique_ptr<Source>> sources_;
  std::string map_frame_;
  ros::Subscriber map_sub_;
  ros::Publisher grid_pub_;
  double last_update_ms_ = 0.0;
};

}  // namespace nav
}  // namespace coverage_nav
