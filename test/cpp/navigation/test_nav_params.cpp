// move_base's parameters as ros-planning/navigation (noetic) names them (nav_config.hpp):
// the real defaults, the deprecated names with the real warnings, the one list of ignored
// parameters, refusal of what is not implemented, pre-Hydro costmaps converted as costmap_2d
// converts them, costmap_2d's copying of a costmap's parameters into its layers.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "coverage_nav/navigation/footprint.hpp"
#include "coverage_nav/navigation/layers.hpp"
#include "coverage_nav/navigation/nav_config.hpp"

using namespace coverage_nav;
using namespace coverage_nav::nav;

namespace {

using Entries = std::vector<std::pair<std::string, ParamValue>>;

ParamValue tree(const Entries& entries) {
  ParamValue t = ParamValue::makeMap();
  for (const auto& e : entries) t.set(e.first, e.second);
  return t;
}

ParamValue pairs(const std::vector<std::pair<double, double>>& pts) {
  std::vector<ParamValue> out;
  for (const auto& p : pts) out.push_back(ParamValue::makeList({p.first, p.second}));
  return ParamValue::makeList(out);
}

ParamValue plugins(const std::vector<std::pair<std::string, std::string>>& layers) {
  std::vector<ParamValue> out;
  for (const auto& l : layers) out.push_back(tree({{"name", l.first}, {"type", l.second}}));
  return ParamValue::makeList(out);
}

// config/robot.yaml's facts, as /robot holds them.
const ParamValue& robot() {
  static const ParamValue r = tree({{"footprint", pairs({{0.4, 0.42}, {-0.4, 0.42}, {-0.4, -0.42}, {0.4, -0.42}})},
                                    {"max_vel_x", 1.0},
                                    {"max_vel_theta", 1.0},
                                    {"acc_lim_x", 1.0},
                                    {"acc_lim_theta", 2.0}});
  return r;
}

// The least a move_base needs here: the one local planner there is.
Entries minimal() { return {{"base_local_planner", kLocalPlanner}}; }

struct Read {
  ParamReader reader;
  MoveBaseConfig config;
  explicit Read(const Entries& entries, const ParamValue* r = &robot())
      : reader(tree(entries), "/move_base"), config(readMoveBaseConfig(reader, r)) {}
  bool warned(const std::string& text) const {
    for (const auto& w : reader.warnings())
      if (w == text) return true;
    return false;
  }
  bool ignored(const std::string& name) const {
    for (const auto& n : reader.ignored())
      if (n == name || n.rfind(name + " (", 0) == 0) return true;
    return false;
  }
};

std::string refusal(const Entries& entries) {
  try {
    Read r(entries);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const LayerConfig* layer(const CostmapConfig& c, const std::string& name) {
  for (const auto& l : c.layers)
    if (l.name == name) return &l;
  return nullptr;
}

// TurtleBot3-like pre-Hydro costmap_common_params (plugin-less), loaded into a costmap's
// namespace as its move_base.launch loads it (our own YAML in that shape, not a copy).
Entries preHydroCommon(const std::string& ns) {
  return {{ns + "/obstacle_range", 3.0},
          {ns + "/raytrace_range", 3.5},
          {ns + "/footprint", pairs({{-0.2, -0.15}, {-0.2, 0.15}, {0.08, 0.15}, {0.08, -0.15}})},
          {ns + "/inflation_radius", 1.0},
          {ns + "/cost_scaling_factor", 3.0},
          {ns + "/map_type", "costmap"},
          {ns + "/observation_sources", "scan"},
          {ns + "/scan/sensor_frame", "base_scan"},
          {ns + "/scan/data_type", "LaserScan"},
          {ns + "/scan/topic", "scan"},
          {ns + "/scan/marking", true},
          {ns + "/scan/clearing", true}};
}

}  // namespace

TEST(NavParams, DefaultsAreTheRealStacks) {
  const Read r(minimal());
  const MoveBaseConfig& c = r.config;
  EXPECT_EQ(c.base_global_planner, "navfn/NavfnROS");
  EXPECT_DOUBLE_EQ(c.move_base.planner_frequency, 0.0);
  EXPECT_DOUBLE_EQ(c.move_base.controller_frequency, 20.0);
  EXPECT_DOUBLE_EQ(c.move_base.planner_patience, 5.0);
  EXPECT_DOUBLE_EQ(c.move_base.controller_patience, 15.0);
  EXPECT_DOUBLE_EQ(c.move_base.oscillation_timeout, 0.0);
  EXPECT_EQ(c.move_base.max_planning_retries, -1);
  // costmap_2d
  EXPECT_DOUBLE_EQ(c.global.transform_tolerance, 0.3);
  EXPECT_DOUBLE_EQ(c.global.update_frequency, 5.0);
  EXPECT_DOUBLE_EQ(c.global.publish_frequency, 0.0);
  EXPECT_DOUBLE_EQ(c.local.width, 10.0);
  EXPECT_DOUBLE_EQ(c.local.footprint_padding, 0.01);
  EXPECT_FALSE(c.local.track_unknown_space);
  // The robot description's footprint, padded by costmap_2d's default 0.01 m.
  EXPECT_NEAR(inscribedRadius(c.local.footprint), 0.41, 1e-9);
  // dwa_local_planner
  EXPECT_DOUBLE_EQ(c.dwa.min_vel_x, 0.0);
  EXPECT_FALSE(c.dwa.latch_xy_goal_tolerance);
  EXPECT_DOUBLE_EQ(c.dwa.sim_period, 1.0 / 20.0);  // 1 / controller_frequency
  EXPECT_DOUBLE_EQ(c.dwa.path_distance_bias, 0.6);
  EXPECT_DOUBLE_EQ(c.dwa.goal_distance_bias, 0.8);
  EXPECT_DOUBLE_EQ(c.dwa.xy_goal_tolerance, 0.1);
  EXPECT_EQ(c.dwa.vx_samples, 3);
  EXPECT_DOUBLE_EQ(c.dwa.min_in_place_vel_theta, 0.4);  // min_vel_theta
  EXPECT_DOUBLE_EQ(c.dwa.rot_stopped_vel, 0.1);         // theta_stopped_vel
  EXPECT_DOUBLE_EQ(c.dwa.reverse_penalty, 0.0);         // ours: off, plain DWA
  EXPECT_FALSE(c.dwa.reverse_only_when_blocked);
  EXPECT_DOUBLE_EQ(c.dwa.rotate_to_heading_min_angle, 0.0);
  EXPECT_EQ(c.odom_topic, "odom");
  // The limits nobody set: the robot description's.
  EXPECT_DOUBLE_EQ(c.dwa.max_vel_x, 1.0);
  EXPECT_DOUBLE_EQ(c.dwa.acc_lim_theta, 2.0);
  // navfn: Dijkstra with navfn.h's neutral cost 50 and cost factor 0.8.
  EXPECT_TRUE(c.navfn.use_dijkstra);
  EXPECT_DOUBLE_EQ(c.navfn.cost_factor, 0.8);
  EXPECT_DOUBLE_EQ(c.navfn.escape_distance, 0.0);
  // move_base's default recoveries: conservative reset, rotate, aggressive reset (4 x
  // local_costmap/circumscribed_radius, 0.46 m by default), rotate.
  ASSERT_EQ(c.recoveries.size(), 4u);
  EXPECT_EQ(c.recoveries[0].name, "conservative_reset");
  EXPECT_DOUBLE_EQ(c.recoveries[0].reset_distance, 3.0);
  EXPECT_EQ(c.recoveries[1].kind, RecoveryConfig::Kind::Rotate);
  EXPECT_EQ(c.recoveries[2].name, "aggressive_reset");
  EXPECT_DOUBLE_EQ(c.recoveries[2].reset_distance, 4 * 0.46);
  EXPECT_EQ(c.recoveries[3].kind, RecoveryConfig::Kind::Rotate);
  EXPECT_TRUE(r.reader.ignored().empty());
}

TEST(NavParams, ClearingRotationAllowedFalseLeavesTheRotationsOut) {
  Entries e = minimal();
  e.push_back({"clearing_rotation_allowed", false});
  const Read r(e);
  ASSERT_EQ(r.config.recoveries.size(), 2u);
  for (const auto& rec : r.config.recoveries) EXPECT_EQ(rec.kind, RecoveryConfig::Kind::ClearCostmap);
}

TEST(NavParams, DeprecatedDwaNamesAreReadWithTheRealWarning) {
  Entries e = minimal();
  for (const auto& kv : std::vector<std::pair<std::string, double>>{{"rot_stopped_vel", 0.3},
                                                                    {"max_trans_vel", 0.4},
                                                                    {"max_rot_vel", 0.8},
                                                                    {"min_rot_vel", 0.25}})
    e.push_back({"DWAPlannerROS/" + kv.first, kv.second});
  const Read r(e);
  EXPECT_DOUBLE_EQ(r.config.dwa.rot_stopped_vel, 0.3);
  EXPECT_DOUBLE_EQ(r.config.dwa.max_vel_x, 0.4);  // |v| <= max_vel_trans
  EXPECT_DOUBLE_EQ(r.config.dwa.max_vel_theta, 0.8);
  EXPECT_DOUBLE_EQ(r.config.dwa.min_in_place_vel_theta, 0.25);
  // nav_core::loadParameterWithDeprecation's words.
  EXPECT_TRUE(r.warned("Parameter rot_stopped_vel is deprecated. Please use the name theta_stopped_vel instead."));
  EXPECT_TRUE(r.warned("Parameter max_trans_vel is deprecated. Please use the name max_vel_trans instead."));
  EXPECT_TRUE(r.warned("Parameter max_rot_vel is deprecated. Please use the name max_vel_theta instead."));
  EXPECT_TRUE(r.warned("Parameter min_rot_vel is deprecated. Please use the name min_vel_theta instead."));
  EXPECT_TRUE(r.reader.ignored().empty());
}

TEST(NavParams, TheCurrentNameWinsOverTheDeprecatedOne) {
  Entries e = minimal();
  e.push_back({"DWAPlannerROS/theta_stopped_vel", 0.2});
  e.push_back({"DWAPlannerROS/rot_stopped_vel", 0.5});
  const Read r(e);
  EXPECT_DOUBLE_EQ(r.config.dwa.rot_stopped_vel, 0.2);
  EXPECT_TRUE(r.ignored("DWAPlannerROS/rot_stopped_vel"));
  for (const auto& w : r.reader.warnings()) EXPECT_EQ(w.find("deprecated"), std::string::npos) << w;
}

TEST(NavParams, MinVelThetaIsDwasNameTrajectoryPlannersIsIgnored) {
  Entries e = minimal();
  e.push_back({"DWAPlannerROS/min_in_place_vel_theta", 0.2});  // base_local_planner's (TrajectoryPlanner) name
  const Read r(e);
  EXPECT_DOUBLE_EQ(r.config.dwa.min_in_place_vel_theta, 0.4);
  EXPECT_TRUE(r.ignored("DWAPlannerROS/min_in_place_vel_theta"));
}

TEST(NavParams, OneWarningListsEveryParameterNotUsed) {
  Entries e = minimal();
  e.push_back({"DWAPlannerROS/stop_time_buffer", 0.2});    // real DWA's, not implemented
  e.push_back({"DWAPlannerROS/holonomic_robot", false});   // TrajectoryPlanner's
  e.push_back({"DWAPlannerROS/max_vel_y", 0.1});           // only 0 is implemented
  e.push_back({"DWAPlannerROS/vy_samples", 10});           // ... so lateral samples mean something
  e.push_back({"TrajectoryPlannerROS/max_vel_x", 0.5});    // a planner not in use
  e.push_back({"local_costmap/plugins", plugins({{"obstacle_layer", "costmap_2d::ObstacleLayer"}})});
  e.push_back({"local_costmap/obstacle_layer/combination_method", 0});
  e.push_back({"local_costmap/obstacle_layer/observation_sources", "scan"});
  e.push_back({"local_costmap/obstacle_layer/scan/data_type", "LaserScan"});
  e.push_back({"local_costmap/obstacle_layer/scan/observation_persistence", 1.0});
  e.push_back({"local_costmap/obstacle_layer/scan/topic", "front/scan"});
  e.push_back({"controller_frequency", 10.0});
  e.push_back({"speed_limit", 1.0});  // nobody's
  const Read r(e);
  const std::vector<std::string> expected = {
      "DWAPlannerROS/holonomic_robot",
      "DWAPlannerROS/max_vel_y (0.1: only 0 is implemented: a non-holonomic base (no lateral motion))",
      "DWAPlannerROS/stop_time_buffer",
      "DWAPlannerROS/vy_samples",
      "TrajectoryPlannerROS/max_vel_x",
      "local_costmap/obstacle_layer/combination_method (0: only 1 is implemented: each cell takes the higher cost "
      "(updateWithMax))",
      "local_costmap/obstacle_layer/scan/observation_persistence (1: only 0 is implemented: each message is used "
      "once, then dropped)",
      "speed_limit"};
  EXPECT_EQ(r.reader.ignored(), expected);
  const std::string w = r.reader.ignoredWarning();
  EXPECT_EQ(w.rfind("/move_base: ignored parameters (set, but not used by this node): DWAPlannerROS/holonomic_robot, ",
                    0),
            0u)
      << w;
  for (const auto& name : expected) EXPECT_NE(w.find(name), std::string::npos) << name;
  EXPECT_EQ(r.config.local.layers[0].sources[0].topic, "front/scan");
}

TEST(NavParams, UnimplementedValuesAreRefusedNamingParameterAndValue) {
  const auto with = [](const std::string& name, const ParamValue& v) {
    Entries e = minimal();
    e.push_back({name, v});
    return refusal(e);
  };
  std::string why = with("base_local_planner", "teb_local_planner/TebLocalPlannerROS");
  EXPECT_NE(why.find("/move_base/base_local_planner"), std::string::npos) << why;
  EXPECT_NE(why.find("'teb_local_planner/TebLocalPlannerROS' is not implemented"), std::string::npos) << why;
  why = with("base_global_planner", "global_planner/GlobalPlanner");
  EXPECT_NE(why.find("/move_base/base_global_planner: 'global_planner/GlobalPlanner' is not implemented"),
            std::string::npos) << why;
  // Unset, move_base would load base_local_planner/TrajectoryPlannerROS: refused, not replaced.
  why = refusal({});
  EXPECT_NE(why.find("/move_base/base_local_planner: not set"), std::string::npos) << why;
  EXPECT_NE(why.find("base_local_planner/TrajectoryPlannerROS"), std::string::npos) << why;
  why = with("local_costmap/plugins", plugins({{"sonar", "range_sensor_layer::RangeSensorLayer"}}));
  EXPECT_NE(why.find("'range_sensor_layer::RangeSensorLayer' is not implemented"), std::string::npos) << why;
  why = with("recovery_behaviors", ParamValue::makeList({tree({{"name", "slow"}, {"type", "move_slow_and_clear/MoveSlowAndClear"}})}));
  EXPECT_NE(why.find("'move_slow_and_clear/MoveSlowAndClear' is not implemented"), std::string::npos) << why;
  why = with("DWAPlannerROS/vx_samples", "six");
  EXPECT_NE(why.find("/move_base/DWAPlannerROS/vx_samples: must be an integer, got 'six'"), std::string::npos) << why;
  Entries e = minimal();
  e.push_back({"global_costmap/observation_sources", "sonar"});
  e.push_back({"global_costmap/sonar/data_type", "Range"});
  why = refusal(e);
  EXPECT_NE(why.find("/move_base/global_costmap/sonar/data_type: 'Range'"), std::string::npos) << why;
  EXPECT_EQ(refusal(minimal()), "");
}

TEST(NavParams, RecoveryTypesWithoutTheirPackageAreTheDeprecatedApi) {
  Entries e = minimal();
  e.push_back({"recovery_behaviors", ParamValue::makeList({tree({{"name", "reset"}, {"type", "ClearCostmapRecovery"}}),
                                                           tree({{"name", "back"}, {"type", "coverage_nav/BackUpRecovery"}})})});
  e.push_back({"reset/reset_distance", 2.0});
  e.push_back({"back/backup_distance", 0.3});
  const Read r(e);
  ASSERT_EQ(r.config.recoveries.size(), 2u);
  EXPECT_DOUBLE_EQ(r.config.recoveries[0].reset_distance, 2.0);
  EXPECT_DOUBLE_EQ(r.config.recoveries[1].backup_distance, 0.3);
  EXPECT_TRUE(r.warned("Recovery behavior specifications should now include the package name. You are using a "
                       "deprecated API. Please switch from ClearCostmapRecovery to "
                       "clear_costmap_recovery/ClearCostmapRecovery in your yaml file."));
  e.push_back({"recovery_behaviors", ParamValue::makeList({tree({{"name", "a"}, {"type", "rotate_recovery/RotateRecovery"}}),
                                                           tree({{"name", "a"}, {"type", "rotate_recovery/RotateRecovery"}})})});
  EXPECT_NE(refusal(e).find("already exists"), std::string::npos);
}

TEST(NavParams, PreHydroCostmapBecomesStaticObstacleAndInflationLayers) {
  Entries e = minimal();
  for (const char* ns : {"global_costmap", "local_costmap"})
    for (const auto& kv : preHydroCommon(ns)) e.push_back(kv);
  e.push_back({"global_costmap/static_map", true});
  e.push_back({"global_costmap/global_frame", "map"});
  e.push_back({"global_costmap/robot_base_frame", "base_footprint"});
  e.push_back({"local_costmap/static_map", false});
  e.push_back({"local_costmap/rolling_window", true});
  e.push_back({"local_costmap/width", 3.0});
  const Read r(e);
  const CostmapConfig& g = r.config.global;
  ASSERT_TRUE(g.pre_hydro);
  ASSERT_EQ(g.layers.size(), 3u);
  EXPECT_EQ(g.layers[0].type, "costmap_2d::StaticLayer");
  EXPECT_EQ(g.layers[1].type, "costmap_2d::ObstacleLayer");
  EXPECT_EQ(g.layers[2].type, "costmap_2d::InflationLayer");
  EXPECT_TRUE(g.layers[0].static_params.track_unknown_space);  // the static layer's own default
  EXPECT_FALSE(g.layers[1].track_unknown_space);               // the costmap's (false)
  ASSERT_EQ(g.layers[1].sources.size(), 1u);
  const SourceConfig& scan = g.layers[1].sources[0];
  EXPECT_EQ(scan.topic, "scan");
  EXPECT_EQ(scan.data_type, "LaserScan");
  EXPECT_EQ(scan.sensor_frame, "base_scan");
  EXPECT_TRUE(scan.clearing);
  EXPECT_DOUBLE_EQ(scan.obstacle_range, 3.0);  // moved down from the costmap's namespace
  EXPECT_DOUBLE_EQ(scan.raytrace_range, 3.5);
  EXPECT_DOUBLE_EQ(g.layers[2].inflation.inflation_radius, 1.0);
  EXPECT_DOUBLE_EQ(g.layers[2].inflation.cost_scaling_factor, 3.0);
  EXPECT_EQ(g.robot_base_frame, "base_footprint");
  EXPECT_NEAR(circumscribedRadius(g.footprint), std::hypot(0.21, 0.16), 1e-9);  // its own, padded
  // No static_map: no static layer.
  ASSERT_EQ(r.config.local.layers.size(), 2u);
  EXPECT_EQ(r.config.local.layers[0].type, "costmap_2d::ObstacleLayer");
  EXPECT_TRUE(r.warned("global_costmap: Parameter \"plugins\" not provided, loading pre-Hydro parameters"));
  EXPECT_TRUE(r.warned("local_costmap: Parameter \"plugins\" not provided, loading pre-Hydro parameters"));
  EXPECT_TRUE(r.reader.ignored().empty()) << r.reader.ignoredWarning();
}

TEST(NavParams, PreHydroVoxelMapIsAFlatObstacleLayerWithItsVoxelNamesListed) {
  Entries e = minimal();
  for (const auto& kv : preHydroCommon("local_costmap")) e.push_back(kv);
  e.push_back({"local_costmap/map_type", "voxel"});
  e.push_back({"local_costmap/z_voxels", 10});
  e.push_back({"local_costmap/max_obstacle_height", 0.6});
  const Read r(e);
  const LayerConfig* obstacles = layer(r.config.local, "obstacle_layer");
  ASSERT_NE(obstacles, nullptr);
  EXPECT_EQ(obstacles->type, "costmap_2d::VoxelLayer");
  EXPECT_DOUBLE_EQ(obstacles->max_obstacle_height, 0.6);
  EXPECT_TRUE(r.ignored("local_costmap/z_voxels"));
}

TEST(NavParams, PluginStyleCostmapCopiesItsParametersIntoTheLayers) {
  // Husky-like: ranges and track_unknown_space at the costmap's level, layers named freely.
  Entries e = minimal();
  e.push_back({"global_costmap/plugins", plugins({{"static", "costmap_2d::StaticLayer"},
                                                  {"obstacles_laser", "costmap_2d::ObstacleLayer"},
                                                  {"inflation", "costmap_2d::InflationLayer"}})});
  e.push_back({"global_costmap/obstacle_range", 5.5});
  e.push_back({"global_costmap/raytrace_range", 6.0});
  e.push_back({"global_costmap/track_unknown_space", true});
  e.push_back({"global_costmap/static/map_topic", "/map"});
  e.push_back({"global_costmap/obstacles_laser/track_unknown_space", false});  // costmap_2d overwrites it
  e.push_back({"global_costmap/obstacles_laser/observation_sources", "laser"});
  e.push_back({"global_costmap/obstacles_laser/laser/data_type", "LaserScan"});
  e.push_back({"global_costmap/obstacles_laser/laser/topic", "front/scan"});
  e.push_back({"global_costmap/obstacles_laser/laser/inf_is_valid", true});
  e.push_back({"global_costmap/inflation/inflation_radius", 1.0});
  e.push_back({"global_costmap/static_map", true});  // pre-Hydro name beside plugins
  const Read r(e);
  const LayerConfig* laser = layer(r.config.global, "obstacles_laser");
  ASSERT_NE(laser, nullptr);
  EXPECT_TRUE(laser->track_unknown_space);
  EXPECT_DOUBLE_EQ(laser->sources[0].obstacle_range, 5.5);
  EXPECT_DOUBLE_EQ(laser->sources[0].raytrace_range, 6.0);
  EXPECT_TRUE(layer(r.config.global, "static")->static_params.track_unknown_space);
  EXPECT_TRUE(r.ignored("global_costmap/obstacles_laser/track_unknown_space"));
  EXPECT_TRUE(r.warned("global_costmap: Pre-Hydro parameter \"static_map\" unused since \"plugins\" is provided"));
  // The same value below as above is no conflict.
  e.push_back({"global_costmap/obstacles_laser/track_unknown_space", true});
  EXPECT_FALSE(Read(e).ignored("global_costmap/obstacles_laser/track_unknown_space"));
}

TEST(NavParams, PointCloud2SourcesWithObstacleHeights) {
  Entries e = minimal();
  e.push_back({"local_costmap/plugins", plugins({{"obstacles", "costmap_2d::VoxelLayer"}})});
  e.push_back({"local_costmap/obstacles/observation_sources", "points"});
  e.push_back({"local_costmap/obstacles/max_obstacle_height", 1.2});
  e.push_back({"local_costmap/obstacles/points/data_type", "PointCloud2"});
  e.push_back({"local_costmap/obstacles/points/topic", "/points_obstacles"});
  e.push_back({"local_costmap/obstacles/points/min_obstacle_height", 0.1});
  e.push_back({"local_costmap/obstacles/points/max_obstacle_height", 1.5});
  const Read r(e);
  const SourceConfig& s = r.config.local.layers[0].sources[0];
  EXPECT_EQ(s.data_type, "PointCloud2");
  EXPECT_DOUBLE_EQ(s.min_obstacle_height, 0.1);
  EXPECT_DOUBLE_EQ(s.max_obstacle_height, 1.5);
  EXPECT_DOUBLE_EQ(r.config.local.layers[0].max_obstacle_height, 1.2);
  EXPECT_FALSE(s.clearing);  // costmap_2d's default
  EXPECT_DOUBLE_EQ(s.obstacle_range, 2.5);
  EXPECT_DOUBLE_EQ(s.raytrace_range, 3.0);
}

TEST(NavParams, FootprintIsSearchedUpwardsThenRobotRadiusThenTheRobotDescription) {
  Entries e = minimal();
  e.push_back({"footprint", "[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]"});  // move_base's level
  e.push_back({"local_costmap/robot_radius", 0.25});
  e.push_back({"local_costmap/footprint_padding", 0.0});
  e.push_back({"global_costmap/robot_radius", 0.3});
  e.push_back({"global_costmap/footprint", "[]"});  // empty: as if unset, robot_radius counts
  const Read r(e);
  // A footprint found upwards wins over a robot_radius nearer (makeFootprintFromParams).
  EXPECT_NEAR(inscribedRadius(r.config.local.footprint), 0.2, 1e-9);
  EXPECT_TRUE(r.ignored("local_costmap/robot_radius"));
  EXPECT_NEAR(circumscribedRadius(r.config.global.footprint), 0.3, 0.02);
  // Nothing set: the robot description's footprint.
  EXPECT_NEAR(inscribedRadius(Read(minimal()).config.local.footprint), 0.41, 1e-9);
  Entries radius = minimal();
  radius.push_back({"local_costmap/robot_radius", 0.25});
  EXPECT_NEAR(inscribedRadius(Read(radius).config.local.footprint), 0.26, 0.01);  // a padded 16-gon
}

TEST(NavParams, WithoutTheRobotDescriptionTheMissingFootprintIsRefused) {
  try {
    Read r(minimal(), nullptr);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/robot/footprint"), std::string::npos) << e.what();
  }
}

TEST(NavParams, DescribeNamesTheEffectiveValues) {
  Entries e = minimal();
  e.push_back({"DWAPlannerROS/rot_stopped_vel", 0.3});
  const std::string text = describe(Read(e).config);
  EXPECT_NE(text.find("DWAPlannerROS/theta_stopped_vel: 0.3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("controller_frequency: 20\n"), std::string::npos);
  EXPECT_NE(text.find("recovery_behaviors[2]: aggressive_reset clear reset_distance=1.840000\n"), std::string::npos);
}

// Why config/navigation/global_costmap.yaml leaves the costmap's track_unknown_space unset
// (false): costmap_2d copies it into the obstacle layer, which must stay false. The master's
// own value is then only the background that the static and the obstacle layers paint over:
// with an obstacle layer that tracks no unknown space, every cell comes out the same.
TEST(NavParams, TheGlobalMastersTrackUnknownSpaceLeavesItsCostsAlone) {
  std::vector<std::vector<uint8_t>> results;
  for (const bool master_unknown : {true, false}) {
    StaticLayerParams sp;  // track_unknown_space true: the map's unknown stays 255 in the layer
    auto stat = std::make_shared<StaticLayer>(sp);
    auto obs = std::make_shared<ObstacleLayer>(false);
    InflationParams ip;
    ip.inflation_radius = 0.5;
    ip.cost_scaling_factor = 10.0;
    ip.inscribed_radius = 0.42;
    auto infl = std::make_shared<InflationLayer>(ip);
    LayeredCostmap lc(false, master_unknown);
    lc.addLayer(stat);
    lc.addLayer(obs);
    lc.addLayer(infl);
    const int n = 60;
    std::vector<int8_t> map(n * n, 0);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (x > 40) map[y * n + x] = -1;              // unknown strip
        if (x == 20 && y > 10 && y < 50) map[y * n + x] = 100;  // a wall
      }
    lc.resize(n, n, 0.05, 0.0, 0.0);
    stat->setMap(n, n, 0.05, 0.0, 0.0, map);
    lc.update(1.0, 1.0);
    Observation o;
    o.origin = {0.5, 0.5};
    o.hits = {{1.5, 2.5}, {2.5, 1.0}};
    o.free_ends = {{2.9, 2.9}};
    o.obstacle_range = 5.0;
    o.raytrace_range = 6.0;
    obs->addObservation(o);
    lc.update(1.0, 1.0);
    Observation far;  // a partial update, elsewhere
    far.origin = {2.5, 2.5};
    far.hits = {{2.7, 2.8}};
    obs->addObservation(far);
    lc.update(1.0, 1.0);
    results.push_back(lc.costmap().data());
  }
  EXPECT_EQ(results[0], results[1]);
}
