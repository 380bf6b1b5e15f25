// move_base's configuration as ros-planning/navigation (noetic) reads it: move_base, two
// costmap_2d namespaces with their layers (plugin-style, or the pre-Hydro style that costmap_2d
// converts), NavfnROS, DWAPlannerROS and the recovery behaviours, with the real names, the
// real deprecated names (accepted with the real warning) and the real defaults. ROS-free:
// move_base reads a snapshot of its namespace (param_tree.hpp), the gtests hand-made trees.
// Values the stack does not implement (a local planner but DWA, a global planner but NavFn,
// an unknown layer, recovery or data_type) are refused with a ConfigError naming parameter
// and value; parameters it does not use are left for the one "ignored parameters" warning.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/dwa.hpp"
#include "coverage_nav/navigation/layers.hpp"
#include "coverage_nav/navigation/move_base_core.hpp"
#include "coverage_nav/navigation/navfn.hpp"
#include "coverage_nav/navigation/people_layer.hpp"
#include "coverage_nav/navigation/param_tree.hpp"

namespace coverage_nav {
namespace nav {

using coverage_nav::ConfigError;

/** One observation source of an obstacle layer (costmap_2d's ObservationBuffer). */
struct SourceConfig {
  std::string name, topic;
  std::string data_type = "PointCloud";  // LaserScan, PointCloud or PointCloud2
  std::string sensor_frame;              // "": the message's frame is the sensor origin
  double obstacle_range = 2.5;           // m, farther points are not marked (3-D distance)
  double raytrace_range = 3.0;           // m, free space is cleared this far
  double min_obstacle_height = 0.0;      // m, in the global frame: lower points are dropped
  double max_obstacle_height = 2.0;      // m, ... higher points too
  double expected_update_rate = 0.0;     // s between messages before the costmap is stale (0: never)
  bool inf_is_valid = false;             // LaserScan: inf readings clear up to raytrace_range
  bool marking = true;
  bool clearing = false;
};

/** One layer of a costmap, in the order of `plugins` (bottom first). */
struct LayerConfig {
  enum class Kind { Static, Obstacle, Inflation, KeepOut, People };
  Kind kind = Kind::Static;
  std::string name, type;
  // static layer
  StaticLayerParams static_params;
  std::string map_topic = "map";
  // obstacle (and voxel, flattened) layer
  bool track_unknown_space = false;
  double max_obstacle_height = 2.0;  // m, higher points clear but do not mark
  std::vector<SourceConfig> sources;
  // inflation layer (inscribed_radius: the costmap's footprint)
  InflationParams inflation;
  // keep-out layer (ours)
  std::string area_topic = "/coverage_area";
  // people layer (ours): coverage_nav/TrackArray topic, relative to move_base's namespace
  std::string tracks_topic = "people/tracks";
  PeopleLayerParams people;
};

/** One costmap_2d namespace (global_costmap, local_costmap). */
struct CostmapConfig {
  std::string name;
  std::string global_frame = "map", robot_base_frame = "base_link";
  double transform_tolerance = 0.3;  // s
  double update_frequency = 5.0;     // Hz
  double publish_frequency = 0.0;    // Hz, 0: the grid is never published
  bool rolling_window = false, track_unknown_space = false;
  double width = 10.0, height = 10.0, resolution = 0.05, origin_x = 0.0, origin_y = 0.0;
  double footprint_padding = 0.01;  // m
  Polygon footprint;                // padded, base_link
  bool pre_hydro = false;           // `plugins` was missing: layers made from the old parameters
  std::vector<LayerConfig> layers;
};

/** One recovery behaviour of the list move_base runs in order. */
struct RecoveryConfig {
  enum class Kind { ClearCostmap, Rotate, BackUp };
  Kind kind = Kind::ClearCostmap;
  std::string name, type;
  double reset_distance = 3.0;                       // clear: m, square side kept around the robot
  double max_vel_theta = 1.0, acc_lim_theta = 3.2;  // rotate: the local planner's limits
  double backup_distance = 0.5, backup_speed = 0.2;  // back up (ours)
};

struct MoveBaseConfig {
  MoveBaseParams move_base;
  std::string base_global_planner = "navfn/NavfnROS";
  std::string base_local_planner = "dwa_local_planner/DWAPlannerROS";
  CostmapConfig global, local;
  NavfnParams navfn;
  DwaParams dwa;
  std::string odom_topic = "odom";  // DWAPlannerROS/odom_topic
  std::vector<RecoveryConfig> recoveries;
};

/** The implemented planners (move_base's base_global_planner / base_local_planner values). */
constexpr const char* kGlobalPlanner = "navfn/NavfnROS";
constexpr const char* kLocalPlanner = "dwa_local_planner/DWAPlannerROS";

/**
 * Reads move_base's namespace. `robot`: the robot description (/robot, config/robot.yaml), or
 * nullptr; its footprint and limits stand in where the namespace sets none. Deprecation and
 * pre-Hydro notes go to params.warnings(), unused names stay unused in `params`.
 * Throws ConfigError for a value that cannot be used.
 */
MoveBaseConfig readMoveBaseConfig(ParamReader& params, const ParamValue* robot);

/** Reads one costmap namespace (`name`: "global_costmap", "local_costmap"). */
CostmapConfig readCostmapConfig(ParamReader& params, const std::string& name, const ParamValue* robot);

/** Every effective value, one `name: value` line each (move_base --print-params). */
std::string describe(const MoveBaseConfig& config);

}  // namespace nav
}  // namespace coverage_nav
