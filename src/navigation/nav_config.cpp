// move_base's parameters with ros-planning/navigation's (noetic) names, meanings and defaults;
// see nav_config.hpp. Sources read for the names: move_base/src/move_base.cpp,
// costmap_2d/src/costmap_2d_ros.cpp (copyParentParameters, loadOldParameters),
// costmap_2d/plugins/*.cpp and cfg/*.cfg, navfn/src/navfn_ros.cpp,
// dwa_local_planner/cfg/DWAPlanner.cfg, base_local_planner's local_planner_limits,
// clear_costmap_recovery and rotate_recovery.
#include "coverage_nav/navigation/nav_config.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "coverage_nav/navigation/footprint.hpp"

namespace coverage_nav {
namespace nav {
namespace {

using Type = ParamValue::Type;

const char* kRobotHint = ": not set (load config/robot.yaml onto /robot: launch/robot.launch)";

// ------------------------------------------------------------------ footprint and limits

std::string listToText(const ParamValue& v, const std::string& where) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < v.list.size(); ++i) {
    const ParamValue& p = v.list[i];
    if (p.type != Type::List || p.list.size() != 2)
      throw ConfigError(where + ": point " + std::to_string(i) + " is not a pair [x, y]");
    os << (i ? ", [" : "[");
    for (int k = 0; k < 2; ++k) {
      if (!p.list[k].isNumber())
        throw ConfigError(where + ": point " + std::to_string(i) + " has a coordinate that is not a number");
      os << p.list[k].number() << (k == 0 ? ", " : "]");
    }
  }
  os << "]";
  return os.str();
}

Polygon polygonFrom(const ParamValue& v, const std::string& where) {
  std::string text;
  if (v.type == Type::String) text = v.s;
  else if (v.type == Type::List) text = listToText(v, where);
  else throw ConfigError(where + ": must be a list [[x, y], ...] or its string form");
  Polygon fp;
  std::string err;
  if (!parseFootprint(text, fp, err)) throw ConfigError(where + ": " + err + " in '" + text + "'");
  return fp;
}

bool emptyFootprint(const ParamValue& v) {
  return v.type == Type::String && (v.s.empty() || v.s == "[]");
}

// costmap_2d's makeFootprintFromParams: `footprint`, else `robot_radius`, each searched upwards
// from the costmap's namespace; then (ours) the robot description's footprint.
Polygon readFootprint(ParamReader& p, const std::string& cm, const ParamValue* robot) {
  const std::string at = p.search(cm, "footprint");
  if (!at.empty() && !emptyFootprint(*p.peek(at))) return polygonFrom(*p.get(at), p.fullName(at));
  if (!at.empty()) p.markUsed(at);
  const std::string radius = p.search(cm, "robot_radius");
  if (!radius.empty()) {
    const double r = p.number(radius, 0.0);
    if (r <= 0.0) throw ConfigError(p.fullName(radius) + ": must be > 0");
    return circleFootprint(r);
  }
  const ParamValue* fp = robot ? robot->find("footprint") : nullptr;
  if (!fp)
    throw ConfigError(p.fullName(joinName(cm, "footprint")) + " and robot_radius not set, and /robot/footprint" + kRobotHint);
  return polygonFrom(*fp, "/robot/footprint");
}

// A velocity or acceleration limit: the namespace's own (or its deprecated name), else the
// robot description's /robot/<robot_name>, else `fallback` (NaN: none, refused).
double limit(ParamReader& p, const std::string& ns, const std::string& name, const std::string& old,
             const ParamValue* robot, const std::string& robot_name, double fallback = std::nan("")) {
  if (p.has(joinName(ns, name)) || (!old.empty() && p.has(joinName(ns, old))))
    return old.empty() ? p.number(joinName(ns, name), 0.0) : p.renamedNumber(ns, name, old, 0.0);
  const ParamValue* v = robot ? robot->find(robot_name) : nullptr;
  if (v && v->isNumber()) return v->number();
  if (!std::isnan(fallback)) return fallback;
  throw ConfigError(p.fullName(joinName(ns, name)) + " and /robot/" + robot_name + kRobotHint);
}

// A renamed parameter this stack does not implement: the real warning, and it stays unused.
void deprecatedOnly(ParamReader& p, const std::string& ns, const std::string& current, const std::string& old) {
  if (p.has(joinName(ns, old)) && !p.has(joinName(ns, current)))
    p.warn("Parameter " + old + " is deprecated. Please use the name " + current + " instead.");
}

// ------------------------------------------------------------------ layers

// Where a layer reads its parameters. costmap_2d copies some of the costmap's own parameters
// down into a layer's namespace (copyParentParameters: the costmap's value wins), and the
// pre-Hydro conversion (loadOldParameters) moves them there: `inherited` names are read from
// the costmap's namespace first.
struct Scope {
  ParamReader& p;
  std::string cm, own;
  std::set<std::string> inherited;

  std::string at(const std::string& name) const {
    const std::string parent = joinName(cm, name), mine = joinName(own, name);
    if (inherited.count(name) && p.has(parent)) {
      if (p.has(mine)) {
        if (p.peek(mine)->text() == p.peek(parent)->text()) p.markUsed(mine);
        else p.note(mine, "costmap_2d copies " + p.fullName(parent) + " over it");
      }
      return parent;
    }
    return mine;
  }
  double number(const std::string& n, double fb) const { return p.number(at(n), fb); }
  int integer(const std::string& n, int fb) const { return p.integer(at(n), fb); }
  bool flag(const std::string& n, bool fb) const { return p.flag(at(n), fb); }
  std::string text(const std::string& n, const std::string& fb) const { return p.text(at(n), fb); }
  void fixed(const std::string& n, const ParamValue& v, const std::string& why) const { p.fixed(at(n), v, why); }
};

const std::set<std::string> kStaticInherited = {"map_topic", "unknown_cost_value", "lethal_cost_threshold",
                                                "track_unknown_space"};
const std::set<std::string> kObstacleInherited = {"max_obstacle_height", "raytrace_range", "obstacle_range",
                                                  "track_unknown_space"};
const std::set<std::string> kVoxelInherited = {"origin_z", "z_resolution", "z_voxels", "mark_threshold",
                                               "unknown_threshold", "publish_voxel_map"};
const std::set<std::string> kInflationInherited = {"cost_scaling_factor", "inflation_radius"};

std::vector<std::string> words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  for (std::string w; is >> w;) out.push_back(w);
  return out;
}

SourceConfig readSource(const Scope& s, const std::string& name, bool pre_hydro) {
  ParamReader& p = s.p;
  // Pre-Hydro: the source's namespace sits beside the old parameters, in the costmap's own.
  const std::string ns = (pre_hydro && p.has(joinName(s.cm, name))) ? joinName(s.cm, name) : joinName(s.own, name);
  const auto in = [&](const std::string& n) { return joinName(ns, n); };
  SourceConfig c;
  c.name = name;
  c.topic = p.text(in("topic"), name);
  c.sensor_frame = p.text(in("sensor_frame"), "");
  p.fixed(in("observation_persistence"), 0.0, "each message is used once, then dropped");
  c.expected_update_rate = p.number(in("expected_update_rate"), 0.0);
  c.data_type = p.text(in("data_type"), "PointCloud");
  if (c.data_type != "LaserScan" && c.data_type != "PointCloud" && c.data_type != "PointCloud2")
    throw ConfigError(p.fullName(in("data_type")) + ": '" + c.data_type +
                      "': only topics that use point clouds or laser scans are supported (LaserScan, PointCloud, "
                      "PointCloud2)");
  c.min_obstacle_height = p.number(in("min_obstacle_height"), 0.0);
  c.max_obstacle_height = p.number(in("max_obstacle_height"), 2.0);
  c.inf_is_valid = p.flag(in("inf_is_valid"), false);
  if (c.inf_is_valid && c.data_type != "LaserScan") {
    p.warn("obstacle_layer: inf_is_valid option is not applicable to PointCloud observations.");
    p.note(in("inf_is_valid"), "a cloud has no infinite readings");
  }
  c.clearing = p.flag(in("clearing"), false);
  c.marking = p.flag(in("marking"), true);
  // obstacle_range and raytrace_range: searched upwards from the source (roscpp searchParam).
  const auto range = [&](const std::string& n, double fb) {
    if (p.has(in(n))) return p.number(in(n), fb);
    const std::string layer = s.at(n);
    if (p.has(layer)) return p.number(layer, fb);
    const std::string above = p.search(parentName(s.cm), n);
    return above.empty() ? fb : p.number(above, fb);
  };
  c.obstacle_range = range("obstacle_range", 2.5);
  c.raytrace_range = range("raytrace_range", 3.0);
  if (c.obstacle_range < 0.0 || c.raytrace_range < 0.0 || c.min_obstacle_height > c.max_obstacle_height)
    throw ConfigError(p.fullName(ns) + ": need obstacle_range, raytrace_range >= 0 and min_obstacle_height <= "
                      "max_obstacle_height");
  return c;
}

void readPeople(const Scope& s, LayerConfig& l) {
  PeopleLayerParams& pp = l.people;
  l.tracks_topic = s.text("topic", l.tracks_topic);
  pp.horizon = s.number("horizon", pp.horizon);
  pp.stale_after = s.number("stale_after", pp.stale_after);
  pp.margin = s.number("margin", pp.margin);
  pp.max_speed = s.number("max_speed", pp.max_speed);
  const std::string why = checkPeopleLayerParams(pp);
  if (!why.empty()) throw ConfigError(s.p.fullName(s.own) + ": " + why);
}

void readObstacle(const Scope& s, LayerConfig& l, bool master_unknown, bool voxel, bool pre_hydro) {
  l.track_unknown_space = s.flag("track_unknown_space", master_unknown);
  l.max_obstacle_height = s.number("max_obstacle_height", 2.0);
  s.fixed("combination_method", 1, "each cell takes the higher cost (updateWithMax)");
  s.fixed("footprint_clearing_enabled", false, "cells under the robot are not cleared");
  if (voxel) {  // flattened: a voxel layer here is an obstacle layer in the plane
    for (const auto& n : kVoxelInherited) s.p.note(s.at(n), "the voxel layer is an obstacle layer in the plane here");
  }
  const std::string sources_at = s.at("observation_sources");
  for (const auto& name : words(s.p.text(sources_at, ""))) {
    for (const auto& other : l.sources)
      if (other.name == name) throw ConfigError(s.p.fullName(sources_at) + ": '" + name + "' is listed twice");
    l.sources.push_back(readSource(s, name, pre_hydro));
  }
}

LayerConfig readLayer(ParamReader& p, const CostmapConfig& cm, const std::string& name, const std::string& type,
                      bool pre_hydro) {
  LayerConfig l;
  l.name = name;
  l.type = type;
  Scope s{p, cm.name, joinName(cm.name, name), {}};
  if (type == "costmap_2d::StaticLayer") {
    l.kind = LayerConfig::Kind::Static;
    s.inherited = kStaticInherited;
    StaticLayerParams& sp = l.static_params;
    l.map_topic = s.text("map_topic", "map");
    sp.track_unknown_space = s.flag("track_unknown_space", true);
    sp.lethal_cost_threshold = s.integer("lethal_cost_threshold", 100);
    sp.unknown_cost_value = s.integer("unknown_cost_value", -1);
    sp.trinary_costmap = s.flag("trinary_costmap", true);
    s.fixed("first_map_only", false, "every map received replaces the last");
    s.fixed("subscribe_to_updates", false, "map_updates is not subscribed");
    s.fixed("use_maximum", false, "the map overwrites the cells below it");
  } else if (type == "costmap_2d::ObstacleLayer" || type == "costmap_2d::VoxelLayer") {
    l.kind = LayerConfig::Kind::Obstacle;
    s.inherited = kObstacleInherited;
    if (type == "costmap_2d::VoxelLayer") s.inherited.insert(kVoxelInherited.begin(), kVoxelInherited.end());
    if (pre_hydro) s.inherited.insert("observation_sources");
    readObstacle(s, l, cm.track_unknown_space, type == "costmap_2d::VoxelLayer", pre_hydro);
  } else if (type == "costmap_2d::InflationLayer") {
    l.kind = LayerConfig::Kind::Inflation;
    s.inherited = kInflationInherited;
    l.inflation.inflation_radius = s.number("inflation_radius", 0.55);
    l.inflation.cost_scaling_factor = s.number("cost_scaling_factor", 10.0);
    l.inflation.inflate_unknown = s.flag("inflate_unknown", false);
    l.inflation.inscribed_radius = inscribedRadius(cm.footprint);
  } else if (type == "coverage_nav::KeepOutLayer") {
    l.kind = LayerConfig::Kind::KeepOut;
    l.area_topic = s.text("topic", "/coverage_area");
  } else if (type == "coverage_nav::PeopleLayer") {
    l.kind = LayerConfig::Kind::People;
    readPeople(s, l);
  } else {
    throw ConfigError(p.fullName(joinName(cm.name, "plugins")) + ": layer '" + name + "' of type '" + type +
                      "' is not implemented (costmap_2d::StaticLayer, costmap_2d::ObstacleLayer, "
                      "costmap_2d::VoxelLayer, costmap_2d::InflationLayer, coverage_nav::KeepOutLayer, "
                      "coverage_nav::PeopleLayer)");
  }
  return l;
}

// costmap_2d's loadOldParameters: the plugin list a pre-Hydro configuration stands for.
std::vector<std::pair<std::string, std::string>> preHydroPlugins(ParamReader& p, const std::string& cm) {
  std::vector<std::pair<std::string, std::string>> plugins;
  if (p.flag(joinName(cm, "static_map"), false)) plugins.emplace_back("static_layer", "costmap_2d::StaticLayer");
  const bool voxel = p.text(joinName(cm, "map_type"), "costmap") == "voxel";
  plugins.emplace_back("obstacle_layer", voxel ? "costmap_2d::VoxelLayer" : "costmap_2d::ObstacleLayer");
  plugins.emplace_back("inflation_layer", "costmap_2d::InflationLayer");
  return plugins;
}

// ------------------------------------------------------------------ planners, recoveries

NavfnParams readNavfn(ParamReader& p, const std::string& ns) {
  const auto in = [&](const char* n) { return joinName(ns, n); };
  NavfnParams n;
  n.allow_unknown = p.flag(in("allow_unknown"), true);
  n.default_tolerance = p.number(in("default_tolerance"), 0.0);
  p.fixed(in("visualize_potential"), false, "the potential is not published");
  p.fixed(in("planner_window_x"), 0.0, "the planner sees the whole costmap");
  p.fixed(in("planner_window_y"), 0.0, "the planner sees the whole costmap");
  // Ours, with global_planner's names: navfn itself plans with Dijkstra, neutral cost 50 and
  // cost factor 0.8 (navfn.h's COST_NEUTRAL and COST_FACTOR), the defaults here.
  n.use_dijkstra = p.flag(in("use_dijkstra"), true);
  n.neutral_cost = p.number(in("neutral_cost"), 50.0);
  n.cost_factor = p.number(in("cost_factor"), 0.8);
  n.escape_distance = p.number(in("escape_distance"), 0.0);
  return n;
}

DwaParams readDwa(ParamReader& p, const std::string& ns, const ParamValue* robot, std::string& odom_topic) {
  const auto in = [&](const char* n) { return joinName(ns, n); };
  DwaParams d;
  // Limits (base_local_planner's LocalPlannerLimits): the robot description's where unset.
  d.max_vel_x = limit(p, ns, "max_vel_x", "", robot, "max_vel_x");
  // max_vel_trans: the robot's max_vel_x (a base without lateral motion), else DWA's 0.55.
  const double max_vel_trans = limit(p, ns, "max_vel_trans", "max_trans_vel", robot, "max_vel_x", 0.55);
  d.min_vel_x = p.number(in("min_vel_x"), 0.0);
  d.max_vel_theta = limit(p, ns, "max_vel_theta", "max_rot_vel", robot, "max_vel_theta");
  d.min_in_place_vel_theta = p.renamedNumber(ns, "min_vel_theta", "min_rot_vel", 0.4);
  d.acc_lim_x = limit(p, ns, "acc_lim_x", "", robot, "acc_lim_x");
  d.acc_lim_theta = limit(p, ns, "acc_lim_theta", "", robot, "acc_lim_theta");
  deprecatedOnly(p, ns, "min_vel_trans", "min_trans_vel");
  deprecatedOnly(p, ns, "acc_lim_trans", "acc_limit_trans");
  // |v| never above max_vel_trans (DWA's SimpleTrajectoryGenerator), reverse included.
  d.max_vel_x = std::min(d.max_vel_x, max_vel_trans);
  d.min_vel_x = std::max(d.min_vel_x, -max_vel_trans);
  // A non-holonomic base: lateral speeds are 0, their samples and limit mean nothing.
  p.fixed(in("max_vel_y"), 0.0, "a non-holonomic base (no lateral motion)");
  p.fixed(in("min_vel_y"), 0.0, "a non-holonomic base (no lateral motion)");
  const auto zero = [&](const char* n) { const ParamValue* v = p.peek(in(n)); return !v || (v->isNumber() && v->number() == 0.0); };
  if (zero("max_vel_y") && zero("min_vel_y")) {
    p.markUsed(in("vy_samples"));
    p.markUsed(in("acc_lim_y"));
  }
  d.sim_time = p.number(in("sim_time"), 1.7);
  d.sim_granularity = p.number(in("sim_granularity"), 0.025);
  d.angular_sim_granularity = p.number(in("angular_sim_granularity"), 0.1);
  d.vx_samples = p.integer(in("vx_samples"), 3);
  d.vth_samples = p.integer(in("vth_samples"), 20);
  // DWA's sim_period: 1 / controller_frequency, searched upwards from its namespace.
  const std::string freq_at = p.search(ns, "controller_frequency");
  const double freq = freq_at.empty() ? 20.0 : p.number(freq_at, 20.0);
  if (freq <= 0.0) throw ConfigError(p.fullName(freq_at) + ": must be > 0");
  d.sim_period = 1.0 / freq;
  d.path_distance_bias = p.number(in("path_distance_bias"), 0.6);
  d.goal_distance_bias = p.number(in("goal_distance_bias"), 0.8);
  d.occdist_scale = p.number(in("occdist_scale"), 0.01);
  d.forward_point_distance = p.number(in("forward_point_distance"), 0.325);
  d.oscillation_reset_dist = p.number(in("oscillation_reset_dist"), 0.05);
  d.oscillation_reset_angle = p.number(in("oscillation_reset_angle"), 0.2);
  d.xy_goal_tolerance = p.number(in("xy_goal_tolerance"), 0.1);
  d.yaw_goal_tolerance = p.number(in("yaw_goal_tolerance"), 0.1);
  d.latch_xy_goal_tolerance = p.flag(in("latch_xy_goal_tolerance"), false);
  d.trans_stopped_vel = p.number(in("trans_stopped_vel"), 0.1);
  d.rot_stopped_vel = p.renamedNumber(ns, "theta_stopped_vel", "rot_stopped_vel", 0.1);
  // Ours, off by default (plain DWA).
  d.reverse_penalty = p.number(in("reverse_penalty"), 0.0);
  d.reverse_only_when_blocked = p.flag(in("reverse_only_when_blocked"), false);
  d.rotate_to_heading_min_angle = p.number(in("rotate_to_heading_min_angle"), 0.0);
  odom_topic = p.text(in("odom_topic"), "odom");
  p.fixed(in("twirling_scale"), 0.0, "heading changes are not penalised");
  p.fixed(in("use_dwa"), true, "the velocity samples always lie in the dynamic window");
  p.fixed(in("sum_scores"), false, "the critics' costs are weighed, not summed raw");
  p.fixed(in("publish_cost_grid_pc"), false, "no cost cloud is published");
  p.fixed(in("publish_traj_pc"), false, "no trajectory cloud is published");
  p.fixed(in("restore_defaults"), false, "no dynamic reconfigure");
  if (d.max_vel_x <= 0.0 || d.min_vel_x > 0.0 || d.vx_samples < 1 || d.vth_samples < 1 || d.sim_time <= 0.0)
    throw ConfigError(p.fullName(ns) + ": need max_vel_x > 0, min_vel_x <= 0, samples >= 1, sim_time > 0");
  return d;
}

// move_base's recovery types; a type without its package is the deprecated spelling.
std::string fullRecoveryType(ParamReader& p, const std::string& type) {
  static const std::vector<std::string> known = {"clear_costmap_recovery/ClearCostmapRecovery",
                                                 "rotate_recovery/RotateRecovery",
                                                 "move_slow_and_clear/MoveSlowAndClear",
                                                 "coverage_nav/BackUpRecovery"};
  if (type.find('/') != std::string::npos) return type;
  for (const auto& k : known)
    if (k.substr(k.find('/') + 1) == type) {
      p.warn("Recovery behavior specifications should now include the package name. You are using a deprecated "
             "API. Please switch from " + type + " to " + k + " in your yaml file.");
      return k;
    }
  return type;
}

RecoveryConfig clearRecovery(ParamReader& p, const std::string& name, double reset_distance) {
  RecoveryConfig r;
  r.kind = RecoveryConfig::Kind::ClearCostmap;
  r.name = name;
  r.type = "clear_costmap_recovery/ClearCostmapRecovery";
  r.reset_distance = reset_distance;
  p.fixed(joinName(name, "invert_area_to_clear"), false, "obstacles outside the square are cleared");
  p.fixed(joinName(name, "force_updating"), false, "the costmaps repaint at their own rate");
  p.fixed(joinName(name, "affected_maps"), "both", "both costmaps are cleared");
  p.fixed(joinName(name, "layer_names"), ParamValue::makeList({"obstacle_layer"}), "every obstacle layer is cleared");
  return r;
}

RecoveryConfig rotateRecovery(const std::string& name, const DwaParams& d) {
  RecoveryConfig r;
  r.kind = RecoveryConfig::Kind::Rotate;
  r.name = name;
  r.type = "rotate_recovery/RotateRecovery";
  r.max_vel_theta = d.max_vel_theta;  // the local planner's limits (rotate_recovery reads
  r.acc_lim_theta = d.acc_lim_theta;  // TrajectoryPlannerROS's, which DWA does not have)
  return r;
}

std::vector<RecoveryConfig> readRecoveries(ParamReader& p, const DwaParams& d, const CostmapConfig& local) {
  std::vector<RecoveryConfig> out;
  const bool rotation = p.flag("clearing_rotation_allowed", true);
  const double conservative = p.number("conservative_reset_dist", 3.0);
  const ParamValue* list = p.get("recovery_behaviors");
  if (!list) {
    // move_base's loadDefaultRecoveryBehaviors: the aggressive reset keeps 4 x
    // local_costmap/circumscribed_radius (0.46 by default, not the footprint's).
    const double circumscribed = p.number("local_costmap/circumscribed_radius", 0.46);
    out.push_back(clearRecovery(p, "conservative_reset", conservative));
    if (rotation) out.push_back(rotateRecovery("rotate_recovery", d));
    out.push_back(clearRecovery(p, "aggressive_reset", 4.0 * circumscribed));
    if (rotation) out.push_back(rotateRecovery("rotate_recovery", d));
    return out;
  }
  (void)local;
  const std::string where = p.fullName("recovery_behaviors");
  if (list->type != Type::List) throw ConfigError(where + ": must be a list of {name, type}");
  std::set<std::string> names;
  for (size_t i = 0; i < list->list.size(); ++i) {
    const ParamValue& item = list->list[i];
    const ParamValue* n = item.find("name");
    const ParamValue* t = item.find("type");
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (item.type != Type::Map || !n || !t || n->type != Type::String || t->type != Type::String)
      throw ConfigError(at + ": recovery behaviors must have a name and a type");
    if (!names.insert(n->s).second)
      throw ConfigError(at + ": a recovery behavior with the name " + n->s + " already exists, this is not allowed");
    const std::string type = fullRecoveryType(p, t->s);
    const std::string& name = n->s;
    if (type == "clear_costmap_recovery/ClearCostmapRecovery") {
      out.push_back(clearRecovery(p, name, p.number(joinName(name, "reset_distance"), 3.0)));
    } else if (type == "rotate_recovery/RotateRecovery") {
      out.push_back(rotateRecovery(name, d));
    } else if (type == "coverage_nav/BackUpRecovery") {
      RecoveryConfig r;
      r.kind = RecoveryConfig::Kind::BackUp;
      r.name = name;
      r.type = type;
      r.backup_distance = p.number(joinName(name, "backup_distance"), 0.5);
      r.backup_speed = p.number(joinName(name, "backup_speed"), 0.2);
      if (r.backup_distance <= 0.0 || r.backup_speed <= 0.0)
        throw ConfigError(p.fullName(name) + ": backup_distance and backup_speed must be > 0");
      out.push_back(r);
    } else {
      throw ConfigError(at + ": type '" + t->s + "' is not implemented (clear_costmap_recovery/ClearCostmapRecovery, "
                        "rotate_recovery/RotateRecovery, coverage_nav/BackUpRecovery)");
    }
  }
  return out;
}

std::string planner(ParamReader& p, const std::string& name, const std::string& real_default, const char* ours) {
  const bool set = p.has(name);
  const std::string v = p.text(name, real_default);
  if (v == ours) return v;
  if (!set)
    throw ConfigError(p.fullName(name) + ": not set, and move_base's default '" + v +
                      "' is not implemented here: set " + name + ": " + ours);
  throw ConfigError(p.fullName(name) + ": '" + v + "' is not implemented here (only " + ours + ")");
}

}  // namespace

CostmapConfig readCostmapConfig(ParamReader& p, const std::string& name, const ParamValue* robot) {
  CostmapConfig c;
  c.name = name;
  const auto in = [&](const char* n) { return joinName(name, n); };
  c.global_frame = p.text(in("global_frame"), "map");
  c.robot_base_frame = p.text(in("robot_base_frame"), "base_link");
  c.rolling_window = p.flag(in("rolling_window"), false);
  c.track_unknown_space = p.flag(in("track_unknown_space"), false);
  p.fixed(in("always_send_full_costmap"), true, "the whole grid is published on <costmap>/costmap");
  c.transform_tolerance = p.number(in("transform_tolerance"), 0.3);
  c.update_frequency = p.number(in("update_frequency"), 5.0);
  if (c.update_frequency <= 0.0) throw ConfigError(p.fullName(in("update_frequency")) + ": must be > 0");
  c.publish_frequency = p.number(in("publish_frequency"), 0.0);
  if (c.publish_frequency < 0.0) throw ConfigError(p.fullName(in("publish_frequency")) + ": must be >= 0");
  c.width = p.number(in("width"), 10.0);
  c.height = p.number(in("height"), 10.0);
  c.resolution = p.number(in("resolution"), 0.05);
  if (c.resolution <= 0.0) throw ConfigError(p.fullName(in("resolution")) + ": must be > 0");
  c.origin_x = p.number(in("origin_x"), 0.0);
  c.origin_y = p.number(in("origin_y"), 0.0);
  c.footprint_padding = p.number(in("footprint_padding"), 0.01);
  c.footprint = padFootprint(readFootprint(p, name, robot), c.footprint_padding);

  std::vector<std::pair<std::string, std::string>> plugins;
  const ParamValue* list = p.get(in("plugins"));
  if (list) {
    for (const char* old : {"static_map", "map_type"})
      if (p.has(in(old))) {
        p.warn(name + ": Pre-Hydro parameter \"" + old + "\" unused since \"plugins\" is provided");
        p.markUsed(in(old));
      }
    if (list->type != Type::List) throw ConfigError(p.fullName(in("plugins")) + ": a list of {name, type} is needed");
    for (size_t i = 0; i < list->list.size(); ++i) {
      const ParamValue* n = list->list[i].find("name");
      const ParamValue* t = list->list[i].find("type");
      if (list->list[i].type != Type::Map || !n || !t || n->type != Type::String || t->type != Type::String)
        throw ConfigError(p.fullName(in("plugins")) + "[" + std::to_string(i) + "]: needs name and type");
      plugins.emplace_back(n->s, t->s);
    }
  } else {
    p.warn(name + ": Parameter \"plugins\" not provided, loading pre-Hydro parameters");
    c.pre_hydro = true;
    plugins = preHydroPlugins(p, name);
  }
  std::set<std::string> seen;
  for (const auto& pl : plugins) {
    if (!seen.insert(pl.first).second)
      throw ConfigError(p.fullName(in("plugins")) + ": two layers named '" + pl.first + "'");
    if (!p.flag(joinName(in(pl.first.c_str()), "enabled"), true)) {
      p.markUsed(in(pl.first.c_str()));  // a disabled layer's parameters are the user's to keep
      continue;
    }
    LayerConfig l = readLayer(p, c, pl.first, pl.second, c.pre_hydro);
    for (const auto& other : c.layers)
      if (other.kind == l.kind && l.kind != LayerConfig::Kind::Obstacle && l.kind != LayerConfig::Kind::Inflation)
        throw ConfigError(p.fullName(in("plugins")) + ": only one " + l.type);
    c.layers.push_back(std::move(l));
  }
  bool inflated = false;  // a people layer above the inflation layer gets its paths uninflated
  for (const auto& l : c.layers) {
    inflated = inflated || l.kind == LayerConfig::Kind::Inflation;
    if (inflated && l.kind == LayerConfig::Kind::People)
      p.warn(name + ": " + l.name + " comes after the inflation layer: its paths are not inflated (list it before)");
  }
  return c;
}

MoveBaseConfig readMoveBaseConfig(ParamReader& p, const ParamValue* robot) {
  MoveBaseConfig c;
  MoveBaseParams& m = c.move_base;
  m.planner_frequency = p.number("planner_frequency", 0.0);
  m.controller_frequency = p.number("controller_frequency", 20.0);
  m.planner_patience = p.number("planner_patience", 5.0);
  m.controller_patience = p.number("controller_patience", 15.0);
  m.oscillation_timeout = p.number("oscillation_timeout", 0.0);
  m.oscillation_distance = p.number("oscillation_distance", 0.5);
  m.max_planning_retries = p.integer("max_planning_retries", -1);
  m.recovery_behavior_enabled = p.flag("recovery_behavior_enabled", true);
  if (m.controller_frequency <= 0.0) throw ConfigError(p.fullName("controller_frequency") + ": must be > 0");
  p.fixed("shutdown_costmaps", false, "the costmaps run while idle");
  p.fixed("restore_defaults", false, "no dynamic reconfigure");
  p.fixed("make_plan_clear_costmap", false, "make_plan plans on the global costmap as it is");
  // move_base's order: global costmap, global planner, local costmap, local planner.
  c.global = readCostmapConfig(p, "global_costmap", robot);
  c.base_global_planner = planner(p, "base_global_planner", "navfn/NavfnROS", kGlobalPlanner);
  c.local = readCostmapConfig(p, "local_costmap", robot);
  c.base_local_planner = planner(p, "base_local_planner", "base_local_planner/TrajectoryPlannerROS", kLocalPlanner);
  c.navfn = readNavfn(p, "NavfnROS");
  c.dwa = readDwa(p, "DWAPlannerROS", robot, c.odom_topic);
  c.recoveries = readRecoveries(p, c.dwa, c.local);
  return c;
}

// ------------------------------------------------------------------ describe

namespace {

void describeCostmap(std::ostream& os, const CostmapConfig& c) {
  const std::string n = c.name + "/";
  os << n << "global_frame: " << c.global_frame << "\n" << n << "robot_base_frame: " << c.robot_base_frame << "\n"
     << n << "transform_tolerance: " << c.transform_tolerance << "\n" << n << "update_frequency: " << c.update_frequency
     << "\n" << n << "publish_frequency: " << c.publish_frequency << "\n" << n << "rolling_window: " << c.rolling_window
     << "\n" << n << "track_unknown_space: " << c.track_unknown_space << "\n" << n << "resolution: " << c.resolution
     << "\n";
  bool has_static = false;
  for (const auto& l : c.layers) has_static = has_static || l.kind == LayerConfig::Kind::Static;
  if (c.rolling_window || !has_static)
    os << n << "width: " << c.width << "\n" << n << "height: " << c.height << "\n" << n << "origin_x: " << c.origin_x
       << "\n" << n << "origin_y: " << c.origin_y << "\n";
  os << n << "footprint_padding: " << c.footprint_padding << "\n" << n << "footprint:";
  for (const auto& p : c.footprint) os << " [" << p.x << ", " << p.y << "]";
  os << "\n" << n << "pre_hydro: " << c.pre_hydro << "\n";
  std::string layers;
  for (const auto& l : c.layers) layers += (layers.empty() ? "" : ", ") + l.name + " " + l.type;
  os << n << "plugins: " << layers << "\n";
  for (const auto& l : c.layers) {
    const std::string m = n + l.name + "/";
    switch (l.kind) {
      case LayerConfig::Kind::Static: {
        const auto& p = l.static_params;
        os << m << "map_topic: " << l.map_topic << "\n" << m << "track_unknown_space: " << p.track_unknown_space << "\n"
           << m << "lethal_cost_threshold: " << p.lethal_cost_threshold << "\n" << m << "unknown_cost_value: "
           << p.unknown_cost_value << "\n" << m << "trinary_costmap: " << p.trinary_costmap << "\n";
        break;
      }
      case LayerConfig::Kind::Obstacle: {
        os << m << "track_unknown_space: " << l.track_unknown_space << "\n" << m << "max_obstacle_height: "
           << l.max_obstacle_height << "\n";
        std::string names;
        for (const auto& s : l.sources) names += (names.empty() ? "" : " ") + s.name;
        os << m << "observation_sources: " << names << "\n";
        for (const auto& s : l.sources) {
          const std::string q = m + s.name + "/";
          os << q << "topic: " << s.topic << "\n" << q << "data_type: " << s.data_type << "\n" << q
             << "obstacle_range: " << s.obstacle_range << "\n" << q << "raytrace_range: " << s.raytrace_range << "\n"
             << q << "inf_is_valid: " << s.inf_is_valid << "\n" << q << "marking: " << s.marking << "\n" << q
             << "clearing: " << s.clearing << "\n" << q << "expected_update_rate: " << s.expected_update_rate << "\n"
             << q << "sensor_frame: " << s.sensor_frame << "\n" << q << "min_obstacle_height: "
             << s.min_obstacle_height << "\n" << q << "max_obstacle_height: " << s.max_obstacle_height << "\n";
        }
        break;
      }
      case LayerConfig::Kind::KeepOut:
        os << m << "topic: " << l.area_topic << "\n";
        break;
      case LayerConfig::Kind::People:
        os << m << "topic: " << l.tracks_topic << "\n" << m << "horizon: " << l.people.horizon << "\n" << m
           << "stale_after: " << l.people.stale_after << "\n" << m << "margin: " << l.people.margin << "\n" << m
           << "max_speed: " << l.people.max_speed << "\n";
        break;
      case LayerConfig::Kind::Inflation: {
        const auto& p = l.inflation;
        os << m << "inflation_radius: " << p.inflation_radius << "\n" << m << "cost_scaling_factor: "
           << p.cost_scaling_factor << "\n" << m << "inflate_unknown: " << p.inflate_unknown << "\n" << m
           << "inscribed_radius: " << p.inscribed_radius << "\n";
        break;
      }
    }
  }
}

std::string fixed6(double v) { return std::to_string(v); }

}  // namespace

std::string describe(const MoveBaseConfig& c) {
  std::ostringstream os;
  const MoveBaseParams& p = c.move_base;
  os << "base_global_planner: " << c.base_global_planner << "\nbase_local_planner: " << c.base_local_planner
     << "\nplanner_frequency: " << p.planner_frequency << "\ncontroller_frequency: " << p.controller_frequency
     << "\nplanner_patience: " << p.planner_patience << "\ncontroller_patience: " << p.controller_patience
     << "\noscillation_timeout: " << p.oscillation_timeout << "\noscillation_distance: " << p.oscillation_distance
     << "\nmax_planning_retries: " << p.max_planning_retries << "\nrecovery_behavior_enabled: "
     << p.recovery_behavior_enabled << "\n";
  for (size_t i = 0; i < c.recoveries.size(); ++i) {
    const RecoveryConfig& r = c.recoveries[i];
    os << "recovery_behaviors[" << i << "]: " << r.name;
    switch (r.kind) {
      case RecoveryConfig::Kind::ClearCostmap: os << " clear reset_distance=" << fixed6(r.reset_distance); break;
      case RecoveryConfig::Kind::Rotate:
        os << " rotate max_vel_theta=" << fixed6(r.max_vel_theta) << " acc_lim_theta=" << fixed6(r.acc_lim_theta);
        break;
      case RecoveryConfig::Kind::BackUp:
        os << " backup backup_distance=" << fixed6(r.backup_distance) << " backup_speed=" << fixed6(r.backup_speed);
        break;
    }
    os << "\n";
  }
  describeCostmap(os, c.global);
  describeCostmap(os, c.local);
  const NavfnParams& n = c.navfn;
  const std::string f = "NavfnROS/";
  os << f << "allow_unknown: " << n.allow_unknown << "\n" << f << "default_tolerance: " << n.default_tolerance << "\n"
     << f << "use_dijkstra: " << n.use_dijkstra << "\n" << f << "neutral_cost: " << n.neutral_cost << "\n" << f
     << "cost_factor: " << n.cost_factor << "\n" << f << "escape_distance: " << n.escape_distance << "\n";
  const DwaParams& d = c.dwa;
  const std::string w = "DWAPlannerROS/";
  os << w << "odom_topic: " << c.odom_topic << "\n";
#define CN_DWA(field, name) os << w << name << ": " << d.field << "\n"
  CN_DWA(max_vel_x, "max_vel_x"); CN_DWA(min_vel_x, "min_vel_x"); CN_DWA(max_vel_theta, "max_vel_theta");
  CN_DWA(min_in_place_vel_theta, "min_vel_theta"); CN_DWA(acc_lim_x, "acc_lim_x");
  CN_DWA(acc_lim_theta, "acc_lim_theta"); CN_DWA(sim_time, "sim_time"); CN_DWA(sim_granularity, "sim_granularity");
  CN_DWA(angular_sim_granularity, "angular_sim_granularity"); CN_DWA(vx_samples, "vx_samples");
  CN_DWA(vth_samples, "vth_samples"); CN_DWA(sim_period, "sim_period");
  CN_DWA(path_distance_bias, "path_distance_bias"); CN_DWA(goal_distance_bias, "goal_distance_bias");
  CN_DWA(occdist_scale, "occdist_scale"); CN_DWA(forward_point_distance, "forward_point_distance");
  CN_DWA(reverse_penalty, "reverse_penalty"); CN_DWA(reverse_only_when_blocked, "reverse_only_when_blocked");
  CN_DWA(rotate_to_heading_min_angle, "rotate_to_heading_min_angle");
  CN_DWA(oscillation_reset_dist, "oscillation_reset_dist"); CN_DWA(oscillation_reset_angle, "oscillation_reset_angle");
  CN_DWA(xy_goal_tolerance, "xy_goal_tolerance"); CN_DWA(yaw_goal_tolerance, "yaw_goal_tolerance");
  CN_DWA(latch_xy_goal_tolerance, "latch_xy_goal_tolerance"); CN_DWA(trans_stopped_vel, "trans_stopped_vel");
  CN_DWA(rot_stopped_vel, "theta_stopped_vel");
#undef CN_DWA
  return os.str();
}

}  // namespace nav
}  // namespace coverage_nav
